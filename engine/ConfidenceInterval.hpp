#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <span>
#include <string>

namespace cropline::engine {

// The mean of independent replications with its Student t confidence interval:
// mean +- t(level, n - 1) * s / sqrt(n). With fewer than two values the half-width is NaN:
// one replication says nothing about its own spread.
struct ConfidenceInterval {
  double mean = 0;
  double half_width = 0;
  double stddev = 0;
  std::size_t n = 0;
  double level = 0.95;
  // What the quantity can be: the interval's ends are clipped to it (a proportion's interval
  // stays inside [0, 1]).
  double lowest = -std::numeric_limits<double>::infinity();
  double highest = std::numeric_limits<double>::infinity();

  double lower() const { return std::max(mean - half_width, lowest); }
  double upper() const { return std::min(mean + half_width, highest); }
  // Whether a bound cuts the interval (by more than rounding).
  bool clipped() const {
    const double eps = 1e-9 * std::max(1.0, std::abs(mean));
    return mean - half_width < lowest - eps || mean + half_width > highest + eps;
  }
  ConfidenceInterval within(double low, double high) const {
    ConfidenceInterval c = *this;
    c.lowest = low;
    c.highest = high;
    return c;
  }
  bool contains(double x) const { return lower() <= x && x <= upper(); }
  // "mean +- half-width" (6 and 3 significant digits), "mean [low, high]" where a bound cuts
  // the interval, the mean alone without one: a level as `compare` and `select` print it.
  std::string text() const;

  static ConfidenceInterval student_t(std::span<const double> values, double level = 0.95);
  // t quantile t(level, dof) for a two-sided interval, e.g. 2.262 for (0.95, 9).
  static double t_quantile(double level, std::size_t dof);
  // The level of each of m intervals read together, so that all m hold at 95 % (Bonferroni):
  // 1 - 0.05 / m, and 0.95 to the bit for one (and none).
  static double bonferroni_level(std::size_t comparisons) {
    return 1 - 0.05 / static_cast<double>(std::max<std::size_t>(comparisons, 1));
  }
};

}  // namespace cropline::engine
