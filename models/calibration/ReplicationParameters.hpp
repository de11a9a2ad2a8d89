#pragma once

#include <optional>

#include "engine/Simulation.hpp"
#include "models/calibration/BroccoliCalibration.hpp"
#include "models/calibration/KaleCalibration.hpp"
#include "models/calibration/ParameterGroups.hpp"
#include "models/calibration/SeedlingCalibration.hpp"
#include "models/line/RunOptions.hpp"

namespace cropline::models {

// The calibrated parameters of one replication, drawn at most once per crop and shared by
// every cell of that crop: the fits themselves, or under parameter uncertainty posterior draw
// number d, on the stream `parameters/<crop>` of (seed, d), so that every replication and
// every point of a sweep that uses draw d has the same parameters (common random numbers).
class ReplicationParameters {
 public:
  ReplicationParameters(engine::Simulation& sim, const RunOptions& options)
      : seed_(sim.seed()),
        uncertain_(options.parameter_uncertainty),
        draw_(options.parameter_draw),
        groups_(options.uncertain_groups),
        calibrations_(options.calibrations) {}

  const KaleCalibration& kale();
  const SeedlingCalibration& seedling();
  // The broccoli calibration and the probability that a picked head is damaged (none of the
  // paper's 100 was: 0, or a Beta(1/2, 100 + 1/2) draw).
  const BroccoliCalibration& broccoli();
  double broccoli_damage();

  // The parameter groups of the crops asked for so far: those the line's forecast rests on.
  ParameterGroups used() const { return used_; }

 private:
  engine::RandomStream stream(const char* crop) const;
  void draw_broccoli();
  // The fits this replication starts from: the scenario's, or the papers'.
  const KaleCalibration& base_kale() const;
  const SeedlingCalibration& base_seedling() const;
  const BroccoliCalibration& base_broccoli() const;

  std::uint64_t seed_;
  bool uncertain_;
  std::uint64_t draw_;
  ParameterGroups groups_;
  ParameterGroups used_;
  std::shared_ptr<const CalibrationSet> calibrations_;
  std::optional<KaleCalibration> kale_;
  std::optional<SeedlingCalibration> seedling_;
  std::optional<BroccoliCalibration> broccoli_;
  double damage_ = 0;
};

}  // namespace cropline::models
