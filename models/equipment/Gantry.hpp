#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "models/equipment/AxisLimits.hpp"

namespace cropline::models {

// A Cartesian gantry: one axis per coordinate (X, Y, and Z when given). Axes move together by
// default, so a move takes as long as its slowest axis; in sequence, the axis times add up.
class Gantry {
 public:
  enum class Coordination { simultaneous, sequential };

  Gantry(std::string name, std::vector<AxisLimits> axes,
         Coordination coordination = Coordination::simultaneous);

  // Move time in seconds between two points (metres), one coordinate per axis.
  double move_time(const Eigen::VectorXd& from, const Eigen::VectorXd& to) const;
  // Time of each axis for the same move.
  std::vector<double> axis_times(const Eigen::VectorXd& from, const Eigen::VectorXd& to) const;

  const std::string& name() const { return name_; }
  std::size_t axis_count() const { return axes_.size(); }
  const AxisLimits& axis(std::size_t i) const { return axes_.at(i); }

 private:
  std::string name_;
  std::vector<AxisLimits> axes_;
  Coordination coordination_;
};

}  // namespace cropline::models
