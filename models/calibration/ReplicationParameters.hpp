#pragma once

#include <optional>

#include "engine/Simulation.hpp"
#include "models/calibration/BroccoliCalibration.hpp"
#include "models/calibration/KaleCalibration.hpp"
#include "models/calibration/SeedlingCalibration.hpp"

namespace cropline::models {

// The calibrated parameters of one replication, drawn at most once per crop and shared by
// every cell of that crop: the fits themselves, or under parameter uncertainty draws from
// their posteriors, each on the replication's stream `parameters/<crop>`, so that replication
// r of every point of a sweep draws the same parameters (common random numbers).
class ReplicationParameters {
 public:
  ReplicationParameters(engine::Simulation& sim, bool uncertain)
      : sim_(sim), uncertain_(uncertain) {}

  const KaleCalibration& kale();
  const SeedlingCalibration& seedling();
  // The broccoli calibration and the probability that a picked head is damaged (none of the
  // paper's 100 was: 0, or a Beta(1/2, 100 + 1/2) draw).
  const BroccoliCalibration& broccoli();
  double broccoli_damage();

 private:
  void draw_broccoli();

  engine::Simulation& sim_;
  bool uncertain_;
  std::optional<KaleCalibration> kale_;
  std::optional<SeedlingCalibration> seedling_;
  std::optional<BroccoliCalibration> broccoli_;
  double damage_ = 0;
};

}  // namespace cropline::models
