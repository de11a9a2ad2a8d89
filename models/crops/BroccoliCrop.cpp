#include "models/crops/BroccoliCrop.hpp"

#include <algorithm>

#include <fmt/format.h>

namespace cropline::models {

BroccoliCrop::BroccoliCrop(engine::Distribution diameter_mm, BroccoliCalibration calibration,
                           double damage_probability, double field_failure_factor)
    : diameter_(std::move(diameter_mm)),
      calibration_(std::move(calibration)),
      damage_(damage_probability),
      field_(field_failure_factor) {
  if (auto p = diameter_problem(diameter_, calibration_)) throw std::invalid_argument(*p);
}

std::optional<std::string> BroccoliCrop::diameter_problem(const engine::Distribution& d,
                                                          const BroccoliCalibration& c) {
  const double lo = d.min(), hi = d.max();
  // Every ball must be either within the measured groups or too wide for the opening (then
  // refused): a support that reaches between 185 and 210 mm has no rate to draw from.
  if (lo < c.groups().front().diameter_min_mm ||
      (hi > c.groups().back().diameter_max_mm && lo <= BroccoliCalibration::kOpeningMm)) {
    return fmt::format(
        "flower-ball diameters {}..{} mm reach outside the measured 135..185 mm (and are not "
        "all wider than the 210 mm opening)",
        lo, hi);
  }
  return std::nullopt;
}

BroccoliCrop::Pick BroccoliCrop::pick(const Plant& p, engine::RandomStream& rng) const {
  // Two uniforms a head whatever happens, so that streams stay in step across scenarios.
  const double u_pick = rng.uniform01(), u_damage = rng.uniform01();
  if (p.diameter_mm > BroccoliCalibration::kOpeningMm) return {refused_too_wide, false};
  if (p.diameter_mm > calibration_.groups().back().diameter_max_mm) {
    throw std::invalid_argument(
        fmt::format("flower ball of {} mm is outside the measured groups", p.diameter_mm));
  }
  const BroccoliCalibration::Odds odds = calibration_.odds(p.diameter_mm);
  double success = odds.success, low = odds.cut_too_low;
  if (field_ != 1.0 && success < 1) {
    // Both ways of failing scaled alike, together at most certain failure.
    const double fail = std::min(1.0, field_ * (1 - success));
    low *= fail / (1 - success);
    success = 1 - fail;
  }
  if (u_pick < success) return {picked, u_damage < damage_};
  if (u_pick < success + low) return {cut_too_low, false};
  return {not_picked, false};
}

}  // namespace cropline::models
