#include "models/crops/KaleCrop.hpp"

#include <stdexcept>

#include <fmt/format.h>

#include "models/calibration/CsvTable.hpp"
#include "models/calibration/EmbeddedData.hpp"

namespace cropline::models {
namespace {

// A Table 1 trait, in the table's unit (mm, g).
engine::Distribution trait(const char* parameter) {
  const CsvTable t(EmbeddedData::file("kale_plant_traits.csv"), "kale traits");
  for (std::size_t r = 0; r < t.rows(); ++r) {
    if (t.text(r, "parameter") == parameter) {
      return engine::Distribution::normal(t.number(r, "mean"), t.number(r, "std_dev"),
                                          t.number(r, "minimum"), t.number(r, "maximum"));
    }
  }
  throw std::invalid_argument(std::string("kale traits table has no ") + parameter);
}

}  // namespace

engine::LengthDistribution KaleCrop::table1_diameter() {
  return engine::LengthDistribution::in_units(trait("grabbable_area_median_diameter"), 1000);
}
engine::MassDistribution KaleCrop::table1_mass() {
  return engine::MassDistribution::in_units(trait("total_mass"), 1000);
}

bool KaleCrop::measured(engine::AngularSpeed speed) {
  const double v = speed.deg_per_s();
  return v >= KaleCalibration::kSpeedLevels.front() && v <= KaleCalibration::kSpeedLevels.back();
}

std::vector<std::pair<std::string, std::string>> KaleCrop::problems(const Spec& spec) {
  std::vector<std::pair<std::string, std::string>> out;
  const double v = spec.finger_speed.deg_per_s();
  const double lo = KaleCalibration::kSpeedLevels.front(),
               hi = KaleCalibration::kSpeedLevels.back();
  if (spec.allow_extrapolation && (v < 0.5 * lo || v > 2 * hi)) {
    out.emplace_back("finger_speed",
                     fmt::format("finger speed {} deg/s is more than a factor 2 outside the "
                                 "measured {}..{} deg/s: cropline does not extrapolate that far",
                                 v, lo, hi));
  }
  if (!spec.allow_extrapolation && !measured(spec.finger_speed)) {
    out.emplace_back(
        "finger_speed",
        fmt::format("finger speed {} deg/s is outside the measured {}..{} deg/s; "
                    "allow extrapolation to use it",
                    spec.finger_speed.deg_per_s(), KaleCalibration::kSpeedLevels.front(),
                    KaleCalibration::kSpeedLevels.back()));
  }
  return out;
}

KaleCrop::Spec KaleCrop::mature_greenhouse() {
  Spec s;
  // "Mostly above 60 deg": nine in ten, leaning more often towards upright.
  s.inclination_weights = {0.02, 0.08, 0.40, 0.50};
  s.stalk_diameter = table1_diameter();
  s.mass = table1_mass();
  return s;
}

KaleCrop::KaleCrop(Spec spec, KaleCalibration calibration)
    : spec_(std::move(spec)),
      calibration_(std::move(calibration)),
      inclination_(engine::Distribution::empirical(
          {0, 1, 2, 3}, {spec_.inclination_weights.begin(), spec_.inclination_weights.end()})),
      diameter_mm_(spec_.stalk_diameter.in(1000)),
      mass_g_(spec_.mass.in(1000)),
      finger_speed_(spec_.finger_speed.deg_per_s()) {
  if (const auto p = problems(spec_); !p.empty()) throw std::invalid_argument(p.front().second);
  for (std::size_t position = 0; position < KaleCalibration::kPositions; ++position) {
    for (std::size_t inclination = 0; inclination < KaleCalibration::kInclinations; ++inclination) {
      failures_[position * KaleCalibration::kInclinations + inclination] =
          calibration_.failures(position, inclination, finger_speed_, spec_.allow_extrapolation);
    }
  }
}

KaleCrop::Plant KaleCrop::draw(engine::RandomStream& rng) const {
  Plant p;
  p.position = static_cast<std::size_t>(rng.uniform01() * 8) % 8;
  p.inclination = static_cast<std::size_t>(inclination_.sample(rng));
  p.stalk_diameter_mm = diameter_mm_.sample(rng);
  p.mass_g = mass_g_.sample(rng);
  return p;
}

double KaleCrop::success_probability(const Plant& p) const {
  const double r = p.stalk_diameter_mm / 2;
  if (r < kDesignRadiusMinMm || r > kDesignRadiusMaxMm) return 0.0;
  return calibration_.success(p.position, p.inclination, finger_speed_, spec_.allow_extrapolation);
}

KaleCrop::Outcome KaleCrop::grab(const Plant& p, engine::RandomStream& rng,
                                 double failure_factor) const {
  const double u = rng.uniform01();
  const double r = p.stalk_diameter_mm / 2;
  if (r < kDesignRadiusMinMm || r > kDesignRadiusMaxMm) return 1;  // not grasped
  auto f = failures_[p.position * KaleCalibration::kInclinations + p.inclination];
  if (failure_factor != 1.0) {
    double total = 0;
    for (double x : f) total += x;
    const double scale = total > 0 ? std::min(failure_factor, 1.0 / total) : 0.0;
    for (double& x : f) x *= scale;
  }
  double acc = 0;
  for (std::size_t k = 0; k < f.size(); ++k) {
    acc += f[k];
    if (u < acc) return k + 1;
  }
  return 0;
}

}  // namespace cropline::models
