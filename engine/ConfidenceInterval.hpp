#pragma once

#include <cstddef>
#include <span>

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

  double lower() const { return mean - half_width; }
  double upper() const { return mean + half_width; }
  bool contains(double x) const { return lower() <= x && x <= upper(); }

  static ConfidenceInterval student_t(std::span<const double> values, double level = 0.95);
  // t quantile t(level, dof) for a two-sided interval, e.g. 2.262 for (0.95, 9).
  static double t_quantile(double level, std::size_t dof);
};

}  // namespace cropline::engine
