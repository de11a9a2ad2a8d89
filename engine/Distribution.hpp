#pragma once

#include <limits>
#include <string>
#include <variant>
#include <vector>

#include "engine/RandomStream.hpp"
#include "engine/Time.hpp"

namespace cropline::engine {

// A univariate distribution for times, sizes and outcomes. Every kind draws by inverse
// transform from exactly one uniform number: two scenarios that differ only in a parameter
// consume their streams in step, which keeps common random numbers aligned.
class Distribution {
 public:
  static constexpr double inf = std::numeric_limits<double>::infinity();

  static Distribution constant(double value);
  static Distribution uniform(double lo, double hi);
  static Distribution exponential(double mean);
  // Normal(mean, sd) truncated to [lo, hi].
  static Distribution normal(double mean, double sd, double lo = -inf, double hi = inf);
  // exp(Normal(mu, sigma)), truncated to [lo, hi] (lo >= 0).
  static Distribution lognormal(double mu, double sigma, double lo = 0.0, double hi = inf);
  // The lognormal whose untruncated mean and standard deviation are given.
  static Distribution lognormal_from_moments(double mean, double sd, double lo = 0.0,
                                             double hi = inf);
  static Distribution triangular(double lo, double mode, double hi);
  static Distribution weibull(double shape, double scale);
  // Values with relative weights (need not sum to 1).
  static Distribution empirical(std::vector<double> values, std::vector<double> weights);
  static Distribution bernoulli(double p);

  // The distribution of k X (k > 0): a change of unit.
  Distribution scaled(double k) const;

  double sample(RandomStream& rng) const;
  Time sample_time(RandomStream& rng) const { return Time::drawn_seconds(sample(rng)); }

  // Exact moments of the distribution as given (truncation included).
  double mean() const;
  double variance() const;
  double min() const;
  double max() const;
  std::string describe() const;

 private:
  struct Constant {
    double v;
  };
  struct Uniform {
    double lo, hi;
  };
  struct Exponential {
    double mean;
  };
  struct Normal {
    double mean, sd, lo, hi, p_lo, p_hi;
  };
  struct LogNormal {
    double mu, sigma, lo, hi, p_lo, p_hi;
  };
  struct Triangular {
    double lo, mode, hi;
  };
  struct Weibull {
    double shape, scale;
  };
  struct Empirical {
    std::vector<double> values, cumulative;
  };
  struct Bernoulli {
    double p;
  };
  using Kind = std::variant<Constant, Uniform, Exponential, Normal, LogNormal, Triangular, Weibull,
                            Empirical, Bernoulli>;

  explicit Distribution(Kind k) : kind_(std::move(k)) {}
  Kind kind_;
};

}  // namespace cropline::engine
