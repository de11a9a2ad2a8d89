#pragma once

#include <array>
#include <string>
#include <utility>
#include <vector>

#include "engine/Quantity.hpp"
#include "engine/RandomStream.hpp"
#include "models/calibration/SeedlingCalibration.hpp"

namespace cropline::models {

// Plug-tray seedlings (tomato, cucumber or pepper in 128-cell 16 x 8 or 72-cell 12 x 6 trays)
// at an operating point (transplanting frequency, spring force, pin depth): each seedling's
// outcome is success or one of Table 6's four failure modes, with the probabilities of the
// calibration; root-lump integrity is the calibrated main-effects value at the operating point.
class SeedlingCrop {
 public:
  struct Spec {
    int tray_cells = 128;
    std::string crop = "tomato";
    engine::Frequency frequency = engine::units::per_min(15);
    engine::Force spring_force = engine::units::newtons(1.2);
    engine::Length depth = engine::units::mm(35);  // pin penetration depth
    bool allow_extrapolation = false;
    // How the Table 6 failure modes change away from 15 plants/min (an assumption).
    SeedlingCalibration::FailureScaling failure_scaling =
        SeedlingCalibration::FailureScaling::integrity;
  };

  SeedlingCrop(Spec spec, const SeedlingCalibration& calibration);
  // What the crop model cannot take, by scenario key; empty when it can.
  static std::vector<std::pair<std::string, std::string>> problems(
      const Spec& spec, const SeedlingCalibration& calibration);

  // 0 success, else 1 + index into SeedlingCalibration::kFailureModes.
  std::size_t transplant(engine::RandomStream& rng) const;
  double integrity_pct() const { return integrity_; }
  const std::array<double, 4>& failure_probabilities() const { return p_; }
  int rows() const { return spec_.tray_cells == 128 ? 16 : 12; }
  int cells_per_row() const { return cells_per_row(spec_.tray_cells); }
  // A 128-cell tray is 16 rows of 8, a 72-cell tray 12 rows of 6.
  static int cells_per_row(int tray_cells) { return tray_cells == 128 ? 8 : 6; }
  const Spec& spec() const { return spec_; }

 private:
  Spec spec_;
  std::array<double, 4> p_;
  double integrity_;
};

}  // namespace cropline::models
