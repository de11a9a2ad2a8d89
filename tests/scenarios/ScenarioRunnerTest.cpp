#include <fmt/format.h>
#include <gtest/gtest.h>

#include "scenarios/ScenarioLoader.hpp"
#include "scenarios/ScenarioRunner.hpp"

namespace cropline::scenarios {
namespace {

Scenario example(const char* name) {
  return ScenarioLoader::load_file(fmt::format("{}/{}", CROPLINE_EXAMPLES_DIR, name));
}

TEST(ScenarioRunner, JsonCarriesMeansAndIntervals) {
  Scenario s = example("unreliable_machine.toml");
  const RunSummary r = ScenarioRunner::run(s);
  const nlohmann::json j = r.to_json();
  ASSERT_TRUE(j["kpis"]["throughput_per_h"]["ci95"].is_array());
  const double lo = j["kpis"]["throughput_per_h"]["ci95"][0];
  const double hi = j["kpis"]["throughput_per_h"]["ci95"][1];
  // 1/2 part/s x 300 / 330 up share = 1636.36 per hour.
  EXPECT_LE(lo, 1636.3636);
  EXPECT_GE(hi, 1636.3636);
  EXPECT_DOUBLE_EQ(j["kpis"]["throughput_per_h"]["mean"].get<double>(),
                   r.kpi("throughput_per_h").mean);
  EXPECT_TRUE(j["machines"]["press"]["busy"]["mean"].is_number());
  EXPECT_TRUE(j["machines"]["press"]["failed"]["ci95"].is_array());
  EXPECT_EQ(j["replications"], 10);
}

TEST(ScenarioRunner, AnyNumberOfThreadsGivesTheSameNumbers) {
  Scenario s = ScenarioLoader::load_file(
      fmt::format("{}/{}", CROPLINE_SCENARIOS_DIR, "kale_pipeline_two_arms.toml"));
  s.run.replications = 5;
  const std::string one = ScenarioRunner::run(s, nullptr, 1).to_json().dump();
  EXPECT_EQ(one, ScenarioRunner::run(s, nullptr, 2).to_json().dump());
  EXPECT_EQ(one, ScenarioRunner::run(s, nullptr, 3).to_json().dump());
}

TEST(ScenarioRunner, SameSeedSameNumbers) {
  Scenario s = example("three_station_line.toml");
  s.run.replications = 3;
  EXPECT_EQ(ScenarioRunner::run(s).to_json().dump(), ScenarioRunner::run(s).to_json().dump());
  Scenario other = s;
  other.run.seed = 8;
  EXPECT_NE(ScenarioRunner::run(s).kpi("throughput_per_h").mean,
            ScenarioRunner::run(other).kpi("throughput_per_h").mean);
}

TEST(ScenarioRunner, OneReplicationHasNoInterval) {
  Scenario s = example("three_station_line.toml");
  s.run.replications = 1;
  const nlohmann::json j = ScenarioRunner::run(s).to_json();
  EXPECT_TRUE(j["kpis"]["wip"]["ci95"].is_null());
}

Scenario reference(const char* name) {
  return ScenarioLoader::load_file(fmt::format("{}/{}", CROPLINE_SCENARIOS_DIR, name));
}

TEST(ScenarioRunner, ReferenceLinesReportCropKpis) {
  for (const char* file : {"kale_pipeline.toml", "kale_pipeline_k2.toml", "kale_pipeline_k4.toml",
                           "broccoli_row.toml", "seedling_transplanter.toml"}) {
    Scenario s = reference(file);
    s.run.replications = 3;
    s.run.horizon = engine::Time::seconds(1800);
    const nlohmann::json j = ScenarioRunner::run(s).to_json();
    for (const char* k : {"attempts_per_h", "good_per_h", "success_rate", "cycle_time_s"}) {
      EXPECT_TRUE(j["kpis"][k]["ci95"].is_array()) << file << " " << k;
    }
    EXPECT_TRUE(j["kpis"]["failures"].is_object()) << file;
    EXPECT_LE(j["kpis"]["good_per_h"]["mean"].get<double>(),
              j["kpis"]["attempts_per_h"]["mean"].get<double>());
  }
  Scenario b = reference("broccoli_row.toml");
  b.run.replications = 3;
  const nlohmann::json j = ScenarioRunner::run(b).to_json();
  EXPECT_TRUE(j["kpis"]["failures"]["not_picked"]["mean"].is_number());
  EXPECT_NEAR(j["kpis"]["cycle_time_s"]["mean"].get<double>(), 11.37, 0.02);
}

TEST(ScenarioRunner, ExtrapolationIsFlaggedInTheResults) {
  std::string text = reference("broccoli_row.toml").text;
  const std::string from = "arm_speed = \"3.4 m/s\"";
  text.replace(text.find(from), from.size(), "arm_speed = \"3.6 m/s\"\nallow_extrapolation = true");
  text.replace(text.find("time_model = \"table\""), 20, "time_model = \"fit\"");
  Scenario s = ScenarioLoader::load_string(text, "fast.toml");
  ASSERT_EQ(s.warnings.size(), 1u);
  EXPECT_EQ(s.warnings[0],
            "broccoli_picker 'picker': arm speed 3.6 m/s is outside the measured 2.2..3.4 m/s "
            "(extrapolated with the a + b/v fit)");
  s.run.replications = 2;
  const nlohmann::json j = ScenarioRunner::run(s).to_json();
  EXPECT_EQ(j["warnings"][0], s.warnings[0]);
}

TEST(ScenarioRunner, ParameterUncertaintyReachesTheCells) {
  std::string text = reference("broccoli_row.toml").text;
  text.replace(text.find("seed = 2024"), 11, "seed = 2024\nparameter_uncertainty = true");
  Scenario on = ScenarioLoader::load_string(text, "uncertain.toml");
  EXPECT_TRUE(on.run.parameter_uncertainty);
  EXPECT_TRUE(on.run.options().parameter_uncertainty);
  Scenario off = reference("broccoli_row.toml");
  on.run.replications = off.run.replications = 20;
  EXPECT_GT(ScenarioRunner::run(on).kpi("success_rate").half_width,
            2 * ScenarioRunner::run(off).kpi("success_rate").half_width);
}

TEST(ScenarioRunner, AKpiWithoutAValueInARunIsLeftOut) {
  // Two seconds are too short for a kale to reach the collector: no time in system, yet the
  // run gives its other KPIs, and a longer run gives them all.
  Scenario s =
      ScenarioLoader::load_file(fmt::format("{}/{}", CROPLINE_SCENARIOS_DIR, "kale_pipeline.toml"));
  s.run.replications = 2;
  s.run.warmup = engine::Time::zero();
  s.run.horizon = engine::Time::seconds(2);
  const RunSummary r = ScenarioRunner::run(s);
  EXPECT_THROW((void)r.kpi("time_in_system_s"), std::out_of_range);
  EXPECT_EQ(r.kpi("completed").mean, 0.0);
  s.run.horizon = engine::Time::seconds(600);
  EXPECT_EQ(ScenarioRunner::run(s).kpi("time_in_system_s").n, 2u);
}

}  // namespace
}  // namespace cropline::scenarios
