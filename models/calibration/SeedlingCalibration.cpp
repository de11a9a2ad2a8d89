#include "models/calibration/SeedlingCalibration.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

#include "engine/Quantiles.hpp"
#include "models/calibration/CsvTable.hpp"

namespace cropline::models {

SeedlingCalibration SeedlingCalibration::fit(const TrialData& data) {
  const CsvTable perf(data.text("seedling_transplant_performance"), "performance");
  const CsvTable l9(data.text("seedling_orthogonal_L9"), "L9");
  SeedlingCalibration c;
  const char* columns[] = {"pickup_failures", "soil_lump_breakage", "seedling_damage",
                           "discharge_failures"};
  for (std::size_t r = 0; r < perf.rows(); ++r) {
    Performance p{static_cast<int>(perf.number(r, "tray_cells")),
                  perf.text(r, "crop"),
                  perf.number(r, "fed"),
                  {},
                  perf.number(r, "success_ratio_pct")};
    for (std::size_t m = 0; m < 4; ++m) p.counts[m] = perf.number(r, columns[m]);
    c.table_.push_back(p);
  }
  const char* factor_columns[] = {"frequency_per_min", "grasp_force_n", "penetration_depth_mm"};
  const char* names[] = {"transplanting frequency (plants/min)", "spring force (N)",
                         "penetration depth (mm)"};
  const std::vector<double> integrity = l9.numbers("integrity_rate_pct");
  double sum = 0;
  for (double x : integrity) sum += x;
  c.grand_ = sum / static_cast<double>(integrity.size());
  for (std::size_t f = 0; f < 3; ++f) {
    const std::vector<double> x = l9.numbers(factor_columns[f]);
    Factor fac{names[f], {}, {}};
    std::vector<double> levels;
    for (double v : x) {
      if (std::find(levels.begin(), levels.end(), v) == levels.end()) levels.push_back(v);
    }
    std::sort(levels.begin(), levels.end());
    if (levels.size() != 3) throw std::invalid_argument("L9 factor without three levels");
    for (std::size_t l = 0; l < 3; ++l) {
      fac.levels[l] = levels[l];
      double s = 0, n = 0;
      for (std::size_t r = 0; r < x.size(); ++r) {
        if (x[r] == levels[l]) {
          s += integrity[r];
          n += 1;
        }
      }
      fac.means[l] = s / n;
    }
    c.factors_[f] = fac;
  }
  // The additive model's residual variance, on the two degrees of freedom of the error column.
  const std::vector<std::vector<double>> x = {
      l9.numbers(factor_columns[0]), l9.numbers(factor_columns[1]), l9.numbers(factor_columns[2])};
  double ss = 0;
  for (std::size_t r = 0; r < integrity.size(); ++r) {
    double fit = c.grand_;
    for (std::size_t f = 0; f < 3; ++f) {
      const Factor& fac = c.factors_[f];
      for (std::size_t l = 0; l < 3; ++l) {
        if (x[f][r] == fac.levels[l]) fit += fac.means[l] - c.grand_;
      }
    }
    ss += (integrity[r] - fit) * (integrity[r] - fit);
  }
  c.l9_tests_ = static_cast<double>(integrity.size());
  c.residual_variance_ = ss / (c.l9_tests_ - 7);
  return c;
}

const SeedlingCalibration::Performance& SeedlingCalibration::performance(
    int tray, const std::string& crop) const {
  for (const Performance& p : table_) {
    if (p.tray_cells == tray && p.crop == crop) return p;
  }
  throw std::invalid_argument(fmt::format(
      "no transplanting data for {} seedlings in {}-cell trays (Table 6 has 128 and 72 cells of "
      "tomato, cucumber and pepper)",
      crop, tray));
}

std::optional<std::string> SeedlingCalibration::factor_problem(std::size_t f, double x,
                                                               bool allow) const {
  const Factor& fac = factors_[f];
  if ((x < fac.levels[0] - 1e-9 || x > fac.levels[2] + 1e-9) && !allow) {
    return fmt::format("{} {} is outside the measured {}..{}; allow extrapolation to use it",
                       fac.name, x, fac.levels[0], fac.levels[2]);
  }
  if (x < 0.5 * fac.levels[0] || x > 2 * fac.levels[2]) {
    return fmt::format(
        "{} {} is more than a factor 2 outside the measured {}..{}: cropline does not "
        "extrapolate that far",
        fac.name, x, fac.levels[0], fac.levels[2]);
  }
  return std::nullopt;
}

double SeedlingCalibration::effect(std::size_t f, double x, bool allow) const {
  const Factor& fac = factors_[f];
  if (auto p = factor_problem(f, x, allow)) throw std::invalid_argument(*p);
  const std::size_t hi = x <= fac.levels[1] ? 1 : 2;
  const double t = (x - fac.levels[hi - 1]) / (fac.levels[hi] - fac.levels[hi - 1]);
  return fac.means[hi - 1] + t * (fac.means[hi] - fac.means[hi - 1]) - grand_;
}

double SeedlingCalibration::integrity(double f, double force, double depth, bool allow) const {
  return grand_ + effect(0, f, allow) + effect(1, force, allow) + effect(2, depth, allow);
}

double SeedlingCalibration::damage_factor(double f, double force, double depth, bool allow) const {
  return (100 - integrity(f, force, depth, allow)) / (100 - integrity(15, 1.2, 35));
}

double SeedlingCalibration::failure_factor(FailureScaling scaling, double f, double force,
                                           double depth, bool allow) const {
  switch (scaling) {
    case FailureScaling::none:
      return 1.0;
    case FailureScaling::frequency:
      return f / 15.0;
    case FailureScaling::integrity:
      break;
  }
  return damage_factor(f, force, depth, allow);
}

std::array<double, 4> SeedlingCalibration::failure_probabilities(int tray, const std::string& crop,
                                                                 double f, double force,
                                                                 double depth, bool allow,
                                                                 FailureScaling scaling) const {
  const Performance& p = performance(tray, crop);
  const double k = failure_factor(scaling, f, force, depth, allow);
  std::array<double, 4> out{};
  double total = 0;
  for (std::size_t m = 0; m < 4; ++m) {
    out[m] = k * p.counts[m] / p.fed;
    total += out[m];
  }
  if (total >= 1) {
    throw std::invalid_argument(
        fmt::format("the operating point gives a failure probability of {} >= 1", total));
  }
  return out;
}

SeedlingCalibration SeedlingCalibration::draw(engine::RandomStream& rng,
                                              ParameterGroups groups) const {
  SeedlingCalibration c = *this;
  if (groups.has(ParameterGroup::seedling_failure_modes)) {
    // Dirichlet(counts + 1/2) over (success, four modes), by normalised Gamma draws.
    for (Performance& p : c.table_) {
      std::array<double, 5> g{};
      double sum = 0;
      const double success = p.fed - (p.counts[0] + p.counts[1] + p.counts[2] + p.counts[3]);
      for (std::size_t m = 0; m < 5; ++m) {
        const double alpha = (m == 0 ? success : p.counts[m - 1]) + 0.5;
        g[m] = engine::Quantiles::gamma(alpha, rng.uniform_open01());
        sum += g[m];
      }
      for (std::size_t m = 0; m < 4; ++m) p.counts[m] = p.fed * g[m + 1] / sum;
    }
  }
  if (groups.has(ParameterGroup::seedling_integrity)) {
    // The grand mean and each factor's level deviations, normal about their estimates with
    // the residual variance taken as known: a level mean rests on a third of the tests, and a
    // factor's deviations sum to zero.
    const double s2 = residual_variance_;
    c.grand_ = grand_ + std::sqrt(s2 / l9_tests_) * engine::Quantiles::normal(rng.uniform_open01());
    for (std::size_t f = 0; f < 3; ++f) {
      std::array<double, 3> e{};
      for (double& v : e) {
        v = std::sqrt(s2 / (l9_tests_ / 3)) * engine::Quantiles::normal(rng.uniform_open01());
      }
      const double mean_e = (e[0] + e[1] + e[2]) / 3;
      for (std::size_t l = 0; l < 3; ++l) {
        c.factors_[f].means[l] = c.grand_ + (factors_[f].means[l] - grand_) + (e[l] - mean_e);
      }
    }
  }
  return c;
}

}  // namespace cropline::models
