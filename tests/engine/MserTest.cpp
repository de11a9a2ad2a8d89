#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "engine/Mser.hpp"

namespace cropline::engine {
namespace {

TEST(Mser, AConstantSeriesDeletesNothing) {
  const std::vector<double> series(1000, 3.25);
  const Mser m = Mser::of(series);
  EXPECT_EQ(m.batches, 200u);
  EXPECT_EQ(m.truncated, 0u);
  EXPECT_TRUE(m.settled);
  EXPECT_EQ(m.statistic, 0.0);
  EXPECT_EQ(m.mean, 3.25);
}

// Where the last batches agree exactly, as a periodic output's can, their statistic is 0; the
// cut is not sought there, so a settled series is not taken for one still changing.
TEST(Mser, TheSecondHalfIsNotSought) {
  std::vector<double> series;
  for (int i = 0; i < 990; ++i) series.push_back(i % 3 == 0 ? 2.0 : 0.0);
  for (int i = 0; i < 10; ++i) series.push_back(1.0);
  const Mser m = Mser::of(series);
  EXPECT_EQ(m.truncated, 0u);
  EXPECT_TRUE(m.settled);
}

// 100 observations at 10, then +1 and -1 in turn: the batches after the step have means 0.2
// and -0.2 in turn, whose spread over n batches is 0.04 n, so the statistic 0.04 / n is least
// with all 180 of them kept: 20 batches, the step's, are deleted.
TEST(Mser, AStepIsDeletedToTheBatch) {
  std::vector<double> series(100, 10.0);
  for (int i = 0; i < 900; ++i) series.push_back(i % 2 == 0 ? 1.0 : -1.0);
  series.push_back(50.0);  // a partial last batch is left out
  const Mser m = Mser::of(series);
  EXPECT_EQ(m.batches, 200u);
  EXPECT_EQ(m.truncated, 20u);
  EXPECT_EQ(m.truncated_observations(), 100u);
  EXPECT_TRUE(m.settled);
  EXPECT_NEAR(m.statistic, 0.04 / 180, 1e-15);
  EXPECT_NEAR(m.mean, 0.0, 1e-15);
}

// A series that never settles: for a ramp, deleting more always narrows what is left, so the
// least statistic is at the last cut sought, the first half's end, and the series is too
// short to tell.
TEST(Mser, ARampHasNotSettled) {
  std::vector<double> series;
  for (int i = 0; i < 1000; ++i) series.push_back(double(i));
  const Mser m = Mser::of(series);
  EXPECT_EQ(m.truncated, 100u);
  EXPECT_FALSE(m.settled);
}

// A plateau that is constant but for its last bits, as a difference of two sums over a run
// is, is not cut into: MSER would otherwise chase the rounding to the end of the first half.
TEST(Mser, RoundingIsNoSpread) {
  std::vector<double> series;
  for (int i = 0; i < 100; ++i) series.push_back(double(i));
  for (int i = 0; i < 900; ++i) series.push_back(101.0 + (i % 7 == 3 ? 1.3e-12 : -0.4e-12));
  const Mser m = Mser::of(series);
  EXPECT_EQ(m.truncated, 20u);
  EXPECT_TRUE(m.settled);
}

TEST(Mser, TooShortASeriesHasNotSettled) {
  const Mser m = Mser::of(std::vector<double>(9, 1.0));
  EXPECT_EQ(m.batches, 1u);
  EXPECT_EQ(m.truncated, 0u);
  EXPECT_FALSE(m.settled);
  try {
    (void)Mser::of(std::vector<double>(10, 1.0), 0);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), "MSER needs batches of at least one observation");
  }
}

}  // namespace
}  // namespace cropline::engine
