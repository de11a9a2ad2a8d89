#pragma once

#include <array>
#include <cstddef>
#include <string>

#include "engine/Distribution.hpp"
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
    engine::Distribution stalk_diameter_mm = engine::Distribution::constant(11.06);
    engine::Distribution mass_g = engine::Distribution::constant(65.7);
    double finger_speed_deg_s = 40;
    bool allow_extrapolation = false;
  };

  // The Table 1 trait distributions.
  static engine::Distribution table1_diameter();
  static engine::Distribution table1_mass();
  static Spec mature_greenhouse();

  KaleCrop(Spec spec, KaleCalibration calibration);

  Plant draw(engine::RandomStream& rng) const;
  Outcome grab(const Plant& p, engine::RandomStream& rng) const;
  double success_probability(const Plant& p) const;
  const Spec& spec() const { return spec_; }

 private:
  Spec spec_;
  KaleCalibration calibration_;
  engine::Distribution inclination_;
};

}  // namespace cropline::models
