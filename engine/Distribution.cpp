#include "engine/Distribution.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

#include <fmt/format.h>

#include "engine/Quantiles.hpp"

namespace cropline::engine {
namespace {

double phi(double z) {
  return std::isinf(z) ? 0.0 : Quantiles::normal_pdf(z);
}
double cdf(double z) {
  if (z == -Distribution::inf) return 0.0;
  if (z == Distribution::inf) return 1.0;
  return Quantiles::normal_cdf(z);
}
double z_phi(double z) {
  return std::isinf(z) ? 0.0 : z * phi(z);
}

[[noreturn]] void bad(const std::string& what) {
  throw std::invalid_argument(what);
}

// std::upper_bound's index (the first element above u) in the ascending, non-empty `sorted`,
// by a search that halves its range without a branch: u is a fresh uniform, so each of a
// binary search's branches was mispredicted about half the time.
std::size_t first_above(const std::vector<double>& sorted, double u) {
  const double* base = sorted.data();
  for (std::size_t n = sorted.size(); n > 1;) {
    const std::size_t half = n / 2;
    base = base[half] <= u ? base + half : base;
    n -= half;
  }
  return static_cast<std::size_t>(base - sorted.data()) + (*base <= u ? 1 : 0);
}

void check_bounds(const char* kind, double lo, double hi) {
  if (std::isnan(lo) || std::isnan(hi) || !(lo < hi)) {
    bad(fmt::format("{} truncation needs lo < hi, got [{}, {}]", kind, lo, hi));
  }
}

template <class... Fs>
struct Overload : Fs... {
  using Fs::operator()...;
};
template <class... Fs>
Overload(Fs...) -> Overload<Fs...>;

}  // namespace

Distribution Distribution::constant(double value) {
  if (!std::isfinite(value)) bad(fmt::format("constant value must be finite, got {}", value));
  return Distribution(Constant{value});
}

Distribution Distribution::uniform(double lo, double hi) {
  if (!(std::isfinite(lo) && std::isfinite(hi) && lo <= hi)) {
    bad(fmt::format("uniform needs finite lo <= hi, got [{}, {}]", lo, hi));
  }
  return Distribution(Uniform{lo, hi});
}

Distribution Distribution::exponential(double mean) {
  if (!(mean > 0) || !std::isfinite(mean)) {
    bad(fmt::format("exponential mean must be positive, got {}", mean));
  }
  return Distribution(Exponential{mean});
}

Distribution Distribution::normal(double mean, double sd, double lo, double hi) {
  if (!std::isfinite(mean) || !(sd > 0) || !std::isfinite(sd)) {
    bad(fmt::format("normal needs a finite mean and a positive sd, got mean {} sd {}", mean, sd));
  }
  check_bounds("normal", lo, hi);
  const double p_lo = cdf((lo - mean) / sd), p_hi = cdf((hi - mean) / sd);
  if (!(p_hi > p_lo)) bad(fmt::format("normal truncation [{}, {}] has no probability", lo, hi));
  return Distribution(Normal{mean, sd, lo, hi, p_lo, p_hi});
}

Distribution Distribution::lognormal(double mu, double sigma, double lo, double hi) {
  if (!std::isfinite(mu) || !(sigma > 0) || !std::isfinite(sigma)) {
    bad(fmt::format("lognormal needs a finite mu and a positive sigma, got mu {} sigma {}", mu,
                    sigma));
  }
  if (lo < 0) bad(fmt::format("lognormal truncation must be >= 0, got {}", lo));
  check_bounds("lognormal", lo, hi);
  const double zl = lo == 0 ? -inf : (std::log(lo) - mu) / sigma;
  const double zh = hi == inf ? inf : (std::log(hi) - mu) / sigma;
  const double p_lo = cdf(zl), p_hi = cdf(zh);
  if (!(p_hi > p_lo)) bad(fmt::format("lognormal truncation [{}, {}] has no probability", lo, hi));
  return Distribution(LogNormal{mu, sigma, lo, hi, p_lo, p_hi});
}

Distribution Distribution::lognormal_from_moments(double mean, double sd, double lo, double hi) {
  if (!(mean > 0) || !(sd > 0)) {
    bad(fmt::format("lognormal needs a positive mean and sd, got mean {} sd {}", mean, sd));
  }
  const double s2 = std::log1p((sd * sd) / (mean * mean));
  return lognormal(std::log(mean) - 0.5 * s2, std::sqrt(s2), lo, hi);
}

Distribution Distribution::triangular(double lo, double mode, double hi) {
  if (!(lo <= mode && mode <= hi && lo < hi) || !std::isfinite(lo) || !std::isfinite(hi)) {
    bad(fmt::format("triangular needs lo <= mode <= hi and lo < hi, got ({}, {}, {})", lo, mode,
                    hi));
  }
  return Distribution(Triangular{lo, mode, hi});
}

Distribution Distribution::weibull(double shape, double scale) {
  if (!(shape > 0) || !(scale > 0) || !std::isfinite(shape) || !std::isfinite(scale)) {
    bad(fmt::format("weibull needs a positive shape and scale, got shape {} scale {}", shape,
                    scale));
  }
  return Distribution(Weibull{shape, scale});
}

Distribution Distribution::empirical(std::vector<double> values, std::vector<double> weights) {
  if (values.empty() || values.size() != weights.size()) {
    bad(fmt::format("empirical needs as many weights as values, got {} values and {} weights",
                    values.size(), weights.size()));
  }
  std::vector<double> cumulative(weights.size());
  double total = 0;
  for (std::size_t i = 0; i < weights.size(); ++i) {
    if (!(weights[i] >= 0) || !std::isfinite(weights[i])) {
      bad(fmt::format("empirical weight {} is not a finite non-negative number", weights[i]));
    }
    total += weights[i];
    cumulative[i] = total;
  }
  if (!(total > 0)) bad("empirical weights sum to zero");
  for (double& c : cumulative) c /= total;
  cumulative.back() = 1.0;
  return Distribution(Empirical{std::move(values), std::move(cumulative)});
}

Distribution Distribution::bernoulli(double p) {
  if (!(p >= 0 && p <= 1)) bad(fmt::format("bernoulli probability must lie in [0, 1], got {}", p));
  return Distribution(Bernoulli{p});
}

Distribution Distribution::scaled(double k) const {
  if (!(k > 0) || !std::isfinite(k)) bad(fmt::format("a scale factor must be positive, got {}", k));
  return std::visit(
      Overload{
          [&](const Constant& d) { return constant(d.v * k); },
          [&](const Uniform& d) { return uniform(d.lo * k, d.hi * k); },
          [&](const Exponential& d) { return exponential(d.mean * k); },
          [&](const Normal& d) { return normal(d.mean * k, d.sd * k, d.lo * k, d.hi * k); },
          [&](const LogNormal& d) {
            return lognormal(d.mu + std::log(k), d.sigma, d.lo * k, d.hi * k);
          },
          [&](const Triangular& d) { return triangular(d.lo * k, d.mode * k, d.hi * k); },
          [&](const Weibull& d) { return weibull(d.shape, d.scale * k); },
          [&](const Empirical& d) {
            std::vector<double> v = d.values, w(d.cumulative.size());
            for (double& x : v) x *= k;
            double prev = 0;
            for (std::size_t i = 0; i < w.size(); ++i) {
              w[i] = d.cumulative[i] - prev;
              prev = d.cumulative[i];
            }
            return empirical(std::move(v), std::move(w));
          },
          [&](const Bernoulli&) -> Distribution {
            bad("a Bernoulli distribution cannot be scaled");
          },
      },
      kind_);
}

double Distribution::sample(RandomStream& rng) const {
  return std::visit(
      Overload{
          [&](const Constant& d) {
            (void)rng.uniform01();  // keep the stream in step with other kinds
            return d.v;
          },
          [&](const Uniform& d) { return d.lo + (d.hi - d.lo) * rng.uniform01(); },
          [&](const Exponential& d) { return -d.mean * std::log1p(-rng.uniform01()); },
          [&](const Normal& d) {
            const double p = d.p_lo + (d.p_hi - d.p_lo) * rng.uniform_open01();
            return std::clamp(d.mean + d.sd * Quantiles::normal(p), d.lo, d.hi);
          },
          [&](const LogNormal& d) {
            const double p = d.p_lo + (d.p_hi - d.p_lo) * rng.uniform_open01();
            return std::clamp(std::exp(d.mu + d.sigma * Quantiles::normal(p)), d.lo, d.hi);
          },
          [&](const Triangular& d) {
            const double u = rng.uniform01();
            const double w = d.hi - d.lo, f = (d.mode - d.lo) / w;
            return u < f ? d.lo + std::sqrt(u * w * (d.mode - d.lo))
                         : d.hi - std::sqrt((1 - u) * w * (d.hi - d.mode));
          },
          [&](const Weibull& d) {
            return d.scale * std::pow(-std::log1p(-rng.uniform01()), 1.0 / d.shape);
          },
          [&](const Empirical& d) {
            const double u = rng.uniform01();
            return d.values[first_above(d.cumulative, u)];
          },
          [&](const Bernoulli& d) { return rng.uniform01() < d.p ? 1.0 : 0.0; },
      },
      kind_);
}

double Distribution::mean() const {
  return std::visit(Overload{
                        [](const Constant& d) { return d.v; },
                        [](const Uniform& d) { return 0.5 * (d.lo + d.hi); },
                        [](const Exponential& d) { return d.mean; },
                        [](const Normal& d) {
                          const double a = (d.lo - d.mean) / d.sd, b = (d.hi - d.mean) / d.sd;
                          return d.mean + d.sd * (phi(a) - phi(b)) / (d.p_hi - d.p_lo);
                        },
                        [](const LogNormal& d) {
                          const double a = d.lo == 0 ? -inf : (std::log(d.lo) - d.mu) / d.sigma;
                          const double b = d.hi == inf ? inf : (std::log(d.hi) - d.mu) / d.sigma;
                          return std::exp(d.mu + 0.5 * d.sigma * d.sigma) *
                                 (cdf(b - d.sigma) - cdf(a - d.sigma)) / (d.p_hi - d.p_lo);
                        },
                        [](const Triangular& d) { return (d.lo + d.mode + d.hi) / 3.0; },
                        [](const Weibull& d) { return d.scale * std::tgamma(1.0 + 1.0 / d.shape); },
                        [](const Empirical& d) {
                          double m = 0, prev = 0;
                          for (std::size_t i = 0; i < d.values.size(); ++i) {
                            m += d.values[i] * (d.cumulative[i] - prev);
                            prev = d.cumulative[i];
                          }
                          return m;
                        },
                        [](const Bernoulli& d) { return d.p; },
                    },
                    kind_);
}

double Distribution::variance() const {
  return std::visit(Overload{
                        [](const Constant&) { return 0.0; },
                        [](const Uniform& d) { return (d.hi - d.lo) * (d.hi - d.lo) / 12.0; },
                        [](const Exponential& d) { return d.mean * d.mean; },
                        [](const Normal& d) {
                          const double a = (d.lo - d.mean) / d.sd, b = (d.hi - d.mean) / d.sd;
                          const double z = d.p_hi - d.p_lo, r = (phi(a) - phi(b)) / z;
                          return d.sd * d.sd * (1.0 + (z_phi(a) - z_phi(b)) / z - r * r);
                        },
                        [this](const LogNormal& d) {
                          const double a = d.lo == 0 ? -inf : (std::log(d.lo) - d.mu) / d.sigma;
                          const double b = d.hi == inf ? inf : (std::log(d.hi) - d.mu) / d.sigma;
                          const double m2 = std::exp(2 * d.mu + 2 * d.sigma * d.sigma) *
                                            (cdf(b - 2 * d.sigma) - cdf(a - 2 * d.sigma)) /
                                            (d.p_hi - d.p_lo);
                          const double m = mean();
                          return m2 - m * m;
                        },
                        [](const Triangular& d) {
                          const double a = d.lo, b = d.hi, c = d.mode;
                          return (a * a + b * b + c * c - a * b - a * c - b * c) / 18.0;
                        },
                        [](const Weibull& d) {
                          const double g1 = std::tgamma(1.0 + 1.0 / d.shape);
                          return d.scale * d.scale * (std::tgamma(1.0 + 2.0 / d.shape) - g1 * g1);
                        },
                        [this](const Empirical& d) {
                          double m2 = 0, prev = 0;
                          for (std::size_t i = 0; i < d.values.size(); ++i) {
                            m2 += d.values[i] * d.values[i] * (d.cumulative[i] - prev);
                            prev = d.cumulative[i];
                          }
                          const double m = mean();
                          return m2 - m * m;
                        },
                        [](const Bernoulli& d) { return d.p * (1 - d.p); },
                    },
                    kind_);
}

double Distribution::min() const {
  return std::visit(
      Overload{
          [](const Constant& d) { return d.v; },
          [](const Uniform& d) { return d.lo; },
          [](const Exponential&) { return 0.0; },
          [](const Normal& d) { return d.lo; },
          [](const LogNormal& d) { return d.lo; },
          [](const Triangular& d) { return d.lo; },
          [](const Weibull&) { return 0.0; },
          [](const Empirical& d) { return *std::min_element(d.values.begin(), d.values.end()); },
          [](const Bernoulli&) { return 0.0; },
      },
      kind_);
}

double Distribution::max() const {
  return std::visit(
      Overload{
          [](const Constant& d) { return d.v; },
          [](const Uniform& d) { return d.hi; },
          [](const Exponential&) { return inf; },
          [](const Normal& d) { return d.hi; },
          [](const LogNormal& d) { return d.hi; },
          [](const Triangular& d) { return d.hi; },
          [](const Weibull&) { return inf; },
          [](const Empirical& d) { return *std::max_element(d.values.begin(), d.values.end()); },
          [](const Bernoulli&) { return 1.0; },
      },
      kind_);
}

std::string Distribution::describe() const {
  auto bounds = [](double lo, double hi) {
    return (std::isinf(lo) || lo == 0) && std::isinf(hi) ? std::string()
                                                         : fmt::format(" on [{}, {}]", lo, hi);
  };
  return std::visit(
      Overload{
          [](const Constant& d) { return fmt::format("constant({})", d.v); },
          [](const Uniform& d) { return fmt::format("uniform({}, {})", d.lo, d.hi); },
          [](const Exponential& d) { return fmt::format("exponential(mean {})", d.mean); },
          [&](const Normal& d) {
            return fmt::format("normal({}, {}){}", d.mean, d.sd, bounds(d.lo, d.hi));
          },
          [&](const LogNormal& d) {
            return fmt::format("lognormal(mu {}, sigma {}){}", d.mu, d.sigma, bounds(d.lo, d.hi));
          },
          [](const Triangular& d) {
            return fmt::format("triangular({}, {}, {})", d.lo, d.mode, d.hi);
          },
          [](const Weibull& d) {
            return fmt::format("weibull(shape {}, scale {})", d.shape, d.scale);
          },
          [](const Empirical& d) { return fmt::format("empirical({} values)", d.values.size()); },
          [](const Bernoulli& d) { return fmt::format("bernoulli({})", d.p); },
      },
      kind_);
}

}  // namespace cropline::engine
