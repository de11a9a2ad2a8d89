#include "models/crops/KaleCrop.hpp"

#include <stdexcept>

#include "models/calibration/CsvTable.hpp"
#include "models/calibration/EmbeddedData.hpp"

namespace cropline::models {
namespace {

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

engine::Distribution KaleCrop::table1_diameter() {
  return trait("grabbable_area_median_diameter");
}
engine::Distribution KaleCrop::table1_mass() {
  return trait("total_mass");
}

KaleCrop::Spec KaleCrop::mature_greenhouse() {
  Spec s;
  // "Mostly above 60 deg": nine in ten, leaning more often towards upright.
  s.inclination_weights = {0.02, 0.08, 0.40, 0.50};
  s.stalk_diameter_mm = table1_diameter();
  s.mass_g = table1_mass();
  return s;
}

KaleCrop::KaleCrop(Spec spec, KaleCalibration calibration)
    : spec_(std::move(spec)),
      calibration_(std::move(calibration)),
      inclination_(engine::Distribution::empirical(
          {0, 1, 2, 3}, {spec_.inclination_weights.begin(), spec_.inclination_weights.end()})) {
  // Refuses an unmeasured finger speed now, not in the middle of a run.
  (void)calibration_.success(0, 0, spec_.finger_speed_deg_s, spec_.allow_extrapolation);
}

KaleCrop::Plant KaleCrop::draw(engine::RandomStream& rng) const {
  Plant p;
  p.position = static_cast<std::size_t>(rng.uniform01() * 8) % 8;
  p.inclination = static_cast<std::size_t>(inclination_.sample(rng));
  p.stalk_diameter_mm = spec_.stalk_diameter_mm.sample(rng);
  p.mass_g = spec_.mass_g.sample(rng);
  return p;
}

double KaleCrop::success_probability(const Plant& p) const {
  const double r = p.stalk_diameter_mm / 2;
  if (r < kDesignRadiusMinMm || r > kDesignRadiusMaxMm) return 0.0;
  return calibration_.success(p.position, p.inclination, spec_.finger_speed_deg_s,
                              spec_.allow_extrapolation);
}

KaleCrop::Outcome KaleCrop::grab(const Plant& p, engine::RandomStream& rng) const {
  const double u = rng.uniform01();
  const double r = p.stalk_diameter_mm / 2;
  if (r < kDesignRadiusMinMm || r > kDesignRadiusMaxMm) return 1;  // not grasped
  const auto f = calibration_.failures(p.position, p.inclination, spec_.finger_speed_deg_s,
                                       spec_.allow_extrapolation);
  double acc = 0;
  for (std::size_t k = 0; k < f.size(); ++k) {
    acc += f[k];
    if (u < acc) return k + 1;
  }
  return 0;
}

}  // namespace cropline::models
