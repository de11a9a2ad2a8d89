#pragma once

#include <array>
#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include "engine/Distribution.hpp"
#include "engine/Quantity.hpp"
#include "engine/QuantityDistribution.hpp"
#include "engine/RandomStream.hpp"
#include "models/calibration/KaleCalibration.hpp"

namespace cropline::models {

// Hydroponic Chinese kale in a cultivation pipeline: holes of 50 mm every 100 mm, no planting
// cups, so each stalk sits anywhere in its hole (positions P1..P8, equally likely) at an
// inclination whose class distribution the scenario sets (mature greenhouse kale leans mostly
// above 60 deg). Stalk diameter at the grabbable area and mass follow Table 1 (normal,
// truncated at the published minimum and maximum). A stalk outside the fingers' design range
// (radius 3.60..8.30 mm) is not grasped; otherwise the calibrated logistic model decides.
class KaleCrop {
 public:
  struct Plant {
    std::size_t position;     // 0..7 for P1..P8
    std::size_t inclination;  // 0..3 for 30-45, 45-60, 60-75, 75-90 deg
    double stalk_diameter_mm;
    double mass_g;
  };
  // 0 success, else 1 + index into KaleCalibration::kFailureKinds.
  using Outcome = std::size_t;

  static constexpr double kDesignRadiusMinMm = 3.60, kDesignRadiusMaxMm = 8.30;
  static constexpr double kHolePitchM = 0.100, kHoleDiameterM = 0.050;

  struct Spec {
    std::array<double, 4> inclination_weights = {0.25, 0.25, 0.25, 0.25};
    engine::LengthDistribution stalk_diameter =
        engine::LengthDistribution::in_units(engine::Distribution::constant(11.06), 1000);
    engine::MassDistribution mass =
        engine::MassDistribution::in_units(engine::Distribution::constant(65.7), 1000);
    engine::AngularSpeed finger_speed = engine::units::deg_per_s(40);
    bool allow_extrapolation = false;
  };

  // The Table 1 trait distributions.
  static engine::LengthDistribution table1_diameter();
  static engine::MassDistribution table1_mass();
  static Spec mature_greenhouse();

  // Whether a finger speed lies within the measured levels (KaleCalibration::kSpeedLevels).
  static bool measured(engine::AngularSpeed speed);
  // What the crop model cannot take, by scenario key; empty when it can.
  static std::vector<std::pair<std::string, std::string>> problems(const Spec& spec);

  KaleCrop(Spec spec, KaleCalibration calibration);

  Plant draw(engine::RandomStream& rng) const;
  // With `failure_factor` the failure probabilities are scaled (together at most 1): a retry's.
  Outcome grab(const Plant& p, engine::RandomStream& rng, double failure_factor = 1.0) const;
  double success_probability(const Plant& p) const;
  const Spec& spec() const { return spec_; }

 private:
  Spec spec_;
  KaleCalibration calibration_;
  engine::Distribution inclination_;
  engine::Distribution diameter_mm_, mass_g_;
  double finger_speed_;  // deg/s
  // The failure kinds' probabilities at this finger speed for each position and inclination
  // (KaleCalibration::failures), worked out once instead of at every grab.
  std::array<std::array<double, 3>, KaleCalibration::kPositions * KaleCalibration::kInclinations>
      failures_{};
};

}  // namespace cropline::models
