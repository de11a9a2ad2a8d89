#pragma once

#include "engine/RandomStream.hpp"
#include "engine/Simulation.hpp"

namespace cropline::models {

// A calibration fitted from the papers' tables once per process and shared from then on: the
// fit depends on nothing but the compiled-in data.
template <class Calibration>
const Calibration& fitted() {
  static const Calibration c = Calibration::fit();
  return c;
}

// One replication's calibration: the fit, or with parameter uncertainty a draw from its
// posterior on the replication's own stream `parameters/<crop>`, so that every replication of
// every point draws the same parameters (common random numbers).
template <class Calibration>
Calibration calibration_for(engine::Simulation& sim, bool uncertain, const char* crop) {
  if (!uncertain) return fitted<Calibration>();
  engine::RandomStream rng(sim.seed(), sim.replication(), std::string("parameters/") + crop);
  return fitted<Calibration>().draw(rng);
}

}  // namespace cropline::models
