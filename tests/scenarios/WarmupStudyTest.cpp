#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "engine/InputError.hpp"
#include "scenarios/ScenarioLoader.hpp"
#include "scenarios/ScenarioRunner.hpp"
#include "scenarios/WarmupStudy.hpp"

namespace cropline::scenarios {
namespace {

// An item a second into a buffer of 100 before a 2 s press: the buffer fills at half an item
// a second, so the line's WIP climbs until 100 / (1 - 1/2) = 200 s and then stays at the
// buffer and the press, 101 items. Nothing in it is random.
std::string filling_buffer(const std::string& warmup) {
  return R"([scenario]
name = "filling buffer"
[run]
horizon = "2000 s"
warmup = ")" +
         warmup +
         R"("
replications = 2
[[component]]
type = "source"
name = "feed"
interarrival = "1 s"
[[component]]
type = "buffer"
name = "queue"
capacity = 100
[[component]]
type = "station"
name = "press"
process_time = "2 s"
[[component]]
type = "sink"
name = "out"
[[transfer]]
from = "feed"
to = "queue"
[[transfer]]
from = "queue"
to = "press"
[[transfer]]
from = "press"
to = "out"
)";
}

constexpr double kFill = 100 / (1.0 - 1.0 / 2.0);

TEST(WarmupStudy, AFillingBufferSettlesWhenItIsFull) {
  const Scenario s = ScenarioLoader::load_string(filling_buffer("0 s"), "fill.toml");
  const WarmupStudy w = WarmupStudy::run(s, 1000, 2);
  EXPECT_EQ(w.runs, 2u);
  EXPECT_DOUBLE_EQ(w.interval_s, 2.0);
  ASSERT_EQ(w.series.size(), 2u);
  const WarmupStudy::Series& wip = w.series[0];
  EXPECT_EQ(wip.name, "wip");
  // To the batch of five intervals in which the buffer fills.
  EXPECT_GE(wip.settles_s, kFill);
  EXPECT_LE(wip.settles_s, kFill + 5 * w.interval_s);
  EXPECT_TRUE(wip.mser.settled);
  EXPECT_NEAR(wip.mser.mean, 101.0, 1e-9);
  // Both runs are the same: the shift, the mean from 200 s on less the mean from 0, has no
  // spread.
  EXPECT_GT(wip.shift.mean, 4.0);
  EXPECT_NEAR(wip.shift.half_width, 0.0, 1e-9);
  EXPECT_EQ(wip.verdict(w.warmup_s), "short");
  EXPECT_EQ(w.verdict(), "short");
  ASSERT_TRUE(w.suggested_s());
  EXPECT_EQ(*w.suggested_s(), wip.settles_s);
  const std::string text = w.text();
  EXPECT_NE(text.find("  The warm-up of 0 s is short: the series settle after 200 s, and what "
                      "is left of the\n"),
            std::string::npos)
      << text;
  EXPECT_EQ(w.json()["series"]["wip"]["verdict"], "short");
  EXPECT_EQ(w.json()["verdict"], "short");
}

// A warm-up past the fill: the start-up left after it is nothing.
TEST(WarmupStudy, AWarmupPastTheFillIsEnough) {
  const Scenario s = ScenarioLoader::load_string(filling_buffer("5 min"), "fill.toml");
  const WarmupStudy w = WarmupStudy::run(s, 1000, 1);
  EXPECT_EQ(w.verdict(), "enough");
  EXPECT_NEAR(w.series[0].mean_after_warmup, 101.0, 1e-9);
  EXPECT_NE(w.text().find("  The warm-up of 5 min is enough"), std::string::npos);
}

// A line whose queue grows without end has no steady state to find.
TEST(WarmupStudy, AGrowingQueueHasNotSettled) {
  std::string text = filling_buffer("0 s");
  text.replace(text.find("capacity = 100"), 14, "capacity = \"unbounded\"");
  const WarmupStudy w = WarmupStudy::run(ScenarioLoader::load_string(text, "grow.toml"), 1000, 1);
  EXPECT_FALSE(w.series[0].mser.settled);
  EXPECT_EQ(w.verdict(), "not settled");
  EXPECT_TRUE(w.json()["suggested_warmup_s"].is_null());
  EXPECT_TRUE(w.json()["series"]["wip"]["settles_s"].is_null());
}

TEST(WarmupStudy, IntervalsShorterThanTheClocksTickAreRefused) {
  Scenario s = ScenarioLoader::load_string(filling_buffer("0 s"), "fill.toml");
  s.run.horizon = engine::Time::from_ticks(999);
  try {
    (void)WarmupStudy::run(s, 1000);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              "'filling buffer' runs 0.000000999 s in all, less than 1000 intervals of the "
              "clock's 1 ns: fewer --intervals or a longer --horizon");
  }
  s.run.horizon = engine::Time::from_ticks(1000);
  EXPECT_DOUBLE_EQ(WarmupStudy::run(s, 1000, 1).interval_s, 1e-9);
}

TEST(WarmupStudy, ARunToAnItemCountIsRefused) {
  std::string text = filling_buffer("0 s");
  text.replace(text.find("horizon = \"2000 s\""), 18, "items = 500");
  try {
    (void)WarmupStudy::run(ScenarioLoader::load_string(text, "items.toml"));
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              "'filling buffer' runs to 500 items: a warm-up study measures the run in intervals "
              "of a known length, so give it a horizon (--horizon)");
  }
}

// The study of runs already made is the study that makes them: `cropline run` judges its
// warm-up from its own runs as `cropline warmup` does.
TEST(WarmupStudy, OfRunsMadeIsTheStudyThatMakesThem) {
  const Scenario s = ScenarioLoader::load_string(filling_buffer("0 s"), "fill.toml");
  std::vector<models::LineResult> results;
  for (std::uint64_t r = 0; r < 2; ++r) {
    results.push_back(
        ScenarioRunner::run_replication(s, r, nullptr, models::ParameterGroups::all(), 1000));
  }
  EXPECT_EQ(WarmupStudy::of(s, results).json().dump(), WarmupStudy::run(s, 1000, 1).json().dump());
  results[1] = ScenarioRunner::run_replication(s, 1, nullptr, models::ParameterGroups::all(), 500);
  EXPECT_THROW((void)WarmupStudy::of(s, results), std::invalid_argument);
}

TEST(WarmupStudy, TheCheckOfARunHoldsAtMostAMillionIntervalValues) {
  const Scenario s = ScenarioLoader::load_string(filling_buffer("0 s"), "fill.toml");
  EXPECT_EQ(WarmupStudy::check_intervals(s, 2), 1000u);
  EXPECT_EQ(WarmupStudy::check_intervals(s, 1000), 1000u);
  EXPECT_EQ(WarmupStudy::check_intervals(s, 1001), 999u);
  EXPECT_EQ(WarmupStudy::check_intervals(s, 4000), 250u);
  EXPECT_EQ(WarmupStudy::check_intervals(s, 10'000), 100u);
  EXPECT_EQ(WarmupStudy::check_intervals(s, 10'001), 0u);  // too coarse for MSER-5
  EXPECT_EQ(WarmupStudy::check_intervals(s, 1), 0u);       // no noise to weigh a shift by
  std::string text = filling_buffer("0 s");
  text.replace(text.find("horizon = \"2000 s\""), 18, "items = 500");
  EXPECT_EQ(WarmupStudy::check_intervals(ScenarioLoader::load_string(text, "items.toml"), 2), 0u);
}

TEST(WarmupStudy, WhatARunSaysOfAShortWarmupAndOfALineThatDoesNotSettle) {
  const WarmupStudy shorter =
      WarmupStudy::run(ScenarioLoader::load_string(filling_buffer("0 s"), "fill.toml"), 1000, 1);
  // Nothing is random, so there is no noise, and both series move: WIP by the buffer's fill
  // (from 0 s its mean takes in a ramp to 101 items over 200 s, about 50.5 items on average, to
  // within the one in the press), throughput by the first item's 3 s to come out.
  const double wip = shorter.series[0].shift.mean, throughput = shorter.series[1].shift.mean;
  EXPECT_NEAR(wip, 101 - (50.5 * kFill + 101 * (2000 - kFill)) / 2000, 0.1);
  EXPECT_EQ(fmt::format("{:+.3g} {:+.3g}", wip, throughput), "+5.05 +1.8");
  EXPECT_EQ(shorter.warning().value_or(""),
            "the warm-up of 0 s is short: the runs settle after 200 s (MSER-5), and starting "
            "there moves wip by +5.05 against the runs' noise of +- 0, throughput_per_h by +1.8 "
            "against the runs' noise of +- 0; the means carry part of the start-up. Make [run] "
            "warmup at least 200 s (`cropline warmup` shows the series)");
  const nlohmann::json j = shorter.check_json();
  EXPECT_EQ(j["verdict"], "short");
  EXPECT_EQ(j["intervals"], 1000);
  EXPECT_EQ(j["suggested_warmup_s"], 200.0);
  EXPECT_EQ(j["series"]["wip"]["verdict"], "short");
  EXPECT_EQ(j["series"]["throughput_per_h"]["verdict"], "short");
  EXPECT_FALSE(j["series"]["wip"].contains("values"));

  EXPECT_FALSE(
      WarmupStudy::run(ScenarioLoader::load_string(filling_buffer("5 min"), "fill.toml"), 1000, 1)
          .warning());

  std::string text = filling_buffer("0 s");
  text.replace(text.find("capacity = 100"), 14, "capacity = \"unbounded\"");
  const WarmupStudy growing =
      WarmupStudy::run(ScenarioLoader::load_string(text, "grow.toml"), 1000, 1);
  EXPECT_EQ(growing.warning().value_or(""),
            "wip is still changing halfway through the runs (MSER-5): a line with no steady "
            "state, such as a queue that grows without bound, or runs too short to tell; every "
            "mean depends on the horizon (`cropline warmup` shows the series)");
  EXPECT_TRUE(growing.check_json()["suggested_warmup_s"].is_null());
}

}  // namespace
}  // namespace cropline::scenarios
