#include <cmath>

#include <gtest/gtest.h>

#include "engine/Quantiles.hpp"

namespace cropline::engine {
namespace {

// The double-precision normal quantile against published values (to 16 digits) across the
// range draws reach, and inverse to the distribution function everywhere.
TEST(Quantiles, TheNormalQuantileIsAccurateInDouble) {
  const std::pair<double, double> known[] = {{0.975, 1.959963984540054},
                                             {0.5, 0.0},
                                             {0.8413447460685429, 1.0},
                                             {1e-10, -6.361340902404056},
                                             {1e-12, -7.034483825301131}};
  for (const auto& [p, z] : known) {
    EXPECT_NEAR(Quantiles::normal(p), z, 2e-15 * std::max(1.0, std::abs(z))) << p;
  }
  for (double p = 1e-9; p < 1; p += 0.0137) {
    EXPECT_NEAR(Quantiles::normal_cdf(Quantiles::normal(p)), p, 1e-14 * p) << p;
  }
}

TEST(Quantiles, TheOthers) {
  EXPECT_NEAR(Quantiles::student_t(1, 0.75), 1.0, 1e-14);  // Cauchy: tan(pi / 4)
  EXPECT_NEAR(Quantiles::student_t(1e7, 0.975), 1.959963984540054, 1e-6);
  EXPECT_NEAR(Quantiles::beta(2, 1, 0.25), 0.5, 1e-14);  // the quantile of x^2 is sqrt(p)
  EXPECT_NEAR(Quantiles::gamma(1, 0.5), std::log(2.0), 1e-14);
  EXPECT_NEAR(Quantiles::tgamma(5), 24, 1e-12);
}

}  // namespace
}  // namespace cropline::engine
