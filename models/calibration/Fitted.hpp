#pragma once

namespace cropline::models {

// A calibration fitted from the papers' tables once per process and shared from then on: the
// fit depends on nothing but the compiled-in data. A replication's own parameters (drawn under
// parameter uncertainty) come from ReplicationParameters.
template <class Calibration>
const Calibration& fitted() {
  static const Calibration c = Calibration::fit();
  return c;
}

}  // namespace cropline::models
