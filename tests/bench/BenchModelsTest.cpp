// Each benchmark's model gives its exact answer, so that what the benchmarks time is the model
// they say they time.

#include <cmath>

#include <gtest/gtest.h>

#include "bench/BenchModels.hpp"
#include "models/analysis/MarkovLine.hpp"

namespace cropline::bench {
namespace {

TEST(BenchModels, PholdIsTheSameEventSequenceFiveWays) {
  // Each event's successor takes the next draw, so a loop that popped in another order would
  // draw other times and, almost surely, handle another number of events.
  const std::uint64_t bare = BenchModels::phold_bare(500);
  EXPECT_GT(bare, 400'000u);  // 1000 pending events at rate 1 for 500 s
  EXPECT_EQ(BenchModels::phold_bare_textbook(500), bare);
  EXPECT_EQ(BenchModels::phold_bare_carrying(500), bare);
  EXPECT_EQ(BenchModels::phold_raw(500), bare);
  EXPECT_EQ(BenchModels::phold_coroutine(500), bare);
}

TEST(BenchModels, PholdWithOtherPendingCountsIsOnePoissonCountFiveWays) {
  // 125 pending, the farm's mean: each is a Poisson process of rate 1 from time 0, so the
  // events before 2000 s are Poisson with mean 250,000; four standard deviations are 2,000.
  const std::uint64_t bare = BenchModels::phold_bare(2000, 125);
  EXPECT_NEAR(static_cast<double>(bare), 250'000.0, 4 * std::sqrt(250'000.0));
  EXPECT_EQ(BenchModels::phold_bare_textbook(2000, 125), bare);
  EXPECT_EQ(BenchModels::phold_bare_carrying(2000, 125), bare);
  EXPECT_EQ(BenchModels::phold_raw(2000, 125), bare);
  EXPECT_EQ(BenchModels::phold_coroutine(2000, 125), bare);
  EXPECT_NE(BenchModels::phold_bare(2000, 126), bare);
}

TEST(BenchModels, Mm1WaitsNineOnAverage) {
  // lambda 0.9, mu 1: Wq = rho / (mu - lambda) = 9. Four standard errors of the batch means.
  const auto r = BenchModels::mm1(BenchModels::kCustomers);
  EXPECT_NEAR(r.mean_wait, 9.0, 4 * r.batch_means_se) << r.batch_means_se;
  EXPECT_LT(r.batch_means_se, 0.5);
}

TEST(BenchModels, TandemGivesTheThroughputOfItsMarkovChain) {
  const models::MarkovLine exact({1.0, 1.1, 1.0}, {5, 5});
  EXPECT_NEAR(exact.throughput(), 0.858479, 5e-7);
  const auto r = BenchModels::tandem(BenchModels::kTandemParts);
  EXPECT_NEAR(r.throughput, exact.throughput(), 4 * r.batch_means_se) << r.batch_means_se;
  EXPECT_LT(r.batch_means_se, 0.01);
}

}  // namespace
}  // namespace cropline::bench
