#include "engine/InputUncertainty.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "engine/Quantiles.hpp"

namespace cropline::engine {
namespace {

// The sample quantile of sorted values, linear between order statistics (Hyndman and Fan's
// type 7, R's default).
double quantile(const std::vector<double>& sorted, double p) {
  const double h = (static_cast<double>(sorted.size()) - 1) * p;
  const auto lo = static_cast<std::size_t>(std::floor(h));
  const std::size_t hi = std::min(lo + 1, sorted.size() - 1);
  return sorted[lo] + (h - static_cast<double>(lo)) * (sorted[hi] - sorted[lo]);
}

}  // namespace

std::vector<std::vector<double>> InputUncertainty::by_draw(const ByRun& runs, std::uint64_t draws) {
  std::vector<std::vector<double>> out(std::max<std::uint64_t>(draws, 1));
  for (const auto& [r, v] : runs) out[r % out.size()].push_back(v);
  return out;
}

ConfidenceInterval InputUncertainty::mean_interval(const ByRun& runs, std::uint64_t draws,
                                                   double level) {
  if (draws > 1) {
    return of(runs, draws, -std::numeric_limits<double>::infinity(),
              std::numeric_limits<double>::infinity(), level)
        .mean;
  }
  std::vector<double> v;
  for (const auto& rv : runs) v.push_back(rv.second);
  return ConfidenceInterval::student_t(v, level);
}

InputUncertainty InputUncertainty::of(const std::vector<std::vector<double>>& by_draw,
                                      double lowest, double highest, double level) {
  InputUncertainty u;
  std::vector<double> means;
  double within_ss = 0, within_df = 0, inverse_n = 0;
  for (const std::vector<double>& ys : by_draw) {
    if (ys.empty()) continue;
    double m = 0;
    for (double y : ys) m += y;
    m /= static_cast<double>(ys.size());
    for (double y : ys) within_ss += (y - m) * (y - m);
    within_df += static_cast<double>(ys.size()) - 1;
    inverse_n += 1.0 / static_cast<double>(ys.size());
    means.push_back(m);
    u.runs += ys.size();
  }
  u.draws = means.size();
  u.mean = ConfidenceInterval::student_t(means, level);
  if (u.draws == 0) return u;
  inverse_n /= static_cast<double>(u.draws);
  u.noise_variance = within_df > 0 ? within_ss / within_df : 0.0;
  const double s2m = u.mean.stddev * u.mean.stddev;
  const bool spread = u.draws >= 2 && std::isfinite(s2m) && s2m > 0;
  u.parameter_variance = spread ? std::max(0.0, s2m - u.noise_variance * inverse_n) : 0.0;
  const double shrink = spread ? std::sqrt(u.parameter_variance / s2m) : 0.0;
  std::vector<double> sorted = means;
  std::sort(sorted.begin(), sorted.end());
  const double g = u.mean.mean;
  // Each tail; 0.025 as written for 95 %, which (1 - 0.95) / 2 misses in its last bits.
  const double p = level == 0.95 ? 0.025 : (1 - level) / 2;
  u.low = std::clamp(g + shrink * (quantile(sorted, p) - g), lowest, highest);
  u.high = std::clamp(g + shrink * (quantile(sorted, 1 - p) - g), lowest, highest);
  if (u.parameter_variance > 0) {
    const double z = Quantiles::normal(1 - p);
    const double density = Quantiles::normal_pdf(z) / std::sqrt(u.parameter_variance);
    u.low_se = u.high_se = std::sqrt(p * (1 - p) / static_cast<double>(u.draws)) / density;
  }
  return u;
}

}  // namespace cropline::engine
