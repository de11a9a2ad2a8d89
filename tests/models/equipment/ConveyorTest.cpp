#include <stdexcept>

#include <gtest/gtest.h>

#include "engine/ConfidenceInterval.hpp"
#include "models/equipment/Conveyor.hpp"
#include "models/equipment/MachineState.hpp"
#include "models/line/Components.hpp"
#include "models/line/Line.hpp"
#include "tests/models/equipment/BreakdownTestSupport.hpp"

namespace cropline::models {
namespace {

using engine::Distribution;
using engine::Simulation;
using engine::Time;
using namespace engine::literals;

// Scheduled items -> conveyor -> station (constant time) -> sink; returns the end time.
Time run_through(const Conveyor::Spec& belt, std::vector<Time> arrivals, double station_s,
                 std::uint64_t items) {
  LineSpec s;
  s.components = {
      Source::Spec{"feed", Source::Mode::schedule, {}, std::move(arrivals), {}}, belt,
      Station::Spec{"m", engine::in_seconds(Distribution::constant(station_s)), 1, {}, {}},
      Sink::Spec{"out"}};
  s.transfers = {{"feed", belt.name}, {belt.name, "m"}, {"m", "out"}};
  Simulation sim(1);
  Line line(sim, s);
  (void)line.run({0_s, std::nullopt, items});
  return sim.now();
}

Conveyor::Spec belt(Conveyor::Kind kind) {
  return {
      "belt",      kind, engine::units::m(1.0), engine::units::m_per_s(0.5), engine::units::m(0.25),
      Time::zero()};  // 2 s transit, 4 places
}

TEST(Conveyor, CapacityFollowsFromLengthAndPitch) {
  EXPECT_EQ(Conveyor::capacity_of({"c",
                                   Conveyor::Kind::accumulating,
                                   engine::units::m(1.0),
                                   engine::units::m_per_s(0.1),
                                   engine::units::m(0.1),
                                   {}}),
            10u);
  EXPECT_EQ(Conveyor::capacity_of({"c",
                                   Conveyor::Kind::accumulating,
                                   engine::units::m(0.95),
                                   engine::units::m_per_s(0.1),
                                   engine::units::m(0.1),
                                   {}}),
            9u);
  Simulation sim;
  try {
    Conveyor c(sim, {"short",
                     Conveyor::Kind::accumulating,
                     engine::units::m(0.05),
                     engine::units::m_per_s(0.1),
                     engine::units::m(0.1),
                     {}});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(),
                 "conveyor 'short' holds no item: length 0.05 m is shorter than the pitch 0.1 m");
  }
}

TEST(Conveyor, TransitTimeIsLengthOverSpeed) {
  // One item: 2 s on the belt, 1 s on the station.
  EXPECT_EQ(run_through(belt(Conveyor::Kind::accumulating), {0_s}, 1.0, 1), 3_s);
  Simulation sim;
  EXPECT_EQ(Conveyor(sim, belt(Conveyor::Kind::accumulating)).transit_time(), 2_s);
}

TEST(Conveyor, AccumulatingBeltQueuesAtTheEnd) {
  // Items at 0, 0.5 and 2.4 s; the station takes 1.5 s. Item 1 waits at the end from 2.5 s to
  // 3.5 s while the belt runs on: item 2 reaches the end at 4.4 s and starts at 5 s.
  EXPECT_EQ(run_through(belt(Conveyor::Kind::accumulating), {0_s, 0.5_s, 2.4_s}, 1.5, 3), 6.5_s);
}

TEST(Conveyor, NonAccumulatingBeltStopsWithItsHead) {
  // Same items: the belt stops from 2.5 s to 3.5 s while item 1 waits, so item 2, then 0.95 m
  // from the end, arrives at 5.4 s instead of 4.4 s.
  EXPECT_EQ(run_through(belt(Conveyor::Kind::non_accumulating), {0_s, 0.5_s, 2.4_s}, 1.5, 3),
            6.9_s);
}

TEST(Conveyor, EntrySpacingLimitsTheRateToSpeedOverPitch) {
  // Saturated feed, fast station: one item per pitch / speed = 0.5 s after the first transit.
  LineSpec s;
  s.components = {Source::Spec{"feed", Source::Mode::saturated, {}, {}, {}},
                  belt(Conveyor::Kind::accumulating),
                  Station::Spec{"m", engine::in_seconds(Distribution::constant(0.1)), 1, {}, {}},
                  Sink::Spec{"out"}};
  s.transfers = {{"feed", "belt"}, {"belt", "m"}, {"m", "out"}};
  Simulation sim(1);
  Line line(sim, s);
  (void)line.run({0_s, std::nullopt, 50});
  EXPECT_EQ(sim.now(), 2_s + 0.1_s + 0.5_s * 49);
}

TEST(Conveyor, LongRunsDoNotStallOnRounding) {
  // After a day a belt has moved 43 km: its position carries only about 10 digits after the
  // metre, and the waits to reach an item's exit must still make progress.
  LineSpec s;
  s.components = {Source::Spec{"feed", Source::Mode::saturated, {}, {}, {}},
                  belt(Conveyor::Kind::non_accumulating),
                  Station::Spec{"m", engine::in_seconds(Distribution::constant(0.7)), 1, {}, {}},
                  Sink::Spec{"out"}};
  s.transfers = {{"feed", "belt"}, {"belt", "m"}, {"m", "out"}};
  Simulation sim(1);
  Line line(sim, s);
  const LineResult r = line.run({0_s, 24_h, std::nullopt});
  // The belt delivers one item per 0.5 s, the station takes 0.7 s: the station paces the line.
  EXPECT_NEAR(static_cast<double>(r.completed), 24 * 3600 / 0.7, 5);
}

TEST(Conveyor, IndexingChainMovesOnePitchPerIndex) {
  // Four positions, 1.5 s per index: the first item leaves after 6 s, then one per index.
  const Conveyor::Spec chain{"chain",
                             Conveyor::Kind::indexing,
                             engine::units::m(0.4),
                             engine::units::m_per_s(0.0),
                             engine::units::m(0.1),
                             1.5_s};
  LineSpec s;
  s.components = {Source::Spec{"feed", Source::Mode::saturated, {}, {}, {}}, chain,
                  Sink::Spec{"out"}};
  s.transfers = {{"feed", "chain"}, {"chain", "out"}};
  Simulation sim(1);
  Line line(sim, s);
  (void)line.run({0_s, std::nullopt, 20});
  EXPECT_EQ(sim.now(), 6_s + 1.5_s * 19);
  Simulation other;
  EXPECT_EQ(Conveyor(other, chain).transit_time(), 6_s);
}

TEST(Conveyor, ItsContentIsWhatIsAboard) {
  // Items every 1 s onto a free 2 s belt, taken at once at its end: by Little's law one item
  // a second for 2 s each is 2 aboard, less the first second's missing item over the 900 s
  // window; never more than 2, because at the instants where an item leaves as the next
  // enters the exit goes first (the entry first would read 3 for no time), and never the 4
  // that fill it.
  std::vector<Time> arrivals;
  for (int i = 0; i < 1000; ++i) arrivals.push_back(Time::seconds(i));
  LineSpec s;
  s.components = {Source::Spec{"feed", Source::Mode::schedule, {}, arrivals, {}},
                  belt(Conveyor::Kind::accumulating), Sink::Spec{"out"}};
  s.transfers = {{"feed", "belt"}, {"belt", "out"}};
  Simulation sim(1);
  Line line(sim, s);
  const LineResult r = line.run({0_s, 900_s, std::nullopt});
  const LineResult::Content& c = r.buffers.at("belt");
  EXPECT_NEAR(c.mean, 2.0 - 1.0 / 900, 1e-9);
  EXPECT_EQ(c.max, 2.0);
  EXPECT_EQ(c.full_share, 0.0);
  // A saturated feed behind a 0.7 s station: the belt fills and stays full (4 places).
  LineSpec b;
  b.components = {Source::Spec{"feed", Source::Mode::saturated, {}, {}, {}},
                  belt(Conveyor::Kind::accumulating),
                  Station::Spec{"m", engine::in_seconds(Distribution::constant(0.7)), 1, {}, {}},
                  Sink::Spec{"out"}};
  b.transfers = {{"feed", "belt"}, {"belt", "m"}, {"m", "out"}};
  Simulation sim2(1);
  Line blocked(sim2, b);
  const LineResult full = blocked.run({60_s, 600_s, std::nullopt});
  EXPECT_EQ(full.buffers.at("belt").max, 4.0);
  EXPECT_GT(full.buffers.at("belt").full_share, 0.9);
}

// A saturated feed onto a 1 m belt at 0.1 m/s with a 0.1 m pitch (10 places, an item off
// every second it runs, each 10 s aboard), which works 50.5 s of every 100 s: standing still
// it keeps its items, so it hands on one a second of running. The window, from 1010.25 s to
// 2010.25 s, spans running times 515.25 s to 1020.25 s, in which items reach the end at
// 516, 517, ..., 1020 s: 505 items, 1818 an hour, and the belt's row reads idle 49.5 % of
// the time.
TEST(Conveyor, ABeltOnACalendarStandsStillOutsideItsWindows) {
  Conveyor::Spec b{"belt",
                   Conveyor::Kind::accumulating,
                   engine::units::m(1.0),
                   engine::units::m_per_s(0.1),
                   engine::units::m(0.1),
                   {}};
  LineSpec s;
  s.components = {Source::Spec{"feed", Source::Mode::saturated, {}, {}, {}}, b, Sink::Spec{"out"}};
  s.transfers = {{"feed", "belt"}, {"belt", "out"}};
  s.calendars.emplace("half", ShiftCalendar(100_s, {{0_s, 50.5_s}}));
  s.component_calendars["belt"] = "half";
  Simulation sim(1);
  Line line(sim, s);
  const LineResult r = line.run({1010.25_s, 1000_s, std::nullopt});
  EXPECT_EQ(r.completed, 505u);
  EXPECT_NEAR(r.throughput_per_h, 1818.0, 1e-9);
  ASSERT_EQ(r.machines.back().name, "belt");
  EXPECT_NEAR(r.machines.back().shares[MachineState::idle], 0.495, 1e-12);
}

// A saturated feed onto a 1 m belt at 0.1 m/s, 0.1 m pitch, that breaks down as `modes`
// say, straight into a sink: over 10 replications of `window`, the 99 % intervals of the rate
// handed on (items a second) and of the belt's failed share must hold `rate`, the first
// narrower than 3 % of it.
void expect_belt_up(std::optional<BreakdownSpec> first, std::vector<BreakdownSpec> more,
                    std::uint64_t seed, Time window, double rate) {
  Conveyor::Spec b{"belt",
                   Conveyor::Kind::accumulating,
                   engine::units::m(1.0),
                   engine::units::m_per_s(0.1),
                   engine::units::m(0.1),
                   {}};
  b.breakdowns = std::move(first);
  b.failure_modes = std::move(more);
  LineSpec s;
  s.components = {Source::Spec{"feed", Source::Mode::saturated, {}, {}, {}}, b, Sink::Spec{"out"}};
  s.transfers = {{"feed", "belt"}, {"belt", "out"}};
  std::vector<double> rates, failed;
  for (std::uint64_t rep = 0; rep < 10; ++rep) {
    Simulation sim(seed, rep);
    Line line(sim, s);
    const LineResult r = line.run({1000_s, window, std::nullopt});
    rates.push_back(r.throughput_per_h / 3600);
    failed.push_back(r.machines.back().shares[MachineState::failed]);
  }
  const auto rate_ci = engine::ConfidenceInterval::student_t(rates, 0.99);
  const auto failed_ci = engine::ConfidenceInterval::student_t(failed, 0.99);
  EXPECT_TRUE(rate_ci.contains(rate)) << rate_ci.lower() << " " << rate_ci.upper();
  EXPECT_LT(rate_ci.half_width, 0.03 * rate);
  EXPECT_TRUE(failed_ci.contains(1 - rate)) << failed_ci.lower() << " " << failed_ci.upper();
}

// A belt's failures count in calendar time.
BreakdownSpec exponential_failures(double mtbf, double mttr) {
  return testing::exponential_breakdowns(mtbf, mttr, BreakdownSpec::Clock::calendar);
}

// The same belt, always on shift, fails after 200 s of calendar time on average and is
// repaired in 50 s (both exponential): it stands still a fifth of the time and loses nothing
// else, so it hands on 0.8 items a second. Its up and down times alternate as a renewal
// process whose share up over T has asymptotic variance 2 u^2 d^2 / ((u + d)^3 T) = 12.8 / T:
// 1e5 s give a standard deviation of 0.011 per replication, and the 99 % interval of 10
// replications is 1.5 % of the rate.
TEST(Conveyor, ABeltThatBreaksDownStandsStillForItsRepairs) {
  expect_belt_up(exponential_failures(200, 50), {}, 77, 100000_s, 0.8);
}

// An indexing chain on the same calendar starts no index outside its windows: 1 s indexes,
// 50 a window, one item off each, 1800 an hour.
TEST(Conveyor, AChainOnACalendarIndexesOnlyInsideItsWindows) {
  const Conveyor::Spec chain{"chain",
                             Conveyor::Kind::indexing,
                             engine::units::m(0.4),
                             engine::units::m_per_s(0.0),
                             engine::units::m(0.1),
                             1_s};
  LineSpec s;
  s.components = {Source::Spec{"feed", Source::Mode::saturated, {}, {}, {}}, chain,
                  Sink::Spec{"out"}};
  s.transfers = {{"feed", "chain"}, {"chain", "out"}};
  s.calendars.emplace("half", ShiftCalendar(100_s, {{0.25_s, 50.25_s}}));
  s.component_calendars["chain"] = "half";
  Simulation sim(1);
  Line line(sim, s);
  const LineResult r = line.run({1000_s, 1000_s, std::nullopt});
  EXPECT_EQ(r.completed, 500u);
}

// The same belt with a second failure mode (a torn belt every 400 s, mended in 100 s), each on
// its own clock: it runs only while both are up, 0.8 x 0.8 = 0.64 of the time for two
// independent alternating processes, so it hands on 0.64 items a second and is failed 0.36.
TEST(Conveyor, TwoFailureModesStopTheBeltWhileEitherIsDown) {
  BreakdownSpec torn = exponential_failures(400, 100);
  torn.mode = "torn";
  expect_belt_up(exponential_failures(200, 50), {torn}, 78, 200000_s, 0.64);
}

}  // namespace
}  // namespace cropline::models
