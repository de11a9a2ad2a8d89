#include <cstdint>
#include <vector>

#include <gtest/gtest.h>

#include "engine/Counter.hpp"
#include "engine/Time.hpp"
#include "engine/TimeWeighted.hpp"
#include "models/equipment/IntervalMeter.hpp"

namespace cropline::models {
namespace {

using engine::Time;

// A line's flow as the sources and sinks change it, each change heard first, as
// FlowStats::add_wip does.
struct MeteredFlow {
  engine::TimeWeighted wip;
  engine::Counter completed;
  IntervalMeter meter;
  MeteredFlow(Time end, std::uint32_t n) : meter(wip, completed, Time::zero(), end, n) {}
  void add(Time now, double delta) {
    meter.before_change(now);
    wip.add(now, delta);
  }
  void complete(Time now) {
    add(now, -1);
    completed.add();
  }
  void reset(Time now) {
    meter.before_reset(now);
    wip.reset(now);
    completed.reset();
  }
};

// Ten seconds in five intervals of 2 s, worked by hand: an item in at 1 s and at 2 s, one out
// at 2 s (on the first interval's end, so in it) and at 3.5 s, the warm-up's reset at 5 s,
// three in at 7 s.
TEST(IntervalMeter, EachIntervalHasItsWipAreaAndItsCompletionsAcrossTheReset) {
  MeteredFlow flow(Time::seconds(10), 5);
  flow.add(Time::seconds(1), 1);
  flow.add(Time::seconds(2), 1);
  flow.complete(Time::seconds(2));
  flow.complete(Time::seconds(3.5));
  flow.reset(Time::seconds(5));
  flow.add(Time::seconds(7), 3);
  const std::vector<IntervalMeter::Interval> out = flow.meter.finish(Time::seconds(10));
  ASSERT_EQ(out.size(), 5u);
  const double wip[] = {1.0 / 2, 1.5 / 2, 0, 3.0 / 2, 6.0 / 2};
  const std::uint64_t completed[] = {1, 1, 0, 0, 0};
  for (std::size_t k = 0; k < 5; ++k) {
    EXPECT_DOUBLE_EQ(out[k].wip, wip[k]) << k;
    EXPECT_EQ(out[k].completed, completed[k]) << k;
  }
}

// 10 ns in three intervals end at 3, 6 and 10 ns: the remainder goes to the last. A completion
// at an end counts in the interval that ends there.
TEST(IntervalMeter, TheRemainderOfTheDivisionGoesToTheLaterIntervals) {
  MeteredFlow flow(Time::from_ticks(10), 3);
  flow.add(Time::zero(), 4);
  for (const Time::rep t : {3, 4, 6, 7}) flow.complete(Time::from_ticks(t));
  const std::vector<IntervalMeter::Interval> out = flow.meter.finish(Time::from_ticks(10));
  ASSERT_EQ(out.size(), 3u);
  EXPECT_EQ(out[0].completed, 1u);
  EXPECT_EQ(out[1].completed, 2u);
  EXPECT_EQ(out[2].completed, 1u);
  // 4 items for 3 ns; 3 for 1 ns and 2 for 2 ns; 1 for 1 ns and none for 3 ns. The areas are
  // differences of running sums in item-seconds, exact to a few units in the last place.
  EXPECT_NEAR(out[0].wip, 4.0, 1e-12);
  EXPECT_NEAR(out[1].wip, 7.0 / 3, 1e-12);
  EXPECT_NEAR(out[2].wip, 1.0 / 4, 1e-12);
}

// A run with no change after its start: every interval at the starting level.
TEST(IntervalMeter, ARunWithoutChangesIsFlat) {
  MeteredFlow flow(Time::seconds(1), 4);
  const std::vector<IntervalMeter::Interval> out = flow.meter.finish(Time::seconds(1));
  ASSERT_EQ(out.size(), 4u);
  for (const auto& i : out) {
    EXPECT_EQ(i.wip, 0.0);
    EXPECT_EQ(i.completed, 0u);
  }
}

}  // namespace
}  // namespace cropline::models
