#include "scenarios/KpiUncertainty.hpp"

#include <cmath>

namespace cropline::scenarios {

void KpiUncertainty::attribute(const std::vector<std::pair<std::string, double>>& group_variances) {
  // First-order shares: each group's variance alone over their sum (interactions between
  // groups are not apportioned). Repeating a group's experiment doubles its trials, which
  // halves its posterior variance (Beta, Dirichlet and normal posteriors alike, to first
  // order), so the long-run KPI's variance, whose spread the interval is, loses half of that
  // group's share.
  double sum = 0;
  for (const auto& [name, v] : group_variances) sum += v;
  groups.clear();
  for (const auto& [name, v] : group_variances) {
    const double share = sum > 0 ? v / sum : 0.0;
    const double kept = 1 - share / 2;
    groups.push_back({name, share, half_width() * std::sqrt(kept)});
  }
}

}  // namespace cropline::scenarios
