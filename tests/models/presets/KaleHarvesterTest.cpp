// Kale harvester predictions against the kale paper.

#include <cmath>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "engine/ConfidenceInterval.hpp"
#include "models/calibration/BinomialInterval.hpp"
#include "models/calibration/Fitted.hpp"
#include "models/presets/KaleHarvester.hpp"
#include "tests/models/cells/CellTestSupport.hpp"

namespace cropline::models {
namespace {

using namespace engine::literals;

KaleHarvester::Spec harvester_spec(double finger_speed, std::size_t k = 1) {
  KaleHarvester::Spec s;
  s.name = "harvester";
  s.grippers = k;
  s.crop = KaleCrop::mature_greenhouse();
  s.crop.finger_speed = engine::units::deg_per_s(finger_speed);
  return s;
}

double reach_grasp_draw(double finger_speed) {
  const auto s = KaleHarvester::segments_of(harvester_spec(finger_speed));
  return s.reach_in + s.grasp + s.draw_out;
}

TEST(KaleHarvester, ReachGraspAndDrawOutTakeAboutThreeSeconds) {
  // Calibrated to 3 s at 50 deg/s; the fingers' 30 deg then take 0.75 s at 40 and 0.5 s at 60.
  EXPECT_NEAR(reach_grasp_draw(50), 3.0, 1e-6);
  EXPECT_NEAR(reach_grasp_draw(40), 3.0 + 30.0 / 40 - 30.0 / 50, 1e-6);
  EXPECT_NEAR(reach_grasp_draw(60), 3.0 + 30.0 / 60 - 30.0 / 50, 1e-6);
  const double override = KaleHarvester::calibrate_override(harvester_spec(40)).value();
  EXPECT_GT(override, 0.0);
  EXPECT_LT(override, 1.0);
}

TEST(KaleHarvester, RepeatOfThePapersExperimentReproducesItsRates) {
  // 8 positions x 4 inclinations x 5 speeds x 3 repeats, repeated 100 times (48000 grabs),
  // with the stalk diameter at its Table 1 mean. Each simulated marginal must (a) agree with
  // the forecast's exact marginal (at the mean of the three experiments' effects) within 4
  // standard errors of the simulation, and (b) lie inside the exact binomial 95 % interval of
  // the published rate, at the paper's sample size (60 grabs a position, 120 an inclination
  // class, 96 a speed): the forecast agrees with each experiment as far as it can tell.
  const KaleCalibration cal = KaleCalibration::fit();
  engine::RandomStream rng(17, 0, "experiment");
  std::array<double, 8> pos{};
  std::array<double, 4> inc{};
  std::array<double, 5> spd{};
  const int repeats = 3 * 100;
  for (std::size_t s = 0; s < 5; ++s) {
    KaleCrop::Spec cs;
    cs.finger_speed = engine::units::deg_per_s(KaleCalibration::kSpeedLevels[s]);
    const KaleCrop crop(cs, cal);
    for (std::size_t p = 0; p < 8; ++p) {
      for (std::size_t i = 0; i < 4; ++i) {
        for (int r = 0; r < repeats; ++r) {
          const bool ok = crop.grab({p, i, 11.06, 65.7}, rng) == 0;
          pos[p] += ok;
          inc[i] += ok;
          spd[s] += ok;
        }
      }
    }
  }
  for (const auto& m : cal.marginals()) {
    double sim = 0, n = 0;
    if (m.factor == "position") {
      const std::size_t l = static_cast<std::size_t>(m.level[1] - '1');
      sim = pos[l];
      n = 4.0 * 5 * repeats;
    } else if (m.factor == "inclination") {
      std::size_t l = 0;
      while (cal.marginals()[8 + l].level != m.level) ++l;
      sim = inc[l];
      n = 8.0 * 5 * repeats;
    } else {
      std::size_t l = 0;
      while (cal.marginals()[12 + l].level != m.level) ++l;
      sim = spd[l];
      n = 8.0 * 4 * repeats;
    }
    // The forecast's marginal: the model's cells, at the mean of the experiments' effects,
    // averaged over the balanced design.
    double forecast = 0, cells = 0;
    for (std::size_t sp = 0; sp < 5; ++sp) {
      for (std::size_t p = 0; p < 8; ++p) {
        for (std::size_t i = 0; i < 4; ++i) {
          const bool in = (m.factor == "position" && m.level == fmt::format("P{}", p + 1)) ||
                          (m.factor == "inclination" && cal.marginals()[8 + i].level == m.level) ||
                          (m.factor == "finger_speed" && cal.marginals()[12 + sp].level == m.level);
          if (!in) continue;
          forecast += cal.success(p, i, KaleCalibration::kSpeedLevels[sp]);
          cells += 1;
        }
      }
    }
    forecast /= cells;
    const double rate = sim / n;
    const double se = std::sqrt(forecast * (1 - forecast) / n);
    EXPECT_NEAR(rate, forecast, 4 * se + 1e-9) << m.factor << " " << m.level;
    const auto ci = BinomialInterval::clopper_pearson(m.calibrated_rate * m.trials, m.trials);
    EXPECT_TRUE(ci.contains(rate)) << m.factor << " " << m.level << ": " << rate;
  }
}

TEST(KaleHarvester, MatureKaleAtFortyToSixtyDegreesPerSecondSucceedsAboveNinetyFivePercent) {
  // Mature kale: inclination 60..90 deg only. 10 replications of 2 h (about 950 grabs each):
  // the 95 % interval of the success rate must lie above 95 %.
  for (const double speed : {40.0, 60.0}) {
    KaleHarvester::Spec s = harvester_spec(speed);
    s.crop.inclination_weights = {0, 0, 0.5, 0.5};
    const auto results = testing::run_cell<KaleHarvester>(s, 10, 2_min, 2_h);
    std::vector<double> rates;
    for (const auto& r : results) rates.push_back(double(r.good) / double(r.attempts));
    const auto ci = engine::ConfidenceInterval::student_t(rates);
    EXPECT_GT(ci.lower(), 0.95) << speed << " deg/s: " << ci.mean;
  }
}

TEST(KaleHarvester, StalksOutsideTheFingersRangeAreNotGrasped) {
  KaleHarvester::Spec s = harvester_spec(40);
  s.crop.stalk_diameter = engine::LengthDistribution::in_units(engine::Distribution::constant(20.0),
                                                               1000);  // radius 10 mm > 8.30 mm
  const auto results = testing::run_cell<KaleHarvester>(s, 1, 0_s, 10_min);
  EXPECT_EQ(results[0].good, 0u);
  EXPECT_EQ(results[0].failures.at("not_grasped"), results[0].attempts);
}

TEST(KaleHarvester, ARetryFailsByItsFactorAndTakesItsTime) {
  // Every kale at P1, 30-45 deg, 40 deg/s: failure probability q. One retry whose failures are
  // twice as likely gives success 1 - q x min(1, 2 q); each retry round costs the fingers'
  // closing time and the retry time.
  const KaleCalibration& cal = fitted<KaleCalibration>();
  const double q = 1 - cal.success(0, 0, 40);
  KaleCrop::Spec crop;
  crop.inclination_weights = {1, 0, 0, 0};
  crop.finger_speed = engine::units::deg_per_s(40);
  const KaleCrop kale(crop, cal);
  const KaleCrop::Plant plant{0, 0, 11.06, 65.7};
  engine::RandomStream rng(7, 0, "grabs");
  const int n = 40000;
  int good = 0;
  for (int i = 0; i < n; ++i) {
    if (kale.grab(plant, rng) == 0 || kale.grab(plant, rng, 2.0) == 0) ++good;
  }
  const double p = 1 - q * std::min(1.0, 2 * q);
  EXPECT_NEAR(good / double(n), p, 4 * std::sqrt(p * (1 - p) / n));

  // In a run, a retried grasp adds the fingers' 0.75 s closing (30 deg at 40 deg/s) and the
  // 2 s retry time to its cycle: the time per attempt grows by 2.75 s times the share of first
  // grasps that fail, 1 - the skipping cell's success (4 standard errors of that share).
  KaleHarvester::Spec s = harvester_spec(40);
  s.policy = GripperHead::FailurePolicy::retry;
  s.max_retries = 1;
  s.retry_time = 2_s;
  s.retry_failure_factor = 2.0;
  const auto r = testing::run_cell<KaleHarvester>(s, 1, 0_s, 8_h);
  const auto base = testing::run_cell<KaleHarvester>(harvester_spec(40), 1, 0_s, 8_h);
  const double attempts = double(base[0].attempts);
  const double failed = 1 - double(base[0].good) / attempts;
  EXPECT_NEAR(r[0].time_per_attempt_s, base[0].time_per_attempt_s + 2.75 * failed,
              2.75 * 4 * std::sqrt(2 * failed * (1 - failed) / attempts));
}

TEST(KaleHarvester, SeveralGrippersShareOneArmCycle) {
  // K grippers grab K neighbouring holes in one cycle: the cycle is the same arm motion, so
  // attempts per hour scale by K when nothing downstream limits them.
  const auto one = testing::run_cell<KaleHarvester>(harvester_spec(40, 1), 1, 0_s, 1_h);
  const auto two = testing::run_cell<KaleHarvester>(harvester_spec(40, 2), 1, 0_s, 1_h);
  const double cycle = KaleHarvester::segments_of(harvester_spec(40)).total();
  EXPECT_NEAR(static_cast<double>(one[0].attempts), std::floor(3600 / cycle), 1);
  EXPECT_NEAR(static_cast<double>(two[0].attempts), 2 * std::floor(3600 / cycle), 2);
}

TEST(KaleHarvester, UnmeasuredFingerSpeedIsRefused) {
  try {
    (void)KaleHarvester::describe(harvester_spec(120));
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(),
                 "kale_harvester 'harvester': finger speed 120 deg/s is outside the measured "
                 "20..100 deg/s; allow extrapolation to use it");
  }
}

TEST(KaleHarvester, EachArmFailsInItsOwnWorkingTime) {
  // Two arms with the same failure mode, each drawing its own failures; the pipeline does not
  // fail. Four runs of 8 h.
  KaleHarvester::Spec s = harvester_spec(40);
  s.arms = 2;
  s.arm_breakdowns = {testing::fails_every_100_s_of_work()};
  const auto r = testing::run_cell<KaleHarvester>(s, 4, 0_s, 8_h);
  testing::expect_fail_in_their_work(r, {"harvester/arm1", "harvester/arm2"}, 8 * 3600.0);
  // Run deterministic, nothing fails.
  RunOptions ideal;
  ideal.deterministic = true;
  const auto d = testing::run_cell<KaleHarvester>(s, 1, 0_s, 1_h, 99, ideal);
  for (const auto& m : d[0].machines) {
    EXPECT_EQ(m.shares[MachineState::failed], 0.0) << m.name;
  }
}

}  // namespace
}  // namespace cropline::models
