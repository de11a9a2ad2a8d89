#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "engine/Time.hpp"

namespace cropline::engine {
namespace {

using namespace literals;

TEST(Time, LiteralsAreExactTicks) {
  EXPECT_EQ((2.5_s).ticks(), 2'500'000'000);
  EXPECT_EQ((3_min).ticks(), 180'000'000'000);
  EXPECT_EQ((8_h).ticks(), 28'800'000'000'000);
  EXPECT_EQ((1.5_h), 90_min);
  EXPECT_EQ((250_ms).ticks(), 250'000'000);
  EXPECT_EQ((7_ns).ticks(), 7);
}

TEST(Time, SecondsRoundToNearestNanosecond) {
  EXPECT_EQ(Time::seconds(1e-9 * 0.49).ticks(), 0);
  EXPECT_EQ(Time::seconds(1e-9 * 0.51).ticks(), 1);
  EXPECT_EQ(Time::seconds(-2.0).ticks(), -2'000'000'000);
  EXPECT_DOUBLE_EQ(Time::minutes(1.5).to_seconds(), 90.0);
}

// The inline rounding is std::llround's, to the tick: halves go away from zero, the double
// just below a half goes down, and times too large for a fraction are already whole. Each
// probe is a number of ticks t, reached as the seconds s whose s * 1e9 is exactly t (the
// nearest such s, found by stepping), so that the halves really are halves.
TEST(Time, SecondsRoundAsLlroundDoes) {
  std::vector<double> ticks = {0.5,
                               -0.5,
                               1.5,
                               -2.5,
                               std::nextafter(0.5, 0.0),
                               std::nextafter(-0.5, 0.0),
                               std::nextafter(2.5, 3.0),
                               4503599627370495.5,   // 2^52 - 0.5
                               -4503599627370495.5,  // -(2^52 - 0.5)
                               9007199254740994.0,   // 2^53 + 2
                               9.1e18,
                               -9.1e18};
  std::mt19937_64 gen(15);
  std::uniform_real_distribution<double> any(-1e6, 1e6);
  for (int i = 0; i < 100000; ++i) ticks.push_back(any(gen));
  for (int i = 0; i < 1000; ++i) ticks.push_back(std::floor(any(gen)) + 0.5);
  int exact = 0, halves = 0;
  for (const double t : ticks) {
    double s = t / 1e9;
    for (int step = 0; step < 4 && s * 1e9 != t; ++step) {
      s = std::nextafter(s, s * 1e9 < t ? HUGE_VAL : -HUGE_VAL);
    }
    const double product = s * 1e9;
    exact += product == t;
    halves += product == t && std::fabs(t - std::trunc(t)) == 0.5;
    EXPECT_EQ(Time::seconds(s).ticks(), std::llround(product)) << "at " << product << " ticks";
  }
  // Most probes are met exactly (some numbers of ticks are no double's product with 1e9), and
  // so are most of the halves: the comparisons above did test the halves.
  EXPECT_GT(exact, 90000) << halves;
  EXPECT_GT(halves, 800) << exact;
}

TEST(Time, ArithmeticIsExactAndAssociative) {
  const Time a = Time::seconds(0.1), b = Time::seconds(0.2), c = Time::seconds(0.3);
  EXPECT_EQ((a + b) + c, a + (b + c));
  EXPECT_EQ(a + b, c);  // in double seconds 0.1 + 0.2 != 0.3
  EXPECT_EQ(c - a, b);
  EXPECT_EQ(a * 3, c);
  EXPECT_DOUBLE_EQ(c / a, 3.0);
  EXPECT_LT(a, b);
}

TEST(Time, UnrepresentableSecondsAreRefused) {
  EXPECT_THROW(Time::seconds(std::nan("")), std::domain_error);
  try {
    (void)Time::seconds(1e10);
    FAIL() << "accepted";
  } catch (const std::domain_error& e) {
    EXPECT_STREQ(e.what(),
                 "a time of 1e+10 s is beyond the clock's range of 2^63 ns (about 292 years)");
  }
}

TEST(Time, ADrawPastTheClocksRangeIsItsEnd) {
  EXPECT_EQ(Time::drawn_seconds(2.5), 2.5_s);
  EXPECT_EQ(Time::drawn_seconds(1.05e10), Time::max());
  EXPECT_EQ(Time::drawn_seconds(1e300), Time::max());
  EXPECT_THROW((void)Time::drawn_seconds(std::nan("")), std::domain_error);
  EXPECT_THROW((void)Time::drawn_seconds(-1e10), std::domain_error);
}

TEST(Time, ASumOrProductPastTheClocksRangeIsItsEnd) {
  // 150 years twice: each a duration the clock holds, their sum not.
  const Time years = Time::hours(150 * 8760);
  EXPECT_EQ(years + years, Time::max());
  Time t = years;
  t += years;
  EXPECT_EQ(t, Time::max());
  EXPECT_EQ(Time::max() + 1_s, Time::max());
  EXPECT_EQ(-years + -years, Time::from_ticks(std::numeric_limits<Time::rep>::min()));
  // Up to the end itself, sums are exact.
  EXPECT_EQ(Time::from_ticks(std::numeric_limits<Time::rep>::max() - 1) + Time::from_ticks(1),
            Time::max());
  EXPECT_EQ((years + 1_s) - years, 1_s);
  // And a product: an index of 100 days on a chain of 100,000 places.
  EXPECT_EQ(Time::hours(2400) * 100'000, Time::max());
  EXPECT_EQ(Time::hours(2400) * -100'000, Time::from_ticks(std::numeric_limits<Time::rep>::min()));
  EXPECT_EQ(Time::hours(2400) * 1000, Time::hours(2'400'000));
}

TEST(Time, PrintsExactSecondsWithoutTrailingZeros) {
  EXPECT_EQ((2.5_s).to_string(), "2.5 s");
  EXPECT_EQ((1_s).to_string(), "1 s");
  EXPECT_EQ((1_ns).to_string(), "0.000000001 s");
  EXPECT_EQ((-1.25_s).to_string(), "-1.25 s");
  EXPECT_EQ(Time::max().to_string(), "inf");
  EXPECT_EQ(fmt::format("{}", 90_min), "5400 s");
}

}  // namespace
}  // namespace cropline::engine
