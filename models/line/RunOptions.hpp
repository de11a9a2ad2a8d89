#pragma once

namespace cropline::models {

// How every component of a line is run.
struct RunOptions {
  // Every crop cell succeeds at every attempt and no machine breaks down, so that a line can
  // be checked against its analytic cycle (see scheduling/). Random process times and
  // arrivals stay as they are.
  bool deterministic = false;
  // Each replication draws the calibrated parameters from their posterior.
  bool parameter_uncertainty = false;
};

}  // namespace cropline::models
