#include <numbers>
#include <string>

#include <gtest/gtest.h>

#include "scenarios/QuantityParser.hpp"

namespace cropline::scenarios {
namespace {

double si(const char* text, Dimension d) {
  std::string error;
  const auto v = QuantityParser::parse(text, d, error);
  EXPECT_TRUE(v.has_value()) << text << ": " << error;
  return v.value_or(-1);
}

std::string problem(const char* text, Dimension d) {
  std::string error;
  EXPECT_FALSE(QuantityParser::parse(text, d, error).has_value()) << text;
  return error;
}

TEST(QuantityParser, ConvertsToSI) {
  EXPECT_DOUBLE_EQ(si("100 mm", Dimension::length), 0.1);
  EXPECT_DOUBLE_EQ(si("0.4 m", Dimension::length), 0.4);
  EXPECT_DOUBLE_EQ(si("3.4 m/s", Dimension::speed), 3.4);
  EXPECT_DOUBLE_EQ(si("2 m/s^2", Dimension::acceleration), 2.0);
  EXPECT_EQ(si("40 deg/s", Dimension::angular_speed), 40);  // degrees, exactly
  EXPECT_DOUBLE_EQ(si("1 rad/s", Dimension::angular_speed), 180 / std::numbers::pi);
  EXPECT_DOUBLE_EQ(si("2.5 s", Dimension::time), 2.5);
  EXPECT_DOUBLE_EQ(si("8 h", Dimension::time), 28800);
  EXPECT_DOUBLE_EQ(si("15 /min", Dimension::frequency), 0.25);
  EXPECT_DOUBLE_EQ(si("60 r/min", Dimension::angular_speed), 360);
  EXPECT_DOUBLE_EQ(si("1.2 N", Dimension::force), 1.2);
  EXPECT_DOUBLE_EQ(si("95 %", Dimension::ratio), 0.95);
  EXPECT_DOUBLE_EQ(si("0.95", Dimension::ratio), 0.95);
  EXPECT_DOUBLE_EQ(si("  7e-3 m ", Dimension::length), 0.007);
}

TEST(QuantityParser, SaysWhatWasExpectedAndFound) {
  EXPECT_EQ(problem("8", Dimension::time),
            "expected a time with a unit, such as \"2.5 s\", found the bare number \"8\"");
  EXPECT_EQ(problem("3.4 m", Dimension::speed),
            "expected a speed such as \"0.5 m/s\", found \"3.4 m\", which is a length");
  EXPECT_EQ(problem("3 mps", Dimension::speed),
            "unknown unit 'mps' in \"3 mps\"; units for a speed: m/s, mm/s, m/min, km/h");
  EXPECT_EQ(problem("fast", Dimension::speed),
            "expected a speed such as \"0.5 m/s\", found \"fast\"");
  EXPECT_EQ(problem("inf s", Dimension::time), "expected a finite number in \"inf s\"");
}

TEST(QuantityParser, SaysWhyATimeIsNoKernelTime) {
  // 2^63 ns is 9.22e9 s; the kernel's tick is 1 ns.
  EXPECT_EQ(QuantityParser::time_problem(9.1e9, true), "");
  EXPECT_EQ(QuantityParser::time_problem(-9.1e9, false), "");
  EXPECT_EQ(QuantityParser::time_problem(9.3e9, true),
            "is beyond the longest time cropline represents (about 292 years)");
  EXPECT_EQ(QuantityParser::time_problem(-9.3e9, false),
            "is beyond the longest time cropline represents (about 292 years)");
  EXPECT_EQ(QuantityParser::time_problem(1e-9, true), "");
  EXPECT_EQ(QuantityParser::time_problem(4e-10, true), "is shorter than the kernel's tick of 1 ns");
  EXPECT_EQ(QuantityParser::time_problem(0, false), "");
}

}  // namespace
}  // namespace cropline::scenarios
