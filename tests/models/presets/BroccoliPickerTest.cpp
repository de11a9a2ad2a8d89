// Broccoli picker predictions against the broccoli paper.

#include <cmath>

#include <gtest/gtest.h>

#include "engine/Tally.hpp"
#include "models/calibration/BinomialInterval.hpp"
#include "models/presets/BroccoliPicker.hpp"
#include "tests/models/cells/CellTestSupport.hpp"

namespace cropline::models {
namespace {

using namespace engine::literals;

BroccoliPicker::Spec picker_spec(double speed) {
  BroccoliPicker::Spec s;
  s.name = "picker";
  s.arm_speed = engine::units::m_per_s(speed);
  return s;
}

TEST(BroccoliPicker, TimePerHeadWithinTwoPercentOfTable4) {
  const double table[] = {15.11, 13.91, 12.90, 11.51, 11.37};
  const double speeds[] = {2.2, 2.5, 2.8, 3.1, 3.4};
  for (int i = 0; i < 5; ++i) {
    const auto r = testing::run_cell<BroccoliPicker>(picker_spec(speeds[i]), 1, 0_s, 2_h);
    const double per_head = r[0].window_s / static_cast<double>(r[0].attempts);
    // The window holds a whole number of cycles plus a part: at most one cycle of slack.
    EXPECT_NEAR(per_head, table[i], 0.02 * table[i]) << speeds[i] << " m/s";
    EXPECT_NEAR(per_head, table[i], table[i] * table[i] / r[0].window_s + 1e-9);
  }
}

TEST(BroccoliPicker, SuccessEightyFourPercentAndEachGroupWithinItsInterval) {
  // Overall: 20 replications of 2 h, about 12600 heads, against the exact interval of 42/50.
  const auto all = testing::run_cell<BroccoliPicker>(picker_spec(2.8), 20, 0_s, 2_h);
  const double rate = testing::success_rate(all);
  EXPECT_TRUE(BinomialInterval::clopper_pearson(42, 50).contains(rate)) << rate;
  EXPECT_NEAR(rate, 0.84, 4 * std::sqrt(0.84 * 0.16 / testing::attempts(all)));
  // Each group: balls drawn within the group only, against the exact interval of its 10 picks.
  const BroccoliCalibration cal = BroccoliCalibration::fit();
  for (const auto& g : cal.groups()) {
    BroccoliPicker::Spec s = picker_spec(2.8);
    s.diameter = engine::LengthDistribution::in_units(
        engine::Distribution::uniform(g.diameter_min_mm, g.diameter_max_mm - 1e-6), 1000);
    const auto r = testing::run_cell<BroccoliPicker>(s, 4, 0_s, 2_h);
    const double gr = testing::success_rate(r);
    EXPECT_TRUE(BinomialInterval::clopper_pearson(g.successes, g.picks).contains(gr))
        << g.diameter_min_mm;
    EXPECT_NEAR(gr, g.rate(), 4 * std::sqrt(g.rate() * (1 - g.rate()) / testing::attempts(r)));
  }
}

TEST(BroccoliPicker, LosslessAndCutTooLowIsAFailure) {
  const auto r = testing::run_cell<BroccoliPicker>(picker_spec(3.4), 5, 0_s, 2_h);
  for (const auto& x : r) EXPECT_EQ(x.quality.at("lossless"), 1.0);
  // A head left at 12 cm or less fails by the paper's criteria: 8 of 100 heads (Tables 3 and
  // 4), the rest of the failures not picked. Every good head is above 12 cm.
  double attempts = 0, low = 0, other = 0, good = 0;
  for (const auto& x : r) {
    attempts += double(x.attempts);
    low += double(x.failures.at("cut_too_low"));
    other += double(x.failures.at("not_picked"));
    good += double(x.good);
    EXPECT_FALSE(x.quality.contains("height_over_12cm"));
  }
  EXPECT_NEAR(low / attempts, 0.08, 4 * std::sqrt(0.08 * 0.92 / attempts));
  // Success 84 % over the uniform diameters: not picked 16 - 8 = 8 %.
  EXPECT_NEAR(other / attempts, 0.08, 4 * std::sqrt(0.08 * 0.92 / attempts));
  EXPECT_NEAR(good / attempts, 0.84, 4 * std::sqrt(0.84 * 0.16 / attempts));
}

TEST(BroccoliPicker, TheFieldFactorScalesBothWaysOfFailing) {
  // In the laboratory 84 % are picked and 8 % each cut too low and not picked; at twice the
  // failure probabilities in the field, 68 % are picked and 16 % fail each way.
  BroccoliPicker::Spec s = picker_spec(3.4);
  s.field_failure_factor = 2.0;
  const auto r = testing::run_cell<BroccoliPicker>(s, 5, 0_s, 2_h);
  double attempts = 0, low = 0, good = 0;
  for (const auto& x : r) {
    attempts += double(x.attempts);
    low += double(x.failures.at("cut_too_low"));
    good += double(x.good);
  }
  EXPECT_NEAR(low / attempts, 0.16, 4 * std::sqrt(0.16 * 0.84 / attempts));
  EXPECT_NEAR(good / attempts, 0.68, 4 * std::sqrt(0.68 * 0.32 / attempts));
}

TEST(BroccoliPicker, TooWideBallsAreRefused) {
  BroccoliPicker::Spec s = picker_spec(3.4);
  s.diameter = engine::LengthDistribution::in_units(engine::Distribution::constant(215), 1000);
  const auto r = testing::run_cell<BroccoliPicker>(s, 1, 0_s, 10_min);
  EXPECT_EQ(r[0].good, 0u);
  EXPECT_EQ(r[0].failures.at("refused_too_wide"), r[0].attempts);
}

TEST(BroccoliPicker, SpeedsOutsideTheDataAreRefusedUnlessAllowed) {
  try {
    (void)BroccoliPicker::describe(picker_spec(3.8));
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(),
                 "broccoli_picker 'picker': arm speed 3.8 m/s is outside the measured 2.2..3.4 "
                 "m/s (above 3.4 m/s the test stand shook); allow extrapolation to use it");
  }
  BroccoliPicker::Spec s = picker_spec(3.8);
  s.allow_extrapolation = true;
  s.time_model = BroccoliCalibration::TimeModel::fit;
  EXPECT_TRUE(BroccoliPicker::extrapolated(s));
  EXPECT_LT(BroccoliPicker::segments_of(s).total(), 11.37);
}

TEST(BroccoliPicker, ParameterUncertaintyWidensTheSpreadBetweenReplications) {
  // Off: replications differ only by binomial noise, sd sqrt(p (1 - p) / heads) with about 630
  // heads in 2 h. On: each replication also draws the five group rates from Beta(s + 1/2,
  // n - s + 1/2), whose mean over the groups has sd sqrt(sum var) / 5. The sample sd of 40
  // replications lies within 0.75..1.25 of the true sd with probability above 0.99 (chi-square,
  // 39 degrees of freedom).
  const BroccoliCalibration cal = BroccoliCalibration::fit();
  auto spread = [&](bool on) {
    RunOptions options;
    options.parameter_uncertainty = on;
    const auto r = testing::run_cell<BroccoliPicker>(picker_spec(3.4), 40, 0_s, 2_h, 99, options);
    engine::Tally t;
    for (const auto& x : r) t.add(double(x.good) / double(x.attempts));
    return std::pair{t.stddev(), testing::attempts(r) / 40};
  };
  const auto [off, heads] = spread(false);
  const double p = 0.84;
  const double binomial = std::sqrt(p * (1 - p) / heads);
  EXPECT_GT(off, 0.75 * binomial);
  EXPECT_LT(off, 1.25 * binomial);
  double var = 0;
  for (const auto& g : cal.groups()) {
    const double a = g.successes + 0.5, b = g.picks - g.successes + 0.5;
    var += a * b / ((a + b) * (a + b) * (a + b + 1));
  }
  const double total = std::sqrt(var / 25 + binomial * binomial);
  const auto [on, heads_on] = spread(true);
  EXPECT_GT(on, 0.75 * total);
  EXPECT_LT(on, 1.25 * total);
  EXPECT_GT(on, 2 * off);
}

TEST(BroccoliPicker, TheArmFailsInItsWorkingTime) {
  BroccoliPicker::Spec s = picker_spec(3.4);
  s.arm_breakdowns = {testing::fails_every_100_s_of_work()};
  testing::expect_fail_in_their_work(testing::run_cell<BroccoliPicker>(s, 4, 0_s, 8_h),
                                     {"picker/arm"}, 8 * 3600.0);
}

}  // namespace
}  // namespace cropline::models
