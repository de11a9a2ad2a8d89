#include <cmath>
#include <limits>
#include <string>

#include <gtest/gtest.h>

#include "engine/InputError.hpp"
#include "scenarios/Precision.hpp"

namespace cropline::scenarios {
namespace {

// The half-width is t(n - 1) s / sqrt(n). Twice too wide after 10 implies s = 2 sqrt(10) /
// t(9) = 2.796, and the fewest runs m with t(m - 1) 2.796 / sqrt(m) <= 1 are 33 (t(32) =
// 2.037; 32 give 1.008), not the 40 that sqrt(m) alone would ask for. After 2 runs, t(1) =
// 12.71: 20 times too wide asks for 22 (t(21) = 2.080), not 800. A round adds at least the
// first round's replications and stops at the most. (The quantiles: mpmath, 30 digits.)
TEST(Precision, EachRoundAsksForWhatTheHalfWidthSays) {
  const Precision p{"good_per_h", 1.0, 100};
  EXPECT_EQ(p.first_round(10), 10u);
  EXPECT_EQ(p.first_round(1), 2u);
  EXPECT_EQ(p.first_round(500), 100u);
  EXPECT_EQ(p.next_round(10, 10, 2.0), 33u);
  EXPECT_EQ(p.next_round(2, 2, 20.0), 22u);
  EXPECT_EQ(p.next_round(2, 2, 5.0), 4u);     // three would give 1.382
  EXPECT_EQ(p.next_round(10, 10, 1.1), 20u);  // 12 would do; 10 more at least
  EXPECT_EQ(p.next_round(40, 10, 3.0), 100u);
  // At 97.5 %, each difference's level in a family of two, both t quantiles are wider: 31.
  EXPECT_EQ(p.next_round(10, 10, 2.0, 0.975), 31u);
  // A first round of two without an interval adds the step.
  EXPECT_EQ(p.next_round(2, 2, std::numeric_limits<double>::quiet_NaN()), 4u);
  EXPECT_EQ(p.outcome(true).json().dump(),
            R"({"half_width":1.0,"kpi":"good_per_h","max_replications":100,"reached":true})");
  EXPECT_EQ(p.outcome(false).text("the difference in ", 100),
            "  run to the difference in good_per_h +- 1: NOT reached within 100 replications "
            "(--max-replications)\n");
}

TEST(Precision, WhatCannotBeRunToIsRefused) {
  const auto message = [](const Precision& p) {
    try {
      p.check("");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_EQ(message({"good_per_h", 1, 1000}), "accepted");
  EXPECT_EQ(message({"good_per_hr", 1, 1000}),
            "unknown KPI 'good_per_hr' to run to a precision; did you mean 'good_per_h'?");
  EXPECT_EQ(message({"wip", 0, 1000}), "the half-width to run 'wip' to must be a positive number");
  EXPECT_EQ(message({"wip", INFINITY, 1000}),
            "the half-width to run 'wip' to must be a positive number");
  EXPECT_EQ(message({"wip", 1, 1}),
            "the most replications to run to a precision must be 2 to 100000, not 1");
  EXPECT_EQ(message({"wip", 1, 100001}),
            "the most replications to run to a precision must be 2 to 100000, not 100001");
}

}  // namespace
}  // namespace cropline::scenarios
