#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "engine/Counter.hpp"
#include "engine/StateTimer.hpp"
#include "engine/Tally.hpp"
#include "engine/TimeWeighted.hpp"

namespace cropline::engine {
namespace {

using namespace literals;

TEST(Tally, WelfordMatchesTheTwoPassFormula) {
  const std::vector<double> xs = {2.86, 2.57, 2.33, 2.31, 2.27};
  Tally t;
  for (double x : xs) t.add(x);
  double mean = 0;
  for (double x : xs) mean += x;
  mean /= static_cast<double>(xs.size());
  double ss = 0;
  for (double x : xs) ss += (x - mean) * (x - mean);
  EXPECT_EQ(t.count(), 5u);
  EXPECT_NEAR(t.mean(), mean, 1e-15);
  EXPECT_NEAR(t.variance(), ss / 4, 1e-15);
  EXPECT_DOUBLE_EQ(t.min(), 2.27);
  EXPECT_DOUBLE_EQ(t.max(), 2.86);
}

TEST(Tally, StaysAccurateWithALargeOffset) {
  // The naive sum-of-squares formula loses every digit here.
  Tally t;
  for (int i = 0; i < 1000; ++i) t.add(1e9 + (i % 2));
  EXPECT_NEAR(t.mean(), 1e9 + 0.5, 1e-6);
  EXPECT_NEAR(t.variance(), 0.25 * 1000 / 999, 1e-9);
}

TEST(Tally, EmptyIsNaNAndResetClears) {
  Tally t;
  EXPECT_TRUE(std::isnan(t.mean()));
  t.add(1);
  EXPECT_TRUE(std::isnan(t.variance()));
  t.reset();
  EXPECT_EQ(t.count(), 0u);
}

TEST(TimeWeighted, AveragesALevelOverTime) {
  TimeWeighted wip;
  wip.set(2_s, 1);   // 0 over [0, 2)
  wip.set(6_s, 3);   // 1 over [2, 6)
  wip.add(8_s, -3);  // 3 over [6, 8), then 0
  EXPECT_DOUBLE_EQ(wip.mean(10_s), (0 * 2 + 1 * 4 + 3 * 2 + 0 * 2) / 10.0);
  EXPECT_DOUBLE_EQ(wip.max(), 3);
}

TEST(TimeWeighted, ResetStartsAWindowWithTheCurrentLevel) {
  TimeWeighted wip;
  wip.set(1_s, 5);
  wip.reset(4_s);  // end of warm-up
  wip.set(6_s, 1);
  EXPECT_DOUBLE_EQ(wip.mean(8_s), (5 * 2 + 1 * 2) / 4.0);
  EXPECT_EQ(wip.start(), 4_s);
}

TEST(StateTimer, SharesAddUpAndResetStartsAWindow) {
  enum { busy, blocked, starved };
  StateTimer t({"busy", "blocked", "starved"}, starved);
  t.set(1_s, busy);
  t.set(4_s, blocked);
  t.set(5_s, busy);
  EXPECT_EQ(t.time_in(busy, 10_s), 8_s);
  EXPECT_EQ(t.time_in(blocked, 10_s), 1_s);
  EXPECT_EQ(t.time_in(starved, 10_s), 1_s);
  EXPECT_DOUBLE_EQ(t.share(busy, 10_s) + t.share(blocked, 10_s) + t.share(starved, 10_s), 1.0);
  t.reset(10_s);
  t.set(12_s, starved);
  EXPECT_DOUBLE_EQ(t.share(busy, 14_s), 0.5);
  EXPECT_DOUBLE_EQ(t.share(starved, 14_s), 0.5);
  EXPECT_THROW(t.set(15_s, 7), std::out_of_range);
}

// The first five states' totals live in the timer itself and the others on the heap: a timer
// of seven states counts each of them, across that border, and resets them all.
TEST(StateTimer, StatesBeyondTheFifthAreTimedAndReset) {
  StateTimer t({"s0", "s1", "s2", "s3", "s4", "s5", "s6"}, 6);
  EXPECT_EQ(t.state_count(), 7u);
  for (int k = 0; k < 7; ++k) t.set(Time::seconds(1 + k * (k + 1) / 2.0), std::size_t(k));
  // In state 6 first for 1 s, then state k for k + 1 s (k = 0 .. 5), then state 6 again.
  for (int k = 0; k < 6; ++k) {
    EXPECT_EQ(t.time_in(std::size_t(k), 30_s), Time::seconds(k + 1)) << "state " << k;
  }
  EXPECT_EQ(t.time_in(6, 30_s), 1_s + (30_s - 22_s));
  EXPECT_EQ(t.shares(30_s).size(), 7u);
  t.reset(30_s);
  t.set(31_s, 5);
  EXPECT_EQ(t.time_in(6, 32_s), 1_s);
  EXPECT_EQ(t.time_in(5, 32_s), 1_s);
  EXPECT_EQ(t.time_in(0, 32_s), 0_s);
  EXPECT_DOUBLE_EQ(t.share(5, 32_s), 0.5);
  try {
    t.set(33_s, 7);
    FAIL() << "state 7 of 7 was accepted";
  } catch (const std::out_of_range& e) {
    EXPECT_STREQ(e.what(), "state 7 out of range: the timer has 7 states");
  }
}

TEST(Counter, CountsAndResets) {
  Counter c;
  c.add();
  c.add(4);
  EXPECT_EQ(c.value(), 5u);
  c.reset();
  EXPECT_EQ(c.value(), 0u);
}

}  // namespace
}  // namespace cropline::engine
