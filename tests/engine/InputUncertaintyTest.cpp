#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include <gtest/gtest.h>

#include "engine/InputUncertainty.hpp"
#include "engine/Quantiles.hpp"
#include "engine/RandomStream.hpp"

namespace cropline::engine {
namespace {

// B draws of a long-run KPI mu_b ~ N(10, 2^2), each seen through n runs with noise N(0, 3^2).
std::vector<std::vector<double>> nested(std::size_t draws, std::size_t inner, std::uint64_t seed) {
  RandomStream rng(seed, 0, "nested");
  std::vector<std::vector<double>> by_draw(draws);
  for (auto& ys : by_draw) {
    const double mu = 10 + 2 * Quantiles::normal(rng.uniform_open01());
    for (std::size_t i = 0; i < inner; ++i) {
      ys.push_back(mu + 3 * Quantiles::normal(rng.uniform_open01()));
    }
  }
  return by_draw;
}

TEST(InputUncertainty, SeparatesTheParameterSpreadFromTheNoise) {
  const auto u = InputUncertainty::of(nested(400, 5, 1));
  EXPECT_EQ(u.draws, 400u);
  EXPECT_EQ(u.runs, 2000u);
  // s2_M estimates 4 + 9 / 5 = 5.8 with standard error sqrt(2 * 5.8^2 / 399) = 0.41; the
  // noise variance 9 with sqrt(2 * 81 / 1600) = 0.32.
  EXPECT_NEAR(u.parameter_variance, 4.0, 3 * 0.41);
  EXPECT_NEAR(u.noise_variance, 9.0, 3 * 0.32);
  EXPECT_NEAR(u.parameter_share(), 4.0 / 13.0, 0.1);
  // The interval converges to 10 -+ 1.96 * 2, its ends within their standard errors.
  EXPECT_NEAR(u.low, 10 - 1.959964 * 2, 3 * u.low_se + 3 * u.mean.half_width / 1.96);
  EXPECT_NEAR(u.high, 10 + 1.959964 * 2, 3 * u.high_se + 3 * u.mean.half_width / 1.96);
  // The Monte Carlo interval is Student t over the draw means: sqrt(5.8 / 400) = 0.12.
  EXPECT_NEAR(u.mean.mean, 10.0, 3 * 0.12);
  EXPECT_NEAR(u.mean.half_width, 1.966 * std::sqrt(5.8 / 400), 0.03);
}

// At 97.5 %, each difference's level in a family of two comparisons, both intervals widen:
// the uncertainty interval to the 1.25 % and 98.75 % quantiles, 10 -+ 2.2414 * 2, and the
// Monte Carlo interval by the ratio of the t quantiles over the same draw means.
TEST(InputUncertainty, BothIntervalsAtTheLevelAskedFor) {
  const double kInf = std::numeric_limits<double>::infinity();
  const auto by_draw = nested(400, 5, 1);
  const auto at95 = InputUncertainty::of(by_draw);
  const auto at975 = InputUncertainty::of(by_draw, -kInf, kInf, 0.975);
  EXPECT_EQ(at975.mean.mean, at95.mean.mean);
  EXPECT_EQ(at975.mean.level, 0.975);
  EXPECT_NEAR(
      at975.mean.half_width / at95.mean.half_width,
      ConfidenceInterval::t_quantile(0.975, 399) / ConfidenceInterval::t_quantile(0.95, 399),
      1e-12);
  EXPECT_EQ(at975.parameter_variance, at95.parameter_variance);
  const double z = Quantiles::normal(1 - 0.0125);
  EXPECT_NEAR(z, 2.241403, 1e-6);
  EXPECT_NEAR(at975.low, 10 - z * 2, 3 * at975.low_se + 3 * at975.mean.half_width / 2.24);
  EXPECT_NEAR(at975.high, 10 + z * 2, 3 * at975.high_se + 3 * at975.mean.half_width / 2.24);
  EXPECT_LT(at975.low, at95.low);
  EXPECT_GT(at975.high, at95.high);
  // The quantile's standard error at p = 0.0125: sqrt(p (1 - p) / B) / f(z), f the density of
  // the shrunk draw means.
  EXPECT_NEAR(at975.low_se,
              std::sqrt(0.0125 * 0.9875 / 400) /
                  (Quantiles::normal_pdf(z) / std::sqrt(at975.parameter_variance)),
              1e-12 * at975.low_se);
  // The same through the runs' mean interval.
  InputUncertainty::ByRun runs;
  for (std::uint64_t r = 0; r < 2000; ++r) runs.emplace_back(r, by_draw[r % 400][r / 400]);
  EXPECT_EQ(InputUncertainty::mean_interval(runs, 400, 0.975).half_width, at975.mean.half_width);
  EXPECT_EQ(InputUncertainty::mean_interval(runs, 0, 0.975).level, 0.975);
}

TEST(InputUncertainty, TheIntervalDoesNotShrinkWithMoreWork) {
  const auto few = InputUncertainty::of(nested(25, 4, 2));
  const auto many = InputUncertainty::of(nested(400, 4, 3));
  // The Monte Carlo interval narrows by about sqrt(400 / 25) = 4; the uncertainty interval's
  // width agrees within the standard errors of its ends.
  EXPECT_LT(many.mean.half_width, few.mean.half_width / 2.5);
  const double se = std::hypot(few.low_se, few.high_se, std::hypot(many.low_se, many.high_se));
  EXPECT_NEAR(few.high - few.low, many.high - many.low, 3 * se);
}

TEST(InputUncertainty, NoParameterSpreadGivesAPointAtTheMean) {
  // Every draw the same long-run KPI: the draw means differ by noise alone.
  RandomStream rng(4, 0, "noise");
  std::vector<std::vector<double>> by_draw(200);
  for (auto& ys : by_draw) {
    for (int i = 0; i < 10; ++i) ys.push_back(5 + Quantiles::normal(rng.uniform_open01()));
  }
  const auto u = InputUncertainty::of(by_draw);
  // sigma2_P = max(0, s2_M - sigma2_W / 10) is 0 with standard error sqrt(2 * 0.1^2 / 199) =
  // 0.01; at three of them the shrink factor is sqrt(0.03 / 0.1) = 0.55, so the interval is at
  // most 0.55 of the draw means' 2 * 1.96 * sqrt(0.1) = 1.24.
  EXPECT_LT(u.high - u.low, 0.55 * 1.24);
  EXPECT_LE(u.low, u.mean.mean);
  EXPECT_GE(u.high, u.mean.mean);
  EXPECT_LT(u.parameter_share(), 0.02);
}

TEST(InputUncertainty, BoundsClipTheInterval) {
  std::vector<std::vector<double>> by_draw;
  for (double p : {0.90, 0.99, 1.0, 1.0, 0.95, 1.0}) by_draw.push_back({p, p});
  const auto u = InputUncertainty::of(by_draw, 0.0, 1.0);
  EXPECT_LE(u.high, 1.0);
  EXPECT_GE(u.low, 0.0);
  EXPECT_DOUBLE_EQ(u.noise_variance, 0.0);
  EXPECT_DOUBLE_EQ(u.parameter_share(), 1.0);
}

TEST(InputUncertainty, EmptyDrawsAreLeftOut) {
  const auto none = InputUncertainty::of({});
  EXPECT_EQ(none.draws, 0u);
  const auto one = InputUncertainty::of({{}, {3.0, 5.0}, {}});
  EXPECT_EQ(one.draws, 1u);
  EXPECT_DOUBLE_EQ(one.mean.mean, 4.0);
  EXPECT_DOUBLE_EQ(one.noise_variance, 2.0);
  EXPECT_DOUBLE_EQ(one.low, 4.0);
  EXPECT_DOUBLE_EQ(one.high, 4.0);
}

}  // namespace
}  // namespace cropline::engine
