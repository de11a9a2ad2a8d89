#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

#include "engine/KimNelson.hpp"
#include "engine/Quantiles.hpp"
#include "engine/RandomStream.hpp"

namespace cropline::engine {
namespace {

// eta = ((2 alpha / (k - 1))^(-2 / (n0 - 1)) - 1) / 2 and h2 = 2 eta (n0 - 1), worked out
// apart (Python, double precision).
TEST(KimNelson, ConstantsAreThoseOfThePaper) {
  EXPECT_NEAR(KimNelson::eta(2, 10, 0.05), 0.3340502686000293, 1e-15);
  EXPECT_NEAR(KimNelson(2, 10, 1.0).h2(), 6.012904834800527, 1e-13);
  EXPECT_NEAR(KimNelson(4, 10, 1.0).h2(), 10.16424335913898, 1e-13);
  EXPECT_NEAR(KimNelson(10, 20, 1.0).h2(), 11.511484538672446, 1e-13);
  EXPECT_NEAR(KimNelson(3, 2, 1.0).h2(), 399.0, 1e-10);
}

// k = 3, n0 = 2, delta = 1, so h2 = 399. Each pair's differences, -10 and -10.2 (and -10 and
// -9.8), have S2 = 0.02, so W = (1 / 4)(399 x 0.02 - 2) = 1.495 at r = 2: system 0 (mean 0)
// falls below system 1 (10.1) by more, and system 1 below system 2 (20).
TEST(KimNelson, TheFirstStageScreensByEachPairsVariance) {
  KimNelson kn(3, 2, 1.0);
  kn.add(std::vector<double>{0, 10, 20});
  EXPECT_FALSE(kn.done());
  EXPECT_TRUE(std::isinf(kn.bound()));
  kn.add(std::vector<double>{0, 10.2, 20});
  EXPECT_NEAR(kn.pair_variance(0, 1), 0.02, 1e-12);
  EXPECT_NEAR(kn.pair_variance(1, 2), 0.02, 1e-12);
  EXPECT_NEAR(kn.pair_variance(0, 2), 0.0, 1e-12);
  ASSERT_TRUE(kn.done());
  EXPECT_EQ(kn.leader(), 2u);
  EXPECT_EQ(kn.fate(0).by, 1u);  // the first it fell below, in order
  EXPECT_EQ(kn.fate(1).by, 2u);
  EXPECT_EQ(kn.fate(0).observations, 2u);
  EXPECT_FALSE(kn.fate(2).out);
}

// k = 2, n0 = 2, delta = 1: h2 = 99. The differences -1 and -3 give S2 = 2, so W(2) = 49 and
// neither leaves at r = 2 (means 0 and 2). At r = 3, W(3) = (1 / 6)(198 - 3) = 32.5 and the
// means are 0 and 103 / 3 = 34.33: system 0 leaves. The bound is 198 observations.
TEST(KimNelson, ASystemLeavesOnceItsGapExceedsTheShrinkingAllowance) {
  KimNelson kn(2, 2, 1.0);
  kn.add(std::vector<double>{0, 1});
  kn.add(std::vector<double>{0, 3});
  EXPECT_FALSE(kn.done());
  EXPECT_NEAR(kn.bound(), 198.0, 1e-9);
  kn.add(std::vector<double>{0, 100});
  ASSERT_TRUE(kn.done());
  EXPECT_EQ(kn.leader(), 1u);
  EXPECT_EQ(kn.fate(0).observations, 3u);
  EXPECT_NEAR(kn.mean(1), 104.0 / 3, 1e-12);
  EXPECT_THROW(kn.add(std::vector<double>{0, 0}), std::logic_error);
}

// A gap of 32 at r = 3 is within W = 32.5: both stay.
TEST(KimNelson, AGapWithinTheAllowanceKeepsBoth) {
  KimNelson kn(2, 2, 1.0);
  kn.add(std::vector<double>{0, 1});
  kn.add(std::vector<double>{0, 3});
  kn.add(std::vector<double>{0, 92});  // mean 96 / 3 = 32
  EXPECT_FALSE(kn.done());
  EXPECT_EQ(kn.survivors().size(), 2u);
}

// Lines that are the same line give the same values: every S2 is 0, so every W is 0 at once
// and the procedure ends at its first stage with the first of them.
TEST(KimNelson, IdenticalSystemsEndAtTheFirstStageTied) {
  KimNelson kn(3, 5, 0.1);
  for (int j = 0; j < 5; ++j) kn.add(std::vector<double>{1.0 + j, 1.0 + j, 1.0 + j});
  ASSERT_TRUE(kn.done());
  EXPECT_EQ(kn.bound(), 0.0);
  EXPECT_EQ(kn.leader(), 0u);
  EXPECT_TRUE(kn.tied());
}

TEST(KimNelson, RefusesWhatItCannotTake) {
  EXPECT_THROW(KimNelson(1, 10, 1.0), std::invalid_argument);
  EXPECT_THROW(KimNelson(2, 1, 1.0), std::invalid_argument);
  EXPECT_THROW(KimNelson(2, 10, 0.0), std::invalid_argument);
  EXPECT_THROW(KimNelson(2, 10, INFINITY), std::invalid_argument);
  EXPECT_THROW(KimNelson(2, 10, 1.0, 1.0), std::invalid_argument);
  KimNelson kn(2, 2, 1.0);
  EXPECT_THROW(kn.add(std::vector<double>{0}), std::invalid_argument);
}

// Observation j of system i: mu_i + common Z_j + own e_ij, normal; the common part is what
// common random numbers share between lines.
struct Macro {
  std::size_t chosen;
  std::uint64_t observations;  // of all systems together
};

Macro select(const std::vector<double>& mu, double common_sd, double own_sd, std::uint64_t seed,
             double delta) {
  RandomStream rng(seed, 0, "kn");
  const std::size_t k = mu.size();
  KimNelson kn(k, 10, delta);
  std::vector<double> x(k);
  std::uint64_t taken = 0;
  while (!kn.done()) {
    const double z = common_sd * Quantiles::normal(rng.uniform_open01());
    for (std::size_t i = 0; i < k; ++i) {
      x[i] = mu[i] + z + own_sd * Quantiles::normal(rng.uniform_open01());
      taken += kn.in(i) ? 1 : 0;
    }
    kn.add(x);
  }
  return {kn.leader(), taken};
}

// The slippage configuration, the least favourable for an indifference zone: the best (here
// system 2 of 5) exactly delta above four equal others, delta a quarter of the noise, so that
// the first stage alone (a difference's standard error sqrt(2 / 10) = 0.45) would often choose
// wrongly. The procedure promises a correct
// choice in at least 95 % of macro-replications; over 1000, the share of correct choices has a
// standard error of at most sqrt(0.95 x 0.05 / 1000) = 0.0069 at 0.95, so it must be above
// 0.95 - 3 x 0.0069.
TEST(KimNelson, ChoosesTheBestAtLeastAsOftenAsPromised) {
  const std::vector<double> mu = {0, 0, 0.25, 0, 0};
  int correct = 0;
  for (std::uint64_t m = 0; m < 1000; ++m) correct += select(mu, 0.0, 1.0, m, 0.25).chosen == 2;
  EXPECT_GE(correct / 1000.0, 0.95 - 3 * std::sqrt(0.95 * 0.05 / 1000));
}

// The procedure reads only differences, so noise that every system shares (what common random
// numbers give) changes nothing it does. Independent noise of the same size a system needs
// about (4 + 1) / 1 = 5 times the runs: a pair's difference then has variance 2 x 5 = 10, not 2.
TEST(KimNelson, CommonNoiseCancelsAndIndependentNoiseCostsRuns) {
  const std::vector<double> mu = {0, 0.5, 1};
  std::uint64_t with_common = 0, without = 0, independent = 0;
  for (std::uint64_t m = 0; m < 200; ++m) {
    const Macro a = select(mu, 2.0, 1.0, m, 0.5), b = select(mu, 0.0, 1.0, m, 0.5);
    EXPECT_EQ(a.chosen, b.chosen) << "macro-replication " << m;
    with_common += a.observations;
    without += b.observations;
    independent += select(mu, 0.0, std::sqrt(5.0), m, 0.5).observations;
  }
  EXPECT_EQ(with_common, without);
  EXPECT_GT(independent, 3 * without);
}

// With every mean equal no choice is wrong, and the procedure still ends: by the bound its
// first stage sets, at the latest.
TEST(KimNelson, EqualMeansEndByTheBound) {
  for (std::uint64_t m = 0; m < 20; ++m) {
    RandomStream rng(m, 0, "kn");
    KimNelson kn(3, 10, 0.5);
    double bound = 0;
    while (!kn.done()) {
      std::vector<double> x(3);
      for (double& v : x) v = Quantiles::normal(rng.uniform_open01());
      kn.add(x);
      if (kn.observations() == 10) bound = kn.bound();
    }
    EXPECT_LE(double(kn.observations()), std::max(10.0, std::ceil(bound)));
  }
}

}  // namespace
}  // namespace cropline::engine
