#pragma once

#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "engine/RandomStream.hpp"
#include "models/calibration/ParameterGroups.hpp"
#include "models/calibration/TrialData.hpp"

namespace cropline::models {

// The seedling transplanting workcell (seedling paper, Tables 4 and 6).
//
// Table 6 gives, for each tray (128 or 72 cells) and crop (tomato, cucumber, pepper), the
// counts of the four failure modes in 640 or 360 seedlings at 15 plants/min, 1.2 N spring
// force and 35 mm pin depth; the calibrated probabilities are those counts over the seedlings
// fed (with a Dirichlet(counts + 1/2) posterior for parameter uncertainty).
//
// Table 4 (L9 orthogonal array, 72-cell tomato) gives root-lump integrity; its main effects are
// the level means of each factor, computed from the nine tests, and integrity at (f, F, d) is
// the grand mean plus each factor's deviation, interpolated linearly between levels.
//
// The papers measured the failure modes only at 15 plants/min (and integrity on tomato only).
// How they change elsewhere is a named assumption, `failure_scaling`:
// - "integrity" (default): every failure probability scales with the root-lump damage,
//   100 % - integrity: at (f, F, d) each mode's probability is its Table 6 value times
//   (100 - I(f, F, d)) / (100 - I(15, 1.2, 35)). The paper ties the drop in quality at higher
//   frequency to the same inertial impact on the root lump that breaks it (Discussion).
//   `cropline calibrate` prints the factor at 20 and 25 plants/min (1.38 and 1.53).
// - "none": the Table 6 probabilities at every operating point (the optimistic end).
// - "frequency": in proportion to the frequency, f / 15 (1.33 and 1.67 at 20 and 25 /min: the
//   pessimistic end, as many more impacts a minute).
class SeedlingCalibration {
 public:
  enum class FailureScaling { integrity, none, frequency };
  static constexpr std::array<const char*, 3> kFailureScalings = {"integrity", "none", "frequency"};

  static constexpr std::array<const char*, 4> kFailureModes = {
      "pickup_failure", "soil_lump_breakage", "seedling_damage", "discharge_failure"};

  struct Performance {
    int tray_cells;
    std::string crop;
    double fed;
    std::array<double, 4> counts;
    double published_success_pct;
  };
  struct Factor {
    std::string name;
    std::array<double, 3> levels;
    std::array<double, 3> means;  // K1..K3 / 3
  };

  static SeedlingCalibration fit(const TrialData& data = {});

  const Performance& performance(int tray_cells, const std::string& crop) const;
  const std::vector<Performance>& table() const { return table_; }
  // Failure-mode probabilities at an operating point.
  std::array<double, 4> failure_probabilities(
      int tray_cells, const std::string& crop, double frequency_per_min, double force_n,
      double depth_mm, bool allow_extrapolation = false,
      FailureScaling scaling = FailureScaling::integrity) const;
  // Root-lump integrity (%) at an operating point.
  double integrity(double frequency_per_min, double force_n, double depth_mm,
                   bool allow_extrapolation = false) const;
  double damage_factor(double frequency_per_min, double force_n, double depth_mm,
                       bool allow_extrapolation = false) const;
  // The factor on Table 6's failure probabilities under a scaling.
  double failure_factor(FailureScaling scaling, double frequency_per_min, double force_n,
                        double depth_mm, bool allow_extrapolation = false) const;
  const std::array<Factor, 3>& factors() const { return factors_; }
  // Why factor f (0 frequency, 1 spring force, 2 depth) cannot be used at x, or nullopt.
  std::optional<std::string> factor_problem(std::size_t f, double x,
                                            bool allow_extrapolation) const;
  double grand_mean() const { return grand_; }
  // The additive model's residual variance (%^2), from the L9's error column (2 df).
  double residual_variance() const { return residual_variance_; }

  // A draw from the posterior of the groups named: the failure modes, Dirichlet(counts + 1/2)
  // per tray and crop; the integrity effects, normal about the level means with the residual
  // variance taken as known (two degrees of freedom cannot bound it: a named assumption).
  SeedlingCalibration draw(engine::RandomStream& rng,
                           ParameterGroups groups = ParameterGroups::all()) const;

 private:
  double effect(std::size_t factor, double x, bool allow) const;

  std::vector<Performance> table_;
  std::array<Factor, 3> factors_;
  double grand_ = 0;
  double residual_variance_ = 0;
  double l9_tests_ = 9;
};

}  // namespace cropline::models
