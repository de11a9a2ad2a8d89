// Described workcells in the simulator: outcomes from the bound crop model, and random
// durations against the rates they imply.

#include <algorithm>
#include <cmath>
#include <map>

#include <gtest/gtest.h>

#include "engine/ConfidenceInterval.hpp"
#include "models/calibration/Fitted.hpp"
#include "models/cells/Workcell.hpp"
#include "models/equipment/MachineState.hpp"
#include "models/equipment/Sink.hpp"
#include "models/equipment/Source.hpp"
#include "models/line/Line.hpp"
#include "tests/models/cells/CellTestSupport.hpp"
#include "tests/models/equipment/BreakdownTestSupport.hpp"

namespace cropline::models {
namespace {

using namespace engine::literals;

using testing::op;
using testing::transplanter;

BreakdownSpec working_failures(double mtbf, double mttr) {
  return testing::exponential_breakdowns(mtbf, mttr, BreakdownSpec::Clock::working);
}

// The machine-state table of a run, by row name.
std::map<std::string, std::vector<double>> machine_rows(const LineResult& r) {
  std::map<std::string, std::vector<double>> rows;
  for (const auto& m : r.machines) rows[m.name] = m.shares;
  return rows;
}

TEST(Workcell, OutcomesComeFromTheBoundCropModel) {
  // 128-cell tomato at 20 /min: each failure mode of Table 6 scaled by the loss of integrity.
  const SeedlingCrop crop(transplanter(engine::Distribution::constant(1.2)).crop.seedling,
                          fitted<SeedlingCalibration>());
  double fail = 0;
  for (double p : crop.failure_probabilities()) fail += p;
  const auto r =
      testing::run_cell<Workcell>(transplanter(engine::Distribution::constant(1.2)), 4, 0_s, 2_h);
  const double n = testing::attempts(r);
  EXPECT_NEAR(testing::success_rate(r), 1 - fail, 4 * std::sqrt(fail * (1 - fail) / n));
  // A failed seedling is counted by its mode and not delivered.
  for (const auto& x : r) {
    std::uint64_t failed = 0;
    for (const auto& [kind, count] : x.failures) failed += count;
    EXPECT_EQ(x.good + failed, x.attempts);
    EXPECT_EQ(x.failures.size(), 4u);
  }
  // Run deterministic, every seedling is planted.
  RunOptions ideal;
  ideal.deterministic = true;
  const auto d = testing::run_cell<Workcell>(transplanter(engine::Distribution::constant(1.2)), 1,
                                             0_s, 1_h, 1, ideal);
  EXPECT_EQ(d[0].good, d[0].attempts);
}

TEST(Workcell, ARandomDurationGivesItsMeanCycle) {
  // Transfer uniform on 0.8..1.6 s: the cycle is 0.5 + 1.2 + 0.4 + 1.0 = 3.1 s on average,
  // with the transfer's variance s2 = 0.8^2 / 12 per item. The time per item is the slope of
  // the items' times, a random walk, whose least-squares slope has variance 6 s2 / (5 m) over
  // m items; pooled over n items of 4 runs, within 4 standard errors sqrt(6 s2 / (5 n)).
  const auto r = testing::run_cell<Workcell>(transplanter(engine::Distribution::uniform(0.8, 1.6)),
                                             4, 0_s, 4_h);
  double cycle = 0, n = 0;
  for (const auto& x : r) {
    cycle += x.time_per_attempt_s * double(x.attempts);
    n += double(x.attempts);
  }
  EXPECT_NEAR(cycle / n, 3.1, 4 * std::sqrt(6.0 * 0.64 / 12 / (5 * n)));
}

// A kale arm: reach (taking a kale), grasp (0.75 s, deciding), carry (delivering), return,
// 4.25 s a kale, over stalks at 30-45 deg under the fastest measured fingers: a mix that fails
// often.
WorkcellSpec failing_kale_arm() {
  WorkcellSpec s;
  s.name = "cell";
  s.resources = {"arm"};
  s.operations = {op("reach", 0, engine::Distribution::constant(1.0)),
                  op("grasp", 0, engine::Distribution::constant(0.75)),
                  op("carry", 0, engine::Distribution::constant(1.5)),
                  op("return", 0, engine::Distribution::constant(1.0))};
  s.operations[0].takes = true;
  s.operations[1].outcome = true;
  s.operations[2].delivers = true;
  s.crop.kind = WorkcellSpec::Crop::Kind::kale;
  s.crop.kale.finger_speed = engine::units::deg_per_s(100);
  s.crop.kale.inclination_weights = {1, 0, 0, 0};
  return s;
}

TEST(Workcell, ARetriedGraspTakesItsRoundsAndFailsLess) {
  // The kale arm. With one retry whose failures are twice as likely, a failed first grasp costs
  // another 0.75 s and the 2 s retry time, so the time per attempt grows by 2.75 s times the share
  // q of first grasps that fail; the success becomes 1 - q min(1, 2 q). Tolerances: 4 standard
  // errors of the share (8 h, about 6800 attempts) and of the success.
  WorkcellSpec s = failing_kale_arm();
  const auto base = testing::run_cell<Workcell>(s, 1, 0_s, 8_h);
  s.operations[1].retries = 1;
  s.operations[1].retry_time = 2_s;
  s.crop.retry_failure_factor = 2.0;
  const auto retried = testing::run_cell<Workcell>(s, 1, 0_s, 8_h);
  const double n = double(base[0].attempts);
  const double q = 1 - double(base[0].good) / n;
  EXPECT_NEAR(base[0].time_per_attempt_s, 4.25, 1e-6);
  EXPECT_NEAR(retried[0].time_per_attempt_s, 4.25 + 2.75 * q,
              2.75 * 4 * std::sqrt(2 * q * (1 - q) / n));
  const double p = 1 - q * std::min(1.0, 2 * q);
  const double m = double(retried[0].attempts);
  EXPECT_NEAR(double(retried[0].good) / m, p, 4 * std::sqrt(p * (1 - p) / m + q * (1 - q) / n));
  EXPECT_GT(q, 0.05);  // the kale mix fails often enough for the retry to show
}

TEST(Workcell, AFailedGraspStopsTheCellForClearing) {
  // The kale arm above, stopping 5 s to clear each failed grasp: the time per attempt grows
  // by 5 s times the share q of grasps that fail, and the success is unchanged (a cleared kale
  // is still lost). Tolerance: 4 standard errors of the increments' mean, whose variance is
  // 25 q (1 - q), through the slope (6 / 5 of it) and through q's own estimate.
  WorkcellSpec s = failing_kale_arm();
  s.operations[1].clearing_time = 5_s;
  const auto r = testing::run_cell<Workcell>(s, 1, 0_s, 8_h);
  const double n = double(r[0].attempts);
  const double q = 1 - double(r[0].good) / n;
  EXPECT_GT(q, 0.05);
  EXPECT_NEAR(r[0].time_per_attempt_s, 4.25 + 5 * q,
              4 * std::sqrt((6.0 / 5 + 1) * 25 * q * (1 - q) / n));
  // Run deterministic nothing fails, and nothing is cleared.
  RunOptions ideal;
  ideal.deterministic = true;
  EXPECT_NEAR(testing::run_cell<Workcell>(s, 1, 0_s, 1_h, 99, ideal)[0].time_per_attempt_s, 4.25,
              1e-6);
}

TEST(Workcell, TwoResourcesWaitForTheirCrewsOneTechnician) {
  // Two presses, each always at work, failing every Exp(50 s) of work and repaired in
  // Exp(10 s) by the one technician of their crew: the machine-repairman model with 2 machines
  // and 1 repairer. With rho = 10 / 50 the chain of how many are down has
  // pi = (1, 2 rho, 2 rho^2) / (1 + 2 rho + 2 rho^2), so each press is failed (down or waiting)
  // (pi_1 + 2 pi_2) / 2 = 0.189 of the time, against rho / (1 + rho) = 0.167 with a technician
  // each. Tolerance: 4 standard errors of the mean over 10 replications of 20 h.
  WorkcellSpec w;
  w.name = "cell";
  w.resources = {"press a", "press b"};
  w.operations = {op("press a", 0, engine::Distribution::constant(1.0)),
                  op("press b", 1, engine::Distribution::constant(1.0))};
  for (auto& o : w.operations) o.takes = o.delivers = true;
  BreakdownSpec b = working_failures(50, 10);
  b.repair_crew = "technicians";
  w.breakdowns = {{b}, {b}};
  LineSpec line;
  line.add<Source>({"feed", Source::Mode::saturated, {}, {}, {}});
  line.add<Workcell>(w);
  line.add<Sink>({"out"});
  line.connect("feed", "cell").connect("cell", "out");
  line.crews.push_back({"technicians", 1});
  std::vector<double> shares;
  for (std::uint64_t r = 0; r < 10; ++r) {
    engine::Simulation sim(5, r);
    Line l(sim, line, {});
    const LineResult res = l.run({engine::Time::seconds(600), 20_h, std::nullopt});
    for (const auto& m : res.machines) {
      if (m.name == "cell/press a" || m.name == "cell/press b") {
        shares.push_back(m.shares[MachineState::failed]);
      }
    }
  }
  ASSERT_EQ(shares.size(), 20u);
  const double rho = 10.0 / 50, norm = 1 + 2 * rho + 2 * rho * rho;
  const double exact = (2 * rho + 2 * 2 * rho * rho) / norm / 2;
  // The two presses of one replication share its technician: their mean is one observation.
  std::vector<double> per_run;
  for (std::size_t i = 0; i < shares.size(); i += 2)
    per_run.push_back((shares[i] + shares[i + 1]) / 2);
  const auto ci = engine::ConfidenceInterval::student_t(per_run);
  const double se = ci.half_width / engine::ConfidenceInterval::t_quantile(0.95, 9);
  EXPECT_NEAR(ci.mean, exact, 4 * se);
  EXPECT_GT(ci.mean, rho / (1 + rho) + 2 * se);  // the shared technician makes them wait
}

// A press working 1 s after each 3 s tick of a timer, so that it waits 2 s of every 3.
WorkcellSpec ticked_press() {
  WorkcellSpec w;
  w.name = "cell";
  w.resources = {"press", "timer"};
  w.operations = {op("work", 0, engine::Distribution::constant(1.0)),
                  op("tick", 1, engine::Distribution::constant(3.0))};
  w.operations[0].takes = w.operations[0].delivers = true;
  w.operations[0].after.push_back({1, 0});
  return w;
}

// The press's failed share over 10 replications of 20 h after 10 min.
engine::ConfidenceInterval press_failed_share(const WorkcellSpec& spec) {
  std::vector<double> shares;
  for (const auto& r : testing::run_cell<Workcell>(spec, 10, engine::Time::seconds(600), 20_h)) {
    for (const auto& m : r.machines) {
      if (m.name == "cell/press") shares.push_back(m.shares[MachineState::failed]);
    }
  }
  return engine::ConfidenceInterval::student_t(shares);
}

TEST(Workcell, ACalendarClockFailsTheResourceWhileItWaitsToo) {
  // The ticked press, failing in calendar time, every Exp(30 s) from the last repair's end
  // whatever it is doing, and repaired in Exp(2 s), alternates up and down: failed 2 / 32 of
  // the time (renewal reward), against about 1 / 3 x 2 / 30 when only its working time counts.
  // Tolerance: 4 standard errors of the mean over 10 replications of 20 h.
  WorkcellSpec w = ticked_press();
  w.breakdowns = {{testing::exponential_breakdowns(30, 2, BreakdownSpec::Clock::calendar)}, {}};
  const auto calendar = press_failed_share(w);
  const double se = calendar.half_width / engine::ConfidenceInterval::t_quantile(0.95, 9);
  EXPECT_NEAR(calendar.mean, 2.0 / 32, 4 * se);
  w.breakdowns[0][0].clock = BreakdownSpec::Clock::working;
  EXPECT_LT(press_failed_share(w).mean, 0.03);
}

// Over runs of a press cell: the mean time per item (pooled by items), the items, and the sum
// of the runs' failed shares.
struct PooledPress {
  double cycle, n, failed;
};
PooledPress pooled_press(const std::vector<LineResult>& runs) {
  double time = 0, n = 0, failed = 0;
  for (const auto& x : runs) {
    time += x.time_per_attempt_s * double(x.attempts);
    n += double(x.attempts);
    for (const auto& m : x.machines) {
      if (m.name == "cell") failed += m.shares[MachineState::failed];
    }
  }
  return {time / n, n, failed};
}

TEST(Workcell, AResourceThatFailsStopsForItsRepairsAndResumes) {
  // A press working 1 s an item fails every Exp(100 s) of work and is repaired in Exp(10 s):
  // each item takes 1 s plus the repairs of the Poisson(1 / 100) failures in it, 1.1 s on
  // average, with variance 0.01 x E[R^2] = 0.01 x 200 = 2 s^2. As above, the slope over m items
  // has variance 6 x 2 / (5 m).
  WorkcellSpec s;
  s.name = "cell";
  s.resources = {"press"};
  s.operations = {op("press", 0, engine::Distribution::constant(1.0))};
  s.operations[0].takes = s.operations[0].delivers = true;
  s.breakdowns = {
      {BreakdownSpec{engine::TimeDistribution::canonical(engine::Distribution::exponential(100)),
                     engine::TimeDistribution::canonical(engine::Distribution::exponential(10))}}};
  const auto r = testing::run_cell<Workcell>(s, 4, 0_s, 8_h);
  const auto [cycle, n, failed] = pooled_press(r);
  EXPECT_NEAR(cycle, 1.1, 4 * std::sqrt(6.0 * 2 / (5 * n)));
  // Down 10 of every 110 s: the share is 1 - 1 s / cycle, so its error is the cycle's over
  // 1.1^2.
  EXPECT_NEAR(failed / 4, 10.0 / 110, 4 * std::sqrt(6.0 * 2 / (5 * n)) / (1.1 * 1.1));
  // Run deterministic, nothing fails.
  RunOptions ideal;
  ideal.deterministic = true;
  const auto d = testing::run_cell<Workcell>(s, 1, 0_s, 1_h, 1, ideal);
  for (const auto& m : d[0].machines) EXPECT_EQ(m.shares[MachineState::failed], 0.0);
  EXPECT_NEAR(d[0].time_per_attempt_s, 1.0, 1e-9);
}

// A press working 1 s an item that fails two ways.
WorkcellSpec press_failing(BreakdownSpec a, BreakdownSpec b) {
  WorkcellSpec s;
  s.name = "cell";
  s.resources = {"press"};
  s.operations = {op("press", 0, engine::Distribution::constant(1.0))};
  s.operations[0].takes = s.operations[0].delivers = true;
  b.mode = "jam";
  s.breakdowns = {{std::move(a), std::move(b)}};
  return s;
}

TEST(Workcell, AResourceWithTwoWorkingTimeFailureModesStopsForEach) {
  // Modes failing every Exp(100 s) and Exp(50 s) of work, repaired in Exp(10 s) and Exp(4 s):
  // in each 1 s item the failures of each are Poisson, so an item takes 1 + 10 / 100 + 4 / 50
  // = 1.18 s on average, with variance 0.01 x 200 + 0.02 x 32 = 2.64 s^2 (E[R^2] = 2 MTTR^2).
  // The slope's variance over n items is 6 x 2.64 / (5 n), as above.
  const auto r = testing::run_cell<Workcell>(
      press_failing(working_failures(100, 10), working_failures(50, 4)), 4, 0_s, 8_h);
  const auto [cycle, n, failed] = pooled_press(r);
  const double se = std::sqrt(6.0 * 2.64 / (5 * n));
  EXPECT_NEAR(cycle, 1.18, 4 * se);
  EXPECT_NEAR(failed / 4, 0.18 / 1.18, 4 * se / (1.18 * 1.18));
  // Either mode alone is slower to fail: the pair is not one of them.
  EXPECT_GT(cycle, 1.1 + 4 * se);
}

TEST(Workcell, ASecondFailureModeLeavesTheFirstModesDrawsAlone) {
  // A second mode that never falls due within the run draws from streams of its own: the
  // run is the one-mode run, event for event.
  const WorkcellSpec two = press_failing(working_failures(100, 10), working_failures(1e9, 4));
  WorkcellSpec one = two;
  one.breakdowns[0].pop_back();
  const auto a = testing::run_cell<Workcell>(one, 1, 0_s, 8_h);
  const auto b = testing::run_cell<Workcell>(two, 1, 0_s, 8_h);
  EXPECT_EQ(a[0].attempts, b[0].attempts);
  EXPECT_EQ(a[0].time_per_attempt_s, b[0].time_per_attempt_s);
  EXPECT_EQ(a[0].machines.at(0).shares, b[0].machines.at(0).shares);
}

TEST(Workcell, CalendarFailureModesAddTheirDownTimes) {
  // The ticked press with a second mode failing every Exp(100 s) and repaired in Exp(5 s).
  // Each mode counts its next failure from the end of its own repair time, and one falling due
  // during another's repair lengthens it, so the modes' down times add: 2 / 32 + 5 / 105
  // (renewal reward for each). Tolerance: 4 standard errors of the mean over 10 replications
  // of 20 h.
  WorkcellSpec w = ticked_press();
  using Clock = BreakdownSpec::Clock;
  BreakdownSpec a = testing::exponential_breakdowns(30, 2, Clock::calendar),
                b = testing::exponential_breakdowns(100, 5, Clock::calendar);
  b.mode = "drive";
  w.breakdowns = {{a, b}, {}};
  const auto ci = press_failed_share(w);
  const double se = ci.half_width / engine::ConfidenceInterval::t_quantile(0.95, 9);
  EXPECT_NEAR(ci.mean, 2.0 / 32 + 5.0 / 105, 4 * se);
  EXPECT_GT(ci.mean, 2.0 / 32 + 4 * se);
}

TEST(Workcell, EachResourceHasItsOwnRowInTheMachineTable) {
  // A gantry grasping (1 s) and placing (1 s) without pause, and a conveyor indexing 0.5 s
  // after every second place: the gantry is busy all the time, the conveyor 0.5 of every 4 s
  // and waiting the rest. The cell's own row is its first resource's.
  WorkcellSpec s;
  s.name = "cell";
  s.resources = {"gantry", "conveyor"};
  s.operations = {op("grasp", 0, engine::Distribution::constant(1)),
                  op("place", 0, engine::Distribution::constant(1)),
                  op("index", 1, engine::Distribution::constant(0.5))};
  s.operations[0].takes = true;
  s.operations[1].delivers = true;
  s.operations[2].every = 2;
  s.operations[2].after = {{1, 0}};
  const auto r = testing::run_cell<Workcell>(s, 1, 1_min, 1_h);
  auto rows = machine_rows(r[0]);
  ASSERT_TRUE(rows.contains("cell/gantry") && rows.contains("cell/conveyor"));
  EXPECT_NEAR(rows["cell/gantry"][MachineState::busy], 1.0, 1e-9);
  // Over the 3600 s window the conveyor's share is within one index of 0.125.
  EXPECT_NEAR(rows["cell/conveyor"][MachineState::busy], 0.125, 0.5 / 3600);
  EXPECT_NEAR(rows["cell/conveyor"][MachineState::starved], 0.875, 0.5 / 3600);
  EXPECT_EQ(rows["cell"], rows["cell/gantry"]);
}

TEST(Workcell, AnotherResourceTakingLeavesTheCellsRowToTheFirst) {
  // Two robots each grasping (1 s, taking) and placing (1 s, delivering) from a saturated feed:
  // both are busy all the time, and so is the cell's row, the first robot's, however often the
  // second takes.
  WorkcellSpec s;
  s.name = "cell";
  s.resources = {"robot_a", "robot_b"};
  s.operations = {op("grasp_a", 0, engine::Distribution::constant(1)),
                  op("place_a", 0, engine::Distribution::constant(1)),
                  op("grasp_b", 1, engine::Distribution::constant(1)),
                  op("place_b", 1, engine::Distribution::constant(1))};
  s.operations[0].takes = s.operations[2].takes = true;
  s.operations[1].delivers = s.operations[3].delivers = true;
  const auto r = testing::run_cell<Workcell>(s, 1, 1_min, 1_h);
  auto rows = machine_rows(r[0]);
  EXPECT_NEAR(rows["cell/robot_b"][MachineState::busy], 1.0, 1e-9);
  EXPECT_NEAR(rows["cell"][MachineState::busy], 1.0, 1e-9);
  EXPECT_EQ(rows["cell"], rows["cell/robot_a"]);
}

// A picker (1 s, taking) and a placer (0.5 s, delivering) that places no sooner than 2 s
// after the pick ends; the picker picks again once the placer has placed the item picked
// `back` cycles before, and no sooner than `lag` after.
WorkcellSpec picker_and_placer(std::uint32_t back, engine::Time lag) {
  WorkcellSpec s;
  s.name = "cell";
  s.resources = {"picker", "placer"};
  s.operations = {op("pick", 0, engine::Distribution::constant(1)),
                  op("place", 1, engine::Distribution::constant(0.5))};
  s.operations[0].takes = true;
  s.operations[1].delivers = true;
  s.operations[1].after.push_back({0, 0, 2_s});
  s.operations[0].after.push_back({1, back, lag});
  return s;
}

// Items out of the picker and placer by `horizon`.
std::uint64_t placed_by(std::uint32_t back, engine::Time lag, engine::Time horizon) {
  return testing::run_cell<Workcell>(picker_and_placer(back, lag), 1, 0_s, horizon)[0].completed;
}

// The circuit pick, 2 s, place, `lag` holds `back` tokens, so that an item takes its length
// over `back` (the cycle's maximum ratio): 3.5 s with one, 1.75 s with two, 4.5 s with one and
// a lag of 1 s. The tokens a lagged wait starts with may be used at once, so the first item
// leaves at 3.5 s whatever the lag back. Item k then leaves at 3.5 k; with two tokens at 3.5 j
// and 3.5 j + 1 for the j-th pair; with the lag at 3.5 + 4.5 (k - 1). An hour (an item
// leaving at its end is not counted) holds 1028, 2 x 1028 and 800 of them.
TEST(Workcell, ALagHoldsTheWaitingOperationBackFromTheEndOfTheOneItAwaits) {
  struct Case {
    std::uint32_t back;
    engine::Time lag;
    std::uint64_t in_an_hour;
  };
  for (const Case& c : {Case{1, 0_s, 1028}, Case{2, 0_s, 2056}, Case{1, 1_s, 800}}) {
    SCOPED_TRACE(::testing::Message() << c.back << " tokens, lag back " << c.lag.to_seconds());
    EXPECT_EQ(placed_by(c.back, c.lag, 3.4_s), 0u);
    EXPECT_EQ(placed_by(c.back, c.lag, 3.6_s), 1u);
    EXPECT_EQ(placed_by(c.back, c.lag, 1_h), c.in_an_hour);
  }
  // With one token the items leave evenly, and their fitted time per item is exact.
  const auto per_item = [](engine::Time lag) {
    return testing::run_cell<Workcell>(picker_and_placer(1, lag), 1, 0_s, 1_h)[0]
        .time_per_attempt_s;
  };
  EXPECT_NEAR(per_item(0_s), 3.5, 1e-9);
  EXPECT_NEAR(per_item(1_s), 4.5, 1e-9);
}

}  // namespace
}  // namespace cropline::models
