#include <cmath>
#include <limits>
#include <string>

#include <gtest/gtest.h>

#include "engine/InputError.hpp"
#include "scenarios/Precision.hpp"

namespace cropline::scenarios {
namespace {

// The half-width falls as one over the square root of the replications: twice too wide after
// 10 asks for 40; a round adds at least the first round's replications and stops at the most.
TEST(Precision, EachRoundAsksForWhatTheHalfWidthSays) {
  const Precision p{"good_per_h", 1.0, 100};
  EXPECT_EQ(p.first_round(10), 10u);
  EXPECT_EQ(p.first_round(1), 2u);
  EXPECT_EQ(p.first_round(500), 100u);
  EXPECT_EQ(p.next_round(10, 10, 2.0), 40u);
  EXPECT_EQ(p.next_round(10, 10, 1.1), 20u);  // 12.1 asked, 10 more at least
  EXPECT_EQ(p.next_round(40, 10, 3.0), 100u);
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
