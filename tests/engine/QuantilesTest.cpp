#include <cmath>
#include <limits>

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

// The tails a draw can reach (a uniform in double comes within 2^-53 of 0 and 1), the
// symmetry the algorithm's two tails must keep, and the ends of the range, which a truncated
// draw may round onto: -inf and +inf there, which its clamp turns into the truncation's ends.
TEST(Quantiles, TheNormalQuantileHoldsInTheTailsAndAtTheEnds) {
  // A relative error e in z is one of about z^2 e in the tail's probability, so the quantile
  // to 2e-15 (as above) allows the round trip 2e-15 z^2 besides the 1e-14 above.
  for (double p = 1e-300; p < 0.4; p *= 7.3) {
    const double z = Quantiles::normal(p);
    EXPECT_NEAR(Quantiles::normal_cdf(z), p, (1e-14 + 2e-15 * z * z) * p) << p;
  }
  // 1 - p is exact for these p (central and tail), so the quantiles are exact opposites.
  for (const double p : {0.375, 0.25, 0.0625, std::ldexp(1.0, -10), std::ldexp(1.0, -40)}) {
    EXPECT_EQ(Quantiles::normal(1.0 - p), -Quantiles::normal(p)) << p;
  }
  // Boost's quantile in long double: -8.2095361516013869 and -37.047096299361199.
  EXPECT_NEAR(Quantiles::normal(std::ldexp(1.0, -53)), -8.2095361516013869, 2e-15 * 8.21);
  EXPECT_NEAR(Quantiles::normal(1e-300), -37.047096299361199, 2e-15 * 37.05);
  EXPECT_EQ(Quantiles::normal(0.0), -std::numeric_limits<double>::infinity());
  EXPECT_EQ(Quantiles::normal(1.0), std::numeric_limits<double>::infinity());
  EXPECT_TRUE(std::isnan(Quantiles::normal(1.5)));
  EXPECT_TRUE(std::isnan(Quantiles::normal(std::numeric_limits<double>::quiet_NaN())));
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
