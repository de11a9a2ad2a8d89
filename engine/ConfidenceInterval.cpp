#include "engine/ConfidenceInterval.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

#include <fmt/format.h>

#include "engine/Quantiles.hpp"
#include "engine/Tally.hpp"

namespace cropline::engine {

std::string ConfidenceInterval::text() const {
  if (!std::isfinite(half_width)) return fmt::format("{:.6g}", mean);
  if (clipped()) return fmt::format("{:.6g} [{:.3g}, {:.3g}]", mean, lower(), upper());
  return fmt::format("{:.6g} +- {:.3g}", mean, half_width);
}

double ConfidenceInterval::t_quantile(double level, std::size_t dof) {
  if (!(level > 0 && level < 1)) {
    throw std::invalid_argument(fmt::format("confidence level must lie in (0, 1), got {}", level));
  }
  if (dof == 0) throw std::invalid_argument("a t quantile needs at least one degree of freedom");
  return Quantiles::student_t(static_cast<double>(dof), 0.5 + level / 2.0);
}

ConfidenceInterval ConfidenceInterval::student_t(std::span<const double> values, double level) {
  Tally tally;
  for (const double v : values) tally.add(v);
  ConfidenceInterval ci;
  ci.n = values.size();
  ci.level = level;
  ci.mean = tally.mean();
  if (ci.n < 2) {
    ci.stddev = ci.half_width = std::numeric_limits<double>::quiet_NaN();
    return ci;
  }
  ci.stddev = tally.stddev();
  ci.half_width = t_quantile(level, ci.n - 1) * ci.stddev / std::sqrt(static_cast<double>(ci.n));
  return ci;
}

}  // namespace cropline::engine
