#include <cmath>

#include <gtest/gtest.h>

#include "engine/OnlineRegression.hpp"

namespace cropline::engine {
namespace {

TEST(OnlineRegression, EvenlySpacedPointsGiveTheirSpacingExactly) {
  OnlineRegression r;
  EXPECT_FALSE(r.defined());
  for (int k = 0; k < 1000; ++k) r.add(k, 7.5 * k);
  ASSERT_TRUE(r.defined());
  EXPECT_DOUBLE_EQ(r.slope(), 7.5);
  EXPECT_NEAR(r.slope_se(), 0.0, 1e-12);
}

TEST(OnlineRegression, MatchesTheClosedFormLeastSquaresLine) {
  // y = 2 + 3x with residuals +1, -1, +1, -1 at x = 0..3: slope 3 - 0.4 = 2.6 by the normal
  // equations (sxy = 13, sxx = 5), residual sum of squares 4 - 0.8 = 3.2 on 2 degrees of
  // freedom, so se = sqrt(1.6 / 5).
  OnlineRegression r;
  const double y[] = {3, 4, 9, 10};
  for (int k = 0; k < 4; ++k) r.add(k, y[k]);
  EXPECT_NEAR(r.slope(), 2.6, 1e-12);
  EXPECT_NEAR(r.slope_se(), std::sqrt(1.6 / 5), 1e-12);
}

TEST(OnlineRegression, APeriodicPatternConvergesAsOneOverNSquared) {
  // Gaps of 1 s and 3 s in turn (two staggered arms), 2 s an attempt, over an even number n of
  // attempts. The times deviate from 2k by 0, -1, 0, -1, ...: sum (k - kbar) r_k = -n / 4 and
  // sxx = n (n^2 - 1) / 12, so the slope is low by exactly 3 / (n^2 - 1). The span over the
  // attempts, (n / 2 + 3 (n / 2 - 1)) / (n - 1), is low by 1 / (n - 1).
  for (const int n : {100, 1000}) {
    OnlineRegression r;
    double t = 0;
    for (int k = 0; k < n; ++k) {
      r.add(k, t);
      if (k < n - 1) t += k % 2 == 0 ? 1.0 : 3.0;
    }
    SCOPED_TRACE(n);
    const double nn = double(n);
    EXPECT_NEAR(r.slope(), 2.0 - 3.0 / (nn * nn - 1), 1e-12);
    EXPECT_NEAR(t / (nn - 1), 2.0 - 1.0 / (nn - 1), 1e-12);
    // The standard error bounds the slope's error here.
    EXPECT_LT(3.0 / (nn * nn - 1), r.slope_se());
  }
}

}  // namespace
}  // namespace cropline::engine
