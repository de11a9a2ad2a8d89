#include "models/crops/SeedlingCrop.hpp"

#include <stdexcept>

#include <fmt/format.h>

namespace cropline::models {

SeedlingCrop::SeedlingCrop(Spec spec, const SeedlingCalibration& c) : spec_(std::move(spec)) {
  if (spec_.tray_cells != 128 && spec_.tray_cells != 72) {
    throw std::invalid_argument(
        fmt::format("plug trays have 128 or 72 cells, got {}", spec_.tray_cells));
  }
  p_ = c.failure_probabilities(spec_.tray_cells, spec_.crop, spec_.frequency_per_min,
                               spec_.spring_force_n, spec_.depth_mm, spec_.allow_extrapolation);
  integrity_ = c.integrity(spec_.frequency_per_min, spec_.spring_force_n, spec_.depth_mm,
                           spec_.allow_extrapolation);
}

std::size_t SeedlingCrop::transplant(engine::RandomStream& rng) const {
  const double u = rng.uniform01();
  double acc = 0;
  for (std::size_t m = 0; m < p_.size(); ++m) {
    acc += p_[m];
    if (u < acc) return m + 1;
  }
  return 0;
}

}  // namespace cropline::models
