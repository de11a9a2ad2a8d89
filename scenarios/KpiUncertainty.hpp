#pragma once

#include <string>
#include <utility>
#include <vector>

namespace cropline::scenarios {

// What the calibration data leave unknown about one KPI (see engine::InputUncertainty): the
// 95 % uncertainty interval of its long-run value, the share of one run's variance that comes
// from the parameters, and each parameter group's part.
struct KpiUncertainty {
  struct Group {
    std::string name;  // a models::ParameterGroup's name, "kale.position"
    // Its share of the parameter variance: its variance drawn alone (the other groups at their
    // estimates) over the sum of every group's.
    double share = 0;
    // The uncertainty interval's half-width were its experiment repeated (twice the trials):
    // its posterior variance halves, so the parameter variance loses half of its share.
    double half_width_if_repeated = 0;
  };
  double low = 0, high = 0;
  double parameter_share = 0;
  // Approximate standard errors of the interval's ends (engine::InputUncertainty).
  double low_se = 0, high_se = 0;
  std::vector<Group> groups;  // in ParameterGroup order

  double half_width() const { return (high - low) / 2; }
  // Fills `groups` from each group's variance of the long-run KPI drawn alone.
  void attribute(const std::vector<std::pair<std::string, double>>& group_variances);
};

}  // namespace cropline::scenarios
