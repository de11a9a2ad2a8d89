#include <cmath>
#include <limits>
#include <vector>

#include <gtest/gtest.h>

#include "engine/ConfidenceInterval.hpp"
#include "engine/RandomStream.hpp"

namespace cropline::engine {
namespace {

TEST(ConfidenceInterval, TQuantilesMatchTables) {
  EXPECT_NEAR(ConfidenceInterval::t_quantile(0.95, 9), 2.262157, 1e-6);
  EXPECT_NEAR(ConfidenceInterval::t_quantile(0.95, 1), 12.706205, 1e-6);
  EXPECT_NEAR(ConfidenceInterval::t_quantile(0.99, 19), 2.860935, 1e-6);
  EXPECT_THROW(ConfidenceInterval::t_quantile(1.5, 3), std::invalid_argument);
}

// Bonferroni: m intervals each at 1 - 0.05 / m miss together at most 5 % of the time. One is
// the plain 95 %, to the bit, so that a pair's intervals are a run's.
TEST(ConfidenceInterval, BonferroniLevels) {
  EXPECT_EQ(ConfidenceInterval::bonferroni_level(1), 0.95);
  EXPECT_EQ(ConfidenceInterval::bonferroni_level(0), 0.95);
  EXPECT_DOUBLE_EQ(ConfidenceInterval::bonferroni_level(2), 0.975);
  EXPECT_DOUBLE_EQ(ConfidenceInterval::bonferroni_level(12), 1 - 0.05 / 12);
  EXPECT_NEAR(ConfidenceInterval::bonferroni_level(12), 0.995833, 1e-6);
}

// A level as compare and select print it: six significant digits of the mean and three of the
// half-width, the ends where a bound cuts the interval, the mean alone without one.
TEST(ConfidenceInterval, TextOfALevel) {
  ConfidenceInterval ci;
  ci.mean = 1781.436675;
  ci.half_width = 1.5771;
  EXPECT_EQ(ci.text(), "1781.44 +- 1.58");
  ConfidenceInterval share;
  share.mean = 0.9912;
  share.half_width = 0.02;
  EXPECT_EQ(share.within(0.0, 1.0).text(), "0.9912 [0.971, 1]");
  ConfidenceInterval one;
  one.mean = 480.9354;
  one.half_width = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(one.text(), "480.935");
}

TEST(ConfidenceInterval, HalfWidthOfASmallSample) {
  const std::vector<double> v = {15.11, 13.91, 12.90, 11.51, 11.37};
  const auto ci = ConfidenceInterval::student_t(v);
  EXPECT_NEAR(ci.mean, 12.96, 1e-12);
  // s = 1.593675 (two-pass, by hand), t(0.975, 4) = 2.776445 from tables
  EXPECT_NEAR(ci.stddev, 1.593675, 1e-6);
  EXPECT_NEAR(ci.half_width, 2.776445 * 1.593675 / std::sqrt(5.0), 1e-5);
  EXPECT_TRUE(ci.contains(12.96));
}

TEST(ConfidenceInterval, OneValueHasNoInterval) {
  const std::vector<double> v = {3.0};
  const auto ci = ConfidenceInterval::student_t(v);
  EXPECT_EQ(ci.mean, 3.0);
  EXPECT_TRUE(std::isnan(ci.half_width));
}

TEST(ConfidenceInterval, CoversTheTrueMeanAtTheNominalRate) {
  // 2000 intervals of 10 normal draws: coverage is binomial(2000, 0.95), sd 0.49 %;
  // four sd either side is 93.05 % .. 96.95 %.
  RandomStream rng(99, 0, "coverage");
  int covered = 0;
  const int trials = 2000;
  for (int k = 0; k < trials; ++k) {
    std::vector<double> v;
    for (int i = 0; i < 10; ++i) {
      // Sum of 12 uniforms minus 6 is close enough to normal for this check.
      double s = -6;
      for (int j = 0; j < 12; ++j) s += rng.uniform01();
      v.push_back(s);
    }
    if (ConfidenceInterval::student_t(v).contains(0.0)) ++covered;
  }
  const double rate = static_cast<double>(covered) / trials;
  const double sd = std::sqrt(0.95 * 0.05 / trials);
  EXPECT_NEAR(rate, 0.95, 4 * sd);
}

}  // namespace
}  // namespace cropline::engine
