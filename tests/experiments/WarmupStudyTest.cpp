#include <string>

#include "experiments/WarmupStudy.hpp"
#include <gtest/gtest.h>

#include "engine/InputError.hpp"
#include "scenarios/ScenarioLoader.hpp"

namespace cropline::experiments {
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
  const scenarios::Scenario s =
      scenarios::ScenarioLoader::load_string(filling_buffer("0 s"), "fill.toml");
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
  const scenarios::Scenario s =
      scenarios::ScenarioLoader::load_string(filling_buffer("5 min"), "fill.toml");
  const WarmupStudy w = WarmupStudy::run(s, 1000, 1);
  EXPECT_EQ(w.verdict(), "enough");
  EXPECT_NEAR(w.series[0].mean_after_warmup, 101.0, 1e-9);
  EXPECT_NE(w.text().find("  The warm-up of 5 min is enough"), std::string::npos);
}

// A line whose queue grows without end has no steady state to find.
TEST(WarmupStudy, AGrowingQueueHasNotSettled) {
  std::string text = filling_buffer("0 s");
  text.replace(text.find("capacity = 100"), 14, "capacity = \"unbounded\"");
  const WarmupStudy w =
      WarmupStudy::run(scenarios::ScenarioLoader::load_string(text, "grow.toml"), 1000, 1);
  EXPECT_FALSE(w.series[0].mser.settled);
  EXPECT_EQ(w.verdict(), "not settled");
  EXPECT_TRUE(w.json()["suggested_warmup_s"].is_null());
  EXPECT_TRUE(w.json()["series"]["wip"]["settles_s"].is_null());
}

TEST(WarmupStudy, IntervalsShorterThanTheClocksTickAreRefused) {
  scenarios::Scenario s =
      scenarios::ScenarioLoader::load_string(filling_buffer("0 s"), "fill.toml");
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
    (void)WarmupStudy::run(scenarios::ScenarioLoader::load_string(text, "items.toml"));
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              "'filling buffer' runs to 500 items: a warm-up study measures the run in intervals "
              "of a known length, so give it a horizon (--horizon)");
  }
}

}  // namespace
}  // namespace cropline::experiments
