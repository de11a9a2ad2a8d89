#pragma once

#include <cstdint>
#include <memory>

#include "models/calibration/ParameterGroups.hpp"

namespace cropline::models {

class CalibrationSet;

// How every component of a line is run.
struct RunOptions {
  // Every crop cell succeeds at every attempt and no machine breaks down, so that a line can
  // be checked against its analytic cycle (see scheduling/). Random process times and
  // arrivals stay as they are.
  bool deterministic = false;
  // The replication's calibrated parameters are posterior draw number `parameter_draw` (the
  // same draw in every replication and every point that names it), of the groups in
  // `uncertain_groups` only; the others keep their estimates.
  bool parameter_uncertainty = false;
  std::uint64_t parameter_draw = 0;
  ParameterGroups uncertain_groups = ParameterGroups::all();
  // Fitted from the user's own trials where the scenario names them; the papers' when null.
  std::shared_ptr<const CalibrationSet> calibrations;
};

}  // namespace cropline::models
