// Seedling workcell predictions against the seedling paper.

#include <cmath>
#include <map>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "models/calibration/BinomialInterval.hpp"
#include "models/equipment/MachineState.hpp"
#include "models/presets/SeedlingTransplanter.hpp"
#include "tests/models/cells/CellTestSupport.hpp"

namespace cropline::models {
namespace {

using namespace engine::literals;

SeedlingTransplanter::Spec transplanter_spec(int cells, const std::string& crop,
                                             double frequency = 15) {
  SeedlingTransplanter::Spec s;
  s.name = "workcell";
  s.crop.tray_cells = cells;
  s.crop.crop = crop;
  s.crop.frequency = engine::units::per_min(frequency);
  return s;
}

TEST(SeedlingTransplanter, CycleIsFourSecondsAtFifteenPlantsPerMinute) {
  const auto r =
      testing::run_cell<SeedlingTransplanter>(transplanter_spec(128, "tomato"), 1, 0_s, 1_h);
  EXPECT_EQ(r[0].attempts, 900u);  // 3600 s / 4 s, the conveyors' indexing fully overlapped
  EXPECT_DOUBLE_EQ(r[0].window_s / static_cast<double>(r[0].attempts), 4.0);
}

TEST(SeedlingTransplanter, TheGantryIsBusyWithItsMovesAndWaitsForTheControllersPace) {
  // Run deterministic, the gantry works its four segments a seedling and waits the rest of
  // each 4 s period for the controller: its busy share is the plan's mean cycle over 4 s, the
  // rest starved (it waits for the controller's pace).
  const SeedlingTransplanter::Spec s = transplanter_spec(128, "tomato");
  const auto plan = SeedlingTransplanter::picking_plan(s);
  double work = 0;
  for (const auto& seg : SeedlingTransplanter::plan_segments(s, plan)) work += seg.total();
  const double busy = work / static_cast<double>(plan.size()) / 4.0;
  RunOptions options;
  options.deterministic = true;
  // Whole plan cycles of 160 s, so that the shares are exact.
  const auto r = testing::run_cell<SeedlingTransplanter>(s, 1, 0_s, 16000_s, 99, options);
  std::map<std::string, std::vector<double>> shares;
  for (const auto& m : r[0].machines) shares[m.name] = m.shares;
  ASSERT_TRUE(shares.contains("workcell/gantry"));
  EXPECT_NEAR(shares.at("workcell/gantry")[MachineState::busy], busy, 1e-9);
  EXPECT_NEAR(shares.at("workcell/gantry")[MachineState::starved], 1 - busy, 1e-9);
  EXPECT_NEAR(shares.at("workcell")[MachineState::busy], busy, 1e-9);  // the cell's own row
  EXPECT_GT(busy, 0.5);
  EXPECT_LT(busy, 0.55);
}

TEST(SeedlingTransplanter, EveryTrayAndCropMatchesTable6) {
  // 20 x the seedlings fed in the paper; each success ratio and failure mode must lie inside
  // the exact 95 % interval of the published count at the paper's sample size (640 or 360).
  const SeedlingCalibration cal = SeedlingCalibration::fit();
  for (const auto& p : cal.table()) {
    const auto window = engine::Time::seconds(20 * p.fed * 4.0);
    const auto r = testing::run_cell<SeedlingTransplanter>(transplanter_spec(p.tray_cells, p.crop),
                                                           1, 0_s, window);
    const double n = static_cast<double>(r[0].attempts);
    const double success = static_cast<double>(r[0].good) / n;
    const double published_success =
        (p.fed - p.counts[0] - p.counts[1] - p.counts[2] - p.counts[3]);
    EXPECT_TRUE(BinomialInterval::clopper_pearson(published_success, p.fed).contains(success))
        << p.tray_cells << " " << p.crop << " " << success;
    for (std::size_t m = 0; m < 4; ++m) {
      const double rate =
          static_cast<double>(r[0].failures.at(SeedlingCalibration::kFailureModes[m])) / n;
      EXPECT_TRUE(BinomialInterval::clopper_pearson(p.counts[m], p.fed).contains(rate))
          << p.tray_cells << " " << p.crop << " " << SeedlingCalibration::kFailureModes[m];
    }
  }
}

TEST(SeedlingTransplanter, FasterFrequencyLosesIntegrityAndSeedlings) {
  const SeedlingCalibration cal = SeedlingCalibration::fit();
  const auto slow =
      testing::run_cell<SeedlingTransplanter>(transplanter_spec(72, "tomato", 15), 1, 0_s, 4_h);
  const auto fast =
      testing::run_cell<SeedlingTransplanter>(transplanter_spec(72, "tomato", 25), 1, 0_s, 4_h);
  EXPECT_NEAR(slow[0].quality.at("integrity_pct") - fast[0].quality.at("integrity_pct"),
              92.18 - 88.81, 0.01);
  const double p15 = 1 - testing::success_rate(slow), p25 = 1 - testing::success_rate(fast);
  const double expected25 = (1 - 0.9389) * cal.damage_factor(25, 1.2, 35);
  EXPECT_NEAR(p25, expected25,
              4 * std::sqrt(expected25 * (1 - expected25) / testing::attempts(fast)));
  EXPECT_GT(p25, p15);
  EXPECT_EQ(fast[0].attempts, 4u * 3600 * 25 / 60);
}

TEST(SeedlingTransplanter, ASlowTrayConveyorDelaysEveryRow) {
  // A 5 s tray index starts when the row's last cell has been grasped; the next approach
  // waits for it. The extra time per row is then (grasp of the last cell + 5 s - 4 s) plus
  // whatever the first cycle of the new row overruns its 4 s.
  SeedlingTransplanter::Spec s = transplanter_spec(128, "tomato");
  s.tray_index = 5_s;
  const auto seg = SeedlingTransplanter::plan_segments(s, SeedlingTransplanter::picking_plan(s));
  const double wait = seg[7].approach_grasp + 5.0 - 4.0;
  const double first = wait + seg[0].total();
  const double row = 7 * 4.0 + std::max(4.0, first);
  const auto r =
      testing::run_cell<SeedlingTransplanter>(s, 1, 0_s, engine::Time::seconds(row * 100));
  EXPECT_NEAR(static_cast<double>(r[0].attempts), 800, 1);
}

TEST(SeedlingTransplanter, AnUnreachableFrequencyIsRefused) {
  SeedlingTransplanter::Spec s = transplanter_spec(128, "tomato", 50);
  s.crop.allow_extrapolation = true;  // past the measured 25 plants/min, to reach the gantry check
  try {
    (void)SeedlingTransplanter::describe(s);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(
        std::string(e.what()).find("50 plants/min needs a cycle of 1.200 s, but the gantry needs"),
        std::string::npos)
        << e.what();
  }
}

TEST(SeedlingTransplanter, TheGantryFailsInItsWorkingTimeAndTheConveyorsWaitForIt) {
  SeedlingTransplanter::Spec s = transplanter_spec(128, "tomato", 20);
  s.gantry_breakdowns = {testing::fails_every_100_s_of_work()};
  testing::expect_fail_in_their_work(testing::run_cell<SeedlingTransplanter>(s, 4, 0_s, 8_h),
                                     {"workcell/gantry"}, 8 * 3600.0);
}

}  // namespace
}  // namespace cropline::models
