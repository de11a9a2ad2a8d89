#include "models/crops/SeedlingCrop.hpp"

#include <stdexcept>

#include <fmt/format.h>

namespace cropline::models {

std::vector<std::pair<std::string, std::string>> SeedlingCrop::problems(
    const Spec& spec, const SeedlingCalibration& c) {
  std::vector<std::pair<std::string, std::string>> out;
  if (spec.tray_cells != 128 && spec.tray_cells != 72) {
    out.emplace_back("tray_cells",
                     fmt::format("plug trays have 128 or 72 cells, got {}", spec.tray_cells));
    return out;
  }
  // The L9 factors in the order of Table 4, with the scenario key of each.
  const double point[3] = {spec.frequency.per_min(), spec.spring_force.newtons(), spec.depth.mm()};
  const char* keys[3] = {"frequency", "spring_force", "penetration_depth"};
  for (std::size_t f = 0; f < 3; ++f) {
    if (auto p = c.factor_problem(f, point[f], spec.allow_extrapolation)) {
      out.emplace_back(keys[f], *p);
    }
  }
  if (!out.empty()) return out;
  try {
    (void)c.failure_probabilities(spec.tray_cells, spec.crop, point[0], point[1], point[2],
                                  spec.allow_extrapolation, spec.failure_scaling);
  } catch (const std::invalid_argument& e) {
    out.emplace_back("frequency", e.what());
  }
  return out;
}

SeedlingCrop::SeedlingCrop(Spec spec, const SeedlingCalibration& c) : spec_(std::move(spec)) {
  if (const auto p = problems(spec_, c); !p.empty()) {
    throw std::invalid_argument(p.front().second);
  }
  p_ = c.failure_probabilities(spec_.tray_cells, spec_.crop, spec_.frequency.per_min(),
                               spec_.spring_force.newtons(), spec_.depth.mm(),
                               spec_.allow_extrapolation, spec_.failure_scaling);
  integrity_ = c.integrity(spec_.frequency.per_min(), spec_.spring_force.newtons(),
                           spec_.depth.mm(), spec_.allow_extrapolation);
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
