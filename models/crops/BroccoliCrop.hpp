#pragma once

#include <array>
#include <optional>
#include <string>

#include "engine/Distribution.hpp"
#include "engine/QuantityDistribution.hpp"
#include "engine/RandomStream.hpp"
#include "models/calibration/BroccoliCalibration.hpp"

namespace cropline::models {

// Broccoli on a ridge, a plant every 400 mm, flower-ball diameter drawn from the scenario's
// distribution (by default uniform over the paper's 135..185 mm). A ball wider than the
// manipulator's 210 mm opening is refused; otherwise the pick succeeds with its diameter
// group's rate, and fails either by leaving the plant at 12 cm or less (cut too low) or
// otherwise (not picked), as BroccoliCalibration splits them. No head was
// damaged in the paper's 100 (100 % lossless): damage has probability 0, or a draw from
// Beta(1/2, 100 + 1/2) under parameter uncertainty.
class BroccoliCrop {
 public:
  enum Outcome : std::size_t { picked = 0, not_picked = 1, cut_too_low = 2, refused_too_wide = 3 };
  // The failures' names, in the order of the outcomes after `picked`.
  static constexpr std::array<const char*, 3> kFailureKinds = {"not_picked", "cut_too_low",
                                                               "refused_too_wide"};
  static constexpr double kPlantSpacingM = 0.400;
  static constexpr double kLosslessTrials = 100;

  struct Plant {
    double diameter_mm;
  };
  struct Pick {
    Outcome outcome;
    bool damaged;
  };

  // `field_failure_factor` scales the laboratory's failure probabilities (together at most 1):
  // the step from Table 3's leafless heads to the field.
  BroccoliCrop(engine::Distribution diameter_mm, BroccoliCalibration calibration,
               double damage_probability = 0.0, double field_failure_factor = 1.0);

  // The paper's balls, 135..185 mm, in mm.
  static engine::LengthDistribution paper_diameters() {
    return engine::LengthDistribution::in_units(engine::Distribution::uniform(135, 185), 1000);
  }
  // Why balls of this distribution (mm) cannot be picked with the calibration, or nullopt.
  static std::optional<std::string> diameter_problem(const engine::Distribution& diameter_mm,
                                                     const BroccoliCalibration& calibration);

  Plant draw(engine::RandomStream& rng) const { return {diameter_.sample(rng)}; }
  Pick pick(const Plant& p, engine::RandomStream& rng) const;

 private:
  engine::Distribution diameter_;
  BroccoliCalibration calibration_;
  double damage_;
  double field_;
};

}  // namespace cropline::models
