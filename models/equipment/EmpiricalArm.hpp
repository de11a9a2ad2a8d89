#pragma once

#include <string>

#include "models/equipment/ArmModel.hpp"

namespace cropline::models {

// A move time fitted to measurements as t(v) = a + b / v at the programmed arm speed v,
// whatever the geometry (the time of one named segment of a cycle, as the broccoli paper's
// reach and release times). The fit is valid on [v_min, v_max]; outside it the arm refuses to
// answer unless extrapolation was allowed, and says so in describe().
class EmpiricalArm final : public ArmModel {
 public:
  EmpiricalArm(double a, double b, double speed, double v_min, double v_max,
               bool allow_extrapolation = false);

  double time_at(double speed) const { return a_ + b_ / speed; }
  double move_time(const Eigen::Vector3d& from, const Eigen::Vector3d& to) const override;
  bool extrapolated() const { return speed_ < v_min_ || speed_ > v_max_; }
  std::string describe() const override;

 private:
  double a_, b_, speed_, v_min_, v_max_;
};

}  // namespace cropline::models
