#pragma once

#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "engine/RandomStream.hpp"
#include "models/calibration/ParameterGroups.hpp"
#include "models/calibration/TrialData.hpp"

namespace cropline::models {

// Grab success of the kale harvester's double-finger gripper (kale paper, Figs. 17-19), as a
// logistic main-effects model in stalk position (P1..P8), initial inclination class (30-45,
// 45-60, 60-75, 75-90 deg) and finger deflection speed (20..100 deg/s):
//   logit p = mu + a[position] + b[inclination] + c[speed]   (P1, 30-45, 20 deg/s as reference).
//
// The paper prints only the three one-way marginals of its 480-grab experiments (8 x 4 x 5 x 3
// repeats), and they disagree: the position and inclination figures imply 429 and 426
// successes, the speed figure 460. They are treated as what they are, three experiments:
//   logit p = mu + e[experiment] + a[position] + b[inclination] + c[speed]
// with the position experiment as reference (e = 0), so that every published marginal is
// fitted and lies inside its binomial interval. The machine's forecast uses the mean of the
// three experiments' effects. Every marginal counts as binomial data (position 60 grabs a
// level, inclination 120, speed 96), with half a success and half a failure added to each
// (Jeffreys), which keeps the 100 % at 75-90 deg finite. The model's marginal rate of a level
// is the mean of its cells over the balanced design in its experiment, and the 17
// coefficients maximise the binomial likelihood of the 17 marginals, by Fisher scoring
// (iteratively reweighted least squares on the Jacobian of the marginal rates).
//
// Failure kinds (the paper names three, without counts) are a stated assumption: the excess
// failure probability of a cell over the best cell is split between the factors in proportion
// to their logit deficits against their best levels: inclination -> "only leaves grasped"
// (low kale lays its leaves on the pipe, Fig. 18 discussion), position -> "stalk stuck in the
// finger" (front positions meet the finger front, Fig. 17 discussion), speed and the best
// cell's own failures -> "not grasped".
class KaleCalibration {
 public:
  static constexpr std::size_t kPositions = 8, kInclinations = 4, kSpeeds = 5;
  static constexpr std::array<double, kSpeeds> kSpeedLevels = {20, 40, 60, 80, 100};
  static constexpr std::array<const char*, 3> kFailureKinds = {"not_grasped", "stalk_stuck",
                                                               "only_leaves"};

  struct Marginal {
    std::string factor;  // position, inclination, finger_speed
    std::string level;
    double trials;
    double published_rate;   // as printed
    double calibrated_rate;  // the rate the fit was given: the published one
    double fitted_rate;      // the model's marginal
    double residual() const { return fitted_rate - published_rate; }
  };

  // Fits the model to the embedded tables.
  static KaleCalibration fit(const TrialData& data = {});

  // Success probability; finger speed interpolated on the logit scale between measured levels.
  // Throws std::invalid_argument outside 20..100 deg/s unless `allow_extrapolation`.
  double success(std::size_t position, std::size_t inclination, double speed_deg_s,
                 bool allow_extrapolation = false) const;
  // Probabilities of each failure kind (they sum to 1 - success).
  std::array<double, 3> failures(std::size_t position, std::size_t inclination, double speed_deg_s,
                                 bool allow_extrapolation = false) const;

  // A draw of the coefficients from their approximate posterior, normal with the inverse
  // Fisher information as covariance; of the factors in `groups` only (the others, and the
  // intercept, at their estimates) when not all three are.
  KaleCalibration draw(engine::RandomStream& rng,
                       ParameterGroups groups = ParameterGroups::all()) const;

  const Eigen::VectorXd& coefficients() const { return beta_; }
  const Eigen::MatrixXd& covariance() const { return covariance_; }
  const std::vector<Marginal>& marginals() const { return marginals_; }
  // Each experiment's effect on the logit scale: position (the reference, 0), inclination,
  // finger speed.
  std::array<double, 3> experiment_effects() const;
  int iterations() const { return iterations_; }
  static std::string reconciliation();

 private:
  // mu plus the mean of the experiments' effects: the forecast's level.
  double intercept() const;
  double eta(std::size_t position, std::size_t inclination, double speed_logit_term) const;
  double speed_term(double speed_deg_s, bool allow) const;

  Eigen::VectorXd beta_;
  Eigen::MatrixXd covariance_;
  std::vector<Marginal> marginals_;
  int iterations_ = 0;
};

}  // namespace cropline::models
