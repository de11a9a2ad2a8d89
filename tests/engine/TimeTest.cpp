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
  EXPECT_THROW(Time::seconds(1e10), std::domain_error);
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
