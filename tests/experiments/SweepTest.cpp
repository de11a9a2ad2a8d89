#include "experiments/Sweep.hpp"
#include <gtest/gtest.h>

#include "models/line/Components.hpp"
#include "scenarios/ScenarioError.hpp"

namespace cropline::experiments {
namespace {

const std::string kDir = CROPLINE_SWEEPS_DIR;

TEST(Sweep, ExpandsEachStudyToItsCartesianProduct) {
  const Sweep s = Sweep::load_file(kDir + "/examples.toml");
  ASSERT_EQ(s.points.size(), 6u);  // 3 buffer sizes x 1 horizon, 3 repair times x 1 horizon
  EXPECT_EQ(s.points[0].values.at("component.b1.capacity"), "1");
  EXPECT_EQ(s.points[2].values.at("component.b1.capacity"), "4");
  EXPECT_EQ(
      models::LineSpec::get<models::Buffer>(s.points[2].scenario.line.components[2])->capacity, 4u);
  // The range 10 s .. 50 s by 20 s.
  EXPECT_EQ(s.points[3].values.at("component.press.breakdowns.time_to_repair.mean"), "10 s");
  EXPECT_EQ(s.points[5].values.at("component.press.breakdowns.time_to_repair.mean"), "50 s");
  const auto& press =
      *models::LineSpec::get<models::Station>(s.points[5].scenario.line.components[1]);
  EXPECT_DOUBLE_EQ(press.breakdowns->time_to_repair.canonical().mean(), 50.0);
  // Every point: the sweep's seed and replications (common random numbers), its own hash of
  // its study and text, which does not hold the replication count.
  for (const auto& p : s.points) {
    EXPECT_EQ(p.scenario.run.seed, 11u);
    EXPECT_EQ(p.scenario.run.replications, 4u);
    EXPECT_EQ(p.hash.size(), 16u);
    EXPECT_EQ(p.hash, Sweep::hash_text(p.study_name + "\n" + p.resolved_text));
    EXPECT_EQ(p.resolved_text.find("replications = 4"), std::string::npos);
  }
  EXPECT_NE(s.points[0].hash, s.points[1].hash);
}

// The messages a sweep fails with; "accepted" if it loads.
std::string load_error(const std::string& text) {
  try {
    (void)Sweep::load_string(text, "bad.toml", kDir);
  } catch (const scenarios::ScenarioError& e) {
    return e.what();
  }
  return "accepted";
}

TEST(Sweep, BadPathsAreNamedWithTheirPlace) {
  const std::string text = R"(
[sweep]
name = "bad"

[[study]]
base = "../../scenarios/examples/three_station_line.toml"
[[study.parameter]]
path = "component.b3.capacity"
values = [1]
)";
  EXPECT_EQ(load_error(text),
            "bad.toml:7:1: error: parameter 'component.b3.capacity': the base scenario has no "
            "component 'b3'; did you mean 'b1'?");
}

TEST(Sweep, AValueTheScenarioRefusesIsReportedForItsPoint) {
  const std::string text = R"(
[sweep]
name = "bad"

[[study]]
base = "../../scenarios/examples/three_station_line.toml"
[[study.parameter]]
path = "component.b1.capacity"
values = [0]
)";
  const std::string error = load_error(text);
  EXPECT_NE(error.find("'capacity' of buffer 'b1' must be at least 1, found 0"), std::string::npos)
      << error;
}

}  // namespace
}  // namespace cropline::experiments
