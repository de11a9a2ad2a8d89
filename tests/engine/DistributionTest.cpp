#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "engine/Distribution.hpp"
#include "engine/Tally.hpp"

namespace cropline::engine {
namespace {

// Draws n values and checks the sample mean and variance against the exact moments.
// The mean of n draws has standard error sqrt(var / n); the sample variance has standard error
// about sqrt((m4 - var^2) / n), bounded here by var * sqrt(k / n) with k = 10 for these
// light-tailed kinds. Five standard errors keep a false alarm below 1e-6 per check.
void check_moments(const Distribution& d, const char* label) {
  RandomStream rng(2024, 0, label);
  const int n = 200000;
  Tally t;
  for (int i = 0; i < n; ++i) {
    const double x = d.sample(rng);
    ASSERT_GE(x, d.min()) << label;
    ASSERT_LE(x, d.max()) << label;
    t.add(x);
  }
  const double var = d.variance();
  EXPECT_NEAR(t.mean(), d.mean(), 5 * std::sqrt(var / n) + 1e-12) << label;
  EXPECT_NEAR(t.variance(), var, 5 * var * std::sqrt(10.0 / n) + 1e-12) << label;
}

TEST(Distribution, MomentsMatchTheory) {
  check_moments(Distribution::uniform(2, 5), "uniform");
  check_moments(Distribution::exponential(1.5), "exponential");
  check_moments(Distribution::normal(10, 2), "normal");
  check_moments(Distribution::normal(11.06, 2.25, 7.20, 16.60), "truncated normal");
  check_moments(Distribution::lognormal(0.0, 0.5), "lognormal");
  check_moments(Distribution::lognormal_from_moments(65.7, 12.22, 39.3, 93.8), "trunc lognormal");
  check_moments(Distribution::triangular(1, 2, 4), "triangular");
  check_moments(Distribution::weibull(1.5, 300), "weibull");
  check_moments(Distribution::empirical({1, 2, 5}, {1, 2, 1}), "empirical");
  check_moments(Distribution::bernoulli(0.84), "bernoulli");
}

TEST(Distribution, ClosedFormMoments) {
  EXPECT_DOUBLE_EQ(Distribution::constant(2.5).mean(), 2.5);
  EXPECT_DOUBLE_EQ(Distribution::constant(2.5).variance(), 0.0);
  EXPECT_DOUBLE_EQ(Distribution::triangular(1, 2, 4).mean(), 7.0 / 3);
  EXPECT_DOUBLE_EQ(Distribution::empirical({1, 2, 5}, {1, 2, 1}).mean(), 2.5);
  EXPECT_NEAR(Distribution::weibull(1.0, 3.0).mean(), 3.0, 1e-12);  // shape 1 is exponential
  // A normal truncated symmetrically keeps its mean.
  EXPECT_NEAR(Distribution::normal(5, 1, 3, 7).mean(), 5.0, 1e-12);
  const double s2 = 0.25;
  EXPECT_NEAR(Distribution::lognormal(0.0, 0.5).mean(), std::exp(s2 / 2), 1e-12);
  EXPECT_NEAR(Distribution::lognormal_from_moments(65.7, 12.22).mean(), 65.7, 1e-9);
  EXPECT_NEAR(std::sqrt(Distribution::lognormal_from_moments(65.7, 12.22).variance()), 12.22, 1e-9);
}

// An empirical draw is the value whose cumulative weight is the first above the draw's
// uniform, as std::upper_bound finds it: checked against it for 1 to 9 values, with weights of
// zero among them (cumulative weights that repeat, which a value of weight zero never wins).
TEST(Distribution, AnEmpiricalDrawIsTheFirstValueAboveItsUniform) {
  for (std::size_t n = 1; n <= 9; ++n) {
    std::vector<double> values, weights, cumulative;
    double total = 0;
    for (std::size_t i = 0; i < n; ++i) {
      values.push_back(10.0 * static_cast<double>(i));
      weights.push_back(i % 3 == 1 ? 0.0 : 1.0 + static_cast<double>(i));
      total += weights.back();
    }
    double sum = 0;
    for (const double w : weights) cumulative.push_back((sum += w) / total);
    cumulative.back() = 1.0;
    const Distribution d = Distribution::empirical(values, weights);
    RandomStream drawn(3, n, "empirical"), same(3, n, "empirical");
    std::vector<int> hits(n, 0);
    for (int k = 0; k < 20000; ++k) {
      const double u = same.uniform01();
      const auto at = std::upper_bound(cumulative.begin(), cumulative.end(), u);
      const double want = values[static_cast<std::size_t>(at - cumulative.begin())];
      const double got = d.sample(drawn);
      ASSERT_EQ(got, want) << n << " values, draw " << k;
      ++hits[static_cast<std::size_t>(got / 10.0)];
    }
    for (std::size_t i = 0; i < n; ++i) EXPECT_EQ(hits[i] == 0, weights[i] == 0.0) << n << " " << i;
  }
}

TEST(Distribution, EveryKindUsesExactlyOneUniformPerDraw) {
  const std::vector<Distribution> kinds = {
      Distribution::constant(1),     Distribution::uniform(0, 1),
      Distribution::exponential(1),  Distribution::normal(0, 1, -1, 1),
      Distribution::lognormal(0, 1), Distribution::triangular(0, 1, 2),
      Distribution::weibull(2, 1),   Distribution::empirical({1, 2}, {1, 1}),
      Distribution::bernoulli(0.5)};
  for (const Distribution& d : kinds) {
    RandomStream a(5, 0, "s"), b(5, 0, "s");
    for (int i = 0; i < 10; ++i) (void)d.sample(a);
    for (int i = 0; i < 10; ++i) (void)b.uniform01();
    EXPECT_EQ(a.next_u64(), b.next_u64()) << d.describe();
  }
}

TEST(Distribution, ATimeDrawnPastTheClocksRangeIsItsEnd) {
  // A mean of 4e9 s (127 years) is a duration the clock holds; a tenth of its draws are
  // beyond the clock's 9.2e9 s, and those are its end, not an error.
  const Distribution d = Distribution::exponential(4e9);
  RandomStream a(7, 0, "s"), b(7, 0, "s");
  const int n = 1000;
  int past = 0;
  for (int i = 0; i < n; ++i) {
    const Time t = d.sample_time(a);
    const double v = d.sample(b);
    if (v * 1e9 >= 9.2e18) {
      EXPECT_EQ(t, Time::max()) << v;
      ++past;
    } else {
      EXPECT_EQ(t, Time::seconds(v));
    }
  }
  const double p = std::exp(-9.2e9 / 4e9);
  EXPECT_NEAR(past, n * p, 5 * std::sqrt(n * p * (1 - p)));
}

TEST(Distribution, BadParametersAreRefusedWithTheValue) {
  auto message = [](auto make) {
    try {
      make();
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(message([] { Distribution::exponential(-1); }),
            "exponential mean must be positive, got -1");
  EXPECT_EQ(message([] { Distribution::normal(0, 1, 2, 1); }),
            "normal truncation needs lo < hi, got [2, 1]");
  EXPECT_EQ(message([] { Distribution::triangular(3, 1, 2); }),
            "triangular needs lo <= mode <= hi and lo < hi, got (3, 1, 2)");
  EXPECT_EQ(message([] { Distribution::bernoulli(1.5); }),
            "bernoulli probability must lie in [0, 1], got 1.5");
  EXPECT_EQ(message([] {
              Distribution::empirical({1, 2}, {1});
            }),
            "empirical needs as many weights as values, got 2 values and 1 weights");
  EXPECT_EQ(message([] { Distribution::weibull(0, 1); }),
            "weibull needs a positive shape and scale, got shape 0 scale 1");
}

TEST(Distribution, DescribesItself) {
  EXPECT_EQ(Distribution::exponential(2).describe(), "exponential(mean 2)");
  EXPECT_EQ(Distribution::normal(11.06, 2.25, 7.2, 16.6).describe(),
            "normal(11.06, 2.25) on [7.2, 16.6]");
}

}  // namespace
}  // namespace cropline::engine
