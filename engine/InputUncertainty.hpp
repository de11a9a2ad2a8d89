#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>
#include <utility>
#include <vector>

#include "engine/ConfidenceInterval.hpp"

namespace cropline::engine {

// A KPI's two uncertainties from a nested design (Zouaoui and Wilson 2003; the random-effects
// decomposition of Ankenman and Nelson 2012): B outer draws of the input parameters from their
// posterior, n inner replications at each. With Y_bi the KPI of replication i at draw b, its
// draw mean M_b = mu(theta_b) + noise_b, and the one-way random-effects model
//   Var(M_b) = sigma2_P + sigma2_W * mean(1 / n_b),
// the within-draw variance sigma2_W is the pooled variance about the draw means and
// sigma2_P = max(0, s2_M - sigma2_W * mean(1 / n_b)) is the spread of the long-run KPI
// mu(theta) over the posterior, the simulation's own noise removed.
//
// - `mean`: the grand mean with its Monte Carlo 95 % interval (or at the level asked for), Student
// t over the B draw means
//   (it shrinks as draws are added).
// - `low`, `high`: the 95 % uncertainty interval of the long-run KPI given the calibration data,
//   the 2.5 % and 97.5 % quantiles of the draw means with their deviations from the grand mean
//   shrunk by sqrt(sigma2_P / s2_M), so that the inner noise is taken out of their spread and
//   the posterior's skew is kept (it converges to the posterior's spread, not to zero).
// - the shares of one run's variance, sigma2_P + sigma2_W, from parameters and from noise.
// Bounds clip the interval (a proportion stays in [0, 1]).
struct InputUncertainty {
  ConfidenceInterval mean;
  std::size_t draws = 0;
  std::size_t runs = 0;
  double parameter_variance = 0;  // sigma2_P: of the long-run KPI over the posterior
  double noise_variance = 0;      // sigma2_W: of one run about its draw's long-run KPI
  double low = 0, high = 0;
  // Approximate standard errors of the interval's ends: the sample quantile's
  // sqrt(p (1 - p) / B) / f(q), with f the normal density of the shrunk draw means.
  double low_se = 0, high_se = 0;

  double parameter_share() const {
    const double total = parameter_variance + noise_variance;
    return total > 0 ? parameter_variance / total : 0.0;
  }
  double half_width() const { return (high - low) / 2; }

  // One quantity's values by run, as (run, value): run r is at draw r mod draws.
  using ByRun = std::vector<std::pair<std::uint64_t, double>>;
  static std::vector<std::vector<double>> by_draw(const ByRun& runs, std::uint64_t draws);
  // The mean's Monte Carlo interval: Student t over the runs (draws <= 1, no nested design)
  // or over the draw means.
  static ConfidenceInterval mean_interval(const ByRun& runs, std::uint64_t draws,
                                          double level = 0.95);
  static InputUncertainty of(const ByRun& runs, std::uint64_t draws,
                             double lowest = -std::numeric_limits<double>::infinity(),
                             double highest = std::numeric_limits<double>::infinity(),
                             double level = 0.95) {
    return of(by_draw(runs, draws), lowest, highest, level);
  }

  // `by_draw[b]` holds the inner replications of draw b; a draw with none is left out. Both
  // intervals are at `level` (a family of comparisons asks for more than 95 % of each).
  static InputUncertainty of(const std::vector<std::vector<double>>& by_draw,
                             double lowest = -std::numeric_limits<double>::infinity(),
                             double highest = std::numeric_limits<double>::infinity(),
                             double level = 0.95);
};

}  // namespace cropline::engine
