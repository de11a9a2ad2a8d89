#include <cmath>
#include <string>

#include "experiments/Sensitivity.hpp"
#include <fmt/format.h>
#include <gtest/gtest.h>

#include "engine/InputError.hpp"
#include "models/calibration/Fitted.hpp"
#include "models/calibration/SeedlingCalibration.hpp"
#include "scenarios/ScenarioLoader.hpp"

namespace cropline::experiments {
namespace {

scenarios::Scenario seedlings_at_25() {
  std::string text = scenarios::ScenarioLoader::load_file(
                         fmt::format("{}/seedling_transplanter.toml", CROPLINE_SCENARIOS_DIR))
                         .text;
  const std::string from = "frequency = \"15 /min\"";
  text.replace(text.find(from), from.size(), "frequency = \"25 /min\"\nallow_extrapolation = true");
  return scenarios::ScenarioLoader::load_string(text, "s25.toml");
}

TEST(Sensitivity, TheFailureScalingsMoveGoodItemsAsTheyShould) {
  const Sensitivity s = Sensitivity::run(seedlings_at_25(), "good_per_h", 2);
  // Failure scaling, the three gantry limits and the five geometry keys, two alternatives each.
  ASSERT_EQ(s.variants.size(), 18u);
  // 1500 attempts an hour; Table 6's 128-cell tomato fails 4.53 % at 15 /min, by a factor of
  // 1.528 at 25 /min under "integrity", 1 under "none" and 25/15 under "frequency".
  const auto& cal = models::fitted<models::SeedlingCalibration>();
  const auto& p = cal.performance(128, "tomato");
  const double fail = (p.counts[0] + p.counts[1] + p.counts[2] + p.counts[3]) / p.fed;
  const double k = cal.damage_factor(25, 1.2, 35);
  const double expected[2] = {1500 * fail * (k - 1), -1500 * fail * (25.0 / 15 - k)};
  for (int i = 0; i < 2; ++i) {
    const auto& v = s.variants[static_cast<std::size_t>(i)];
    EXPECT_EQ(v.key, "failure_scaling");
    ASSERT_FALSE(v.refused);
    // Paired by replication: the expected difference lies in the difference's 95 % interval.
    EXPECT_NEAR(v.difference.mean, expected[i], v.difference.half_width) << v.alternative;
  }
  // Slower axes cannot keep 2.4 s a seedling: refused with the cell's reason; faster ones
  // change next to nothing, the controller paces the cell (only where in its 2.4 s slot a
  // seedling lands moves, by less than a hundredth of a percent of the rate).
  EXPECT_EQ(*s.variants[2].refused,
            "seedling transplanter 'workcell': 25 plants/min needs a cycle of 2.400 s, but the "
            "gantry needs 2.431 s a seedling");
  EXPECT_LT(std::abs(s.variants[3].difference.mean), 1e-4 * s.base.mean);
  // Widest first; the refused alternatives counted.
  ASSERT_EQ(s.bars.size(), 9u);
  EXPECT_EQ(s.bars[0].key, "failure_scaling");
  EXPECT_NEAR(s.bars[0].high, s.variants[0].difference.mean, 1e-12);
  EXPECT_NEAR(s.bars[0].low, s.variants[1].difference.mean, 1e-12);
  EXPECT_EQ(s.bars[1].refused, 1u);
  // What the report stores reads back the same.
  EXPECT_EQ(Sensitivity::from_json(s.json()).json(), s.json());
}

TEST(Sensitivity, AFasterKaleArmGivesMoreKale) {
  const scenarios::Scenario kale = scenarios::ScenarioLoader::load_file(
      fmt::format("{}/kale_pipeline.toml", CROPLINE_SCENARIOS_DIR));
  const Sensitivity s = Sensitivity::run(kale, "good_per_h", 2);
  ASSERT_EQ(s.bars.front().key, "arm_speed");
  EXPECT_LT(s.bars.front().low, 0.0);
  EXPECT_GT(s.bars.front().high, 0.0);
  for (const auto& v : s.variants) {
    if (v.key != "arm_speed") continue;
    // 20 % slower or faster: good items move by more than their interval, in that direction.
    EXPECT_GT(std::abs(v.difference.mean), 10 * v.difference.half_width) << v.alternative;
  }
  // The table's rows end at their last figure.
  EXPECT_EQ(s.text().find(" \n"), std::string::npos) << s.text();
  EXPECT_THROW((void)Sensitivity::run(kale, "good_per_day"), InputError);
}

// The assumption column is as wide as its longest name, which holds the user's component name.
TEST(Sensitivity, ALongComponentNameKeepsTheColumnsInLine) {
  std::string text = scenarios::ScenarioLoader::load_file(
                         fmt::format("{}/kale_pipeline.toml", CROPLINE_SCENARIOS_DIR))
                         .text;
  const std::string from = "\"harvester\"", to = "\"harvester_over_the_long_pipeline\"";
  for (auto at = text.find(from); at != std::string::npos; at = text.find(from, at + to.size())) {
    text.replace(at, from.size(), to);
  }
  const Sensitivity s =
      Sensitivity::run(scenarios::ScenarioLoader::load_string(text, "long.toml"), "good_per_h", 2);
  const std::string table = s.text();
  // "harvester_over_the_long_pipeline.retry_failure_factor" is 53 characters, the longest, and
  // ["0.50 m", "0.30 m", "-0.10 m"] the longest alternative, 31.
  for (const std::string& row :
       {fmt::format("\n  {:<53} {:<31} {:>12}", "assumption", "alternative", "good_per_h"),
        fmt::format("\n  {:<53} {:<31} ", "harvester_over_the_long_pipeline.arm_speed", "0.111")}) {
    EXPECT_NE(table.find(row), std::string::npos) << row << "\n" << table;
  }
}

}  // namespace
}  // namespace cropline::experiments
