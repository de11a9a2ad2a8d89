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

// The broccoli picker (broccoli paper, Tables 3 and 4).
//
// Success by flower-ball diameter group (135..185 mm in five 10 mm groups, 10 picks each, at
// 2.8 m/s): the group's rate, with a Beta(s + 1/2, n - s + 1/2) posterior for parameter
// uncertainty; a ball wider than the 210 mm opening is refused. The paper measured success at
// 2.8 m/s only: using it at every arm speed is an assumption.
//
// A successful pick leaves the plant above 12 cm (one of Fig. 15's three criteria), so a head
// cut at 12 cm or less is a failure, "cut_too_low": 4 of Table 3's 50 heads (all among the
// groups' 8 failures) and 4 of Table 4's 50 (0, 1, 2, 0, 1 of 10 from 2.2 to 3.4 m/s, no trend
// with speed). Its probability is the pooled 8 of 100, at every speed and diameter (at most
// the group's failure rate), with a Beta(8 + 1/2, 92 + 1/2) posterior.
//
// Timing by arm speed v (10 plants a speed): reach and release each as t = a + b / v fitted by
// least squares; the pick itself (2.02 s) does not depend on v. The fit is reported with its
// residual and leave-one-out error per row. Table 4's release time falls by 1.37 s from 2.8 to
// 3.1 m/s and by only 0.10 s from 3.1 to 3.4 m/s, which no a + b / v follows (the fit is 3.3 %
// high at 3.1 m/s), so the cell uses by default the table itself, interpolated linearly in
// 1 / v between measured speeds; the fit is the smooth alternative.
// Speeds outside 2.2..3.4 m/s are outside the data (above 3.4 the stand shook): refused unless
// extrapolation is allowed, and then only the fit can answer.
class BroccoliCalibration {
 public:
  enum class TimeModel { table, fit };

  struct Group {
    double diameter_min_mm, diameter_max_mm;
    double picks, successes, height_over_12cm;
    double rate() const { return successes / picks; }
  };
  struct Line {
    double a = 0, b = 0;
    double at(double v) const { return a + b / v; }
  };
  struct Row {
    double speed, reach, pick, release, total;
    double fit_total, loo_total;  // fitted total, and its prediction with the row left out
  };

  static BroccoliCalibration fit(const TrialData& data = {});

  const std::vector<Group>& groups() const { return groups_; }
  // The group of a diameter; nullopt-like index groups().size() when outside 135..185 mm.
  std::size_t group_of(double diameter_mm) const;
  double success(double diameter_mm) const;
  // The probability that a pick of this ball fails by leaving the plant at 12 cm or less.
  double cut_too_low(double diameter_mm) const;
  // Both, from one look-up of the ball's group: what a pick asks.
  struct Odds {
    double success, cut_too_low;
  };
  Odds odds(double diameter_mm) const;
  // Table 4's heads above 12 cm at each arm speed.
  struct HeightAtSpeed {
    double speed, plants, height_over_12cm;
  };
  const std::vector<HeightAtSpeed>& height_by_speed() const { return height_by_speed_; }
  double cut_too_low_count() const { return cut_too_low_count_; }
  double cut_too_low_heads() const { return cut_too_low_heads_; }

  // Reach + pick + release time at arm speed v (m/s).
  double reach_time(double v, TimeModel m, bool allow_extrapolation = false) const;
  double release_time(double v, TimeModel m, bool allow_extrapolation = false) const;
  double pick_time() const { return pick_; }
  double cycle_time(double v, TimeModel m, bool allow_extrapolation = false) const;

  const Line& reach_fit() const { return reach_; }
  const Line& release_fit() const { return release_; }
  const std::vector<Row>& rows() const { return rows_; }
  double min_speed() const { return rows_.front().speed; }
  double max_speed() const { return rows_.back().speed; }
  static constexpr double kOpeningMm = 210;

  // Why arm speed v cannot be used with time model m, or nullopt when it can.
  std::optional<std::string> speed_problem(double v, TimeModel m, bool allow_extrapolation) const;

  // Group rates drawn from their Beta posteriors (when `groups` has broccoli.diameter), and
  // the cut-too-low probability (broccoli.cut_height).
  BroccoliCalibration draw(engine::RandomStream& rng,
                           ParameterGroups groups = ParameterGroups::all()) const;

 private:
  void check_speed(double v, TimeModel m, bool allow) const;
  double interpolate(double v, double Row::*column) const;

  // Each group's odds, set from the groups and the cut-too-low counts wherever they change
  // (fit, draw), so that a pick reads them instead of dividing.
  void set_odds();

  std::vector<Group> groups_;
  std::vector<Odds> odds_;  // per group
  // The groups' lower bounds and the last one's upper, which group_of counts against.
  std::vector<double> lower_;
  double upper_ = 0;
  std::vector<HeightAtSpeed> height_by_speed_;
  double cut_too_low_count_ = 0, cut_too_low_heads_ = 1;
  std::vector<Row> rows_;
  Line reach_, release_;
  double pick_ = 0;
};

}  // namespace cropline::models
