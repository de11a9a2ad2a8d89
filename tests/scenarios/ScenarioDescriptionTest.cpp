#include <string>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "models/cells/Workcell.hpp"
#include "models/presets/KaleHarvester.hpp"
#include "scenarios/ScenarioDescription.hpp"
#include "scenarios/ScenarioLoader.hpp"
#include "scenarios/ScenarioRunner.hpp"

namespace cropline::scenarios {
namespace {

Scenario reference(const std::string& file) {
  return ScenarioLoader::load_file(fmt::format("{}/{}", CROPLINE_SCENARIOS_DIR, file));
}

// Every KPI and machine state of two runs, value for value.
void expect_same(const RunSummary& a, const RunSummary& b) {
  ASSERT_EQ(a.kpis.size(), b.kpis.size());
  for (std::size_t i = 0; i < a.kpis.size(); ++i) {
    SCOPED_TRACE(a.kpis[i].name);
    EXPECT_EQ(a.kpis[i].name, b.kpis[i].name);
    EXPECT_EQ(a.kpis[i].ci.mean, b.kpis[i].ci.mean);
    EXPECT_EQ(a.kpis[i].ci.half_width, b.kpis[i].ci.half_width);
  }
  ASSERT_EQ(a.machines.size(), b.machines.size());
  for (std::size_t m = 0; m < a.machines.size(); ++m) {
    EXPECT_EQ(a.machines[m].name, b.machines[m].name);
    for (std::size_t s = 0; s < a.machines[m].states.size(); ++s) {
      EXPECT_EQ(a.machines[m].states[s].ci.mean, b.machines[m].states[s].ci.mean);
    }
  }
}

TEST(ScenarioDescription, EachPapersMachineWrittenOutRunsAsThePresetDoes) {
  // The preset's table becomes a workcell table; loaded back, the line is the same machine:
  // the same draws from the same streams and the same durations to the bit, so every KPI and
  // machine state is the same number, run random (3 replications of 30 min) and deterministic.
  for (const char* file :
       {"kale_pipeline.toml", "kale_pipeline_k4.toml", "kale_pipeline_two_arms.toml",
        "broccoli_row.toml", "seedling_transplanter.toml"}) {
    SCOPED_TRACE(file);
    Scenario preset = reference(file);
    const std::string text = ScenarioDescription::expand(preset);
    Scenario written = ScenarioLoader::load_string(text, preset.path);
    std::size_t workcells = 0;
    for (const auto& c : written.line.components) {
      workcells += models::LineSpec::get<models::Workcell>(c) ? 1 : 0;
    }
    EXPECT_EQ(workcells, 1u);
    EXPECT_EQ(text.find("type = \"kale_harvester\""), std::string::npos);
    for (Scenario* s : {&preset, &written}) {
      s->run.replications = 3;
      s->run.horizon = engine::Time::seconds(1800);
      s->run.warmup = engine::Time::seconds(60);
    }
    expect_same(ScenarioRunner::run(preset), ScenarioRunner::run(written));
    preset.make_deterministic();
    written.make_deterministic();
    expect_same(ScenarioRunner::run(preset), ScenarioRunner::run(written));
  }
}

TEST(ScenarioDescription, AWrittenOutArmMovesToWhereItsPlacesAre) {
  // The kale arm written out is a joint arm moving between places: moving the belt's place
  // 0.3 m away retimes the swing and the return as the preset does with its belt_point moved.
  Scenario preset = reference("kale_pipeline.toml");
  std::string text = ScenarioDescription::expand(preset);
  const std::string belt = "name = \"belt\"\nat = [\"0 m\", \"0.6 m\", \"0.05 m\"]";
  const auto at = text.find(belt);
  ASSERT_NE(at, std::string::npos);
  text.replace(at, belt.size(), "name = \"belt\"\nat = [\"-0.3 m\", \"0.6 m\", \"0.05 m\"]");
  Scenario written = ScenarioLoader::load_string(text, preset.path);
  preset.line.update_all<models::KaleHarvester>([](models::KaleHarvester::Spec& k) {
    k.belt_point = {-0.3, 0.6, 0.05};
  });
  for (Scenario* s : {&preset, &written}) {
    s->make_deterministic();
    s->run.replications = 2;
  }
  const double moved = ScenarioRunner::run(written).kpi("cycle_time_s").mean;
  EXPECT_NEAR(moved, ScenarioRunner::run(preset).kpi("cycle_time_s").mean, 1e-9);
  EXPECT_GT(moved, ScenarioRunner::run(reference("kale_pipeline.toml")).kpi("cycle_time_s").mean);
}

TEST(ScenarioDescription, AScenarioWithoutAPresetIsItsOwnText) {
  const Scenario s = ScenarioLoader::load_file(
      fmt::format("{}/two_robots_one_pipeline.toml", CROPLINE_EXAMPLES_DIR));
  EXPECT_EQ(ScenarioDescription::expand(s), s.text);
}

}  // namespace
}  // namespace cropline::scenarios
