#include "models/calibration/BroccoliCalibration.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <Eigen/Dense>
#include <fmt/format.h>

#include "engine/Quantiles.hpp"
#include "models/calibration/CsvTable.hpp"

namespace cropline::models {
namespace {

BroccoliCalibration::Line least_squares(const std::vector<double>& v, const std::vector<double>& t,
                                        std::size_t skip) {
  const std::size_t n = v.size() - (skip < v.size() ? 1 : 0);
  Eigen::MatrixXd a(static_cast<Eigen::Index>(n), 2);
  Eigen::VectorXd y(static_cast<Eigen::Index>(n));
  Eigen::Index r = 0;
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (i == skip) continue;
    a(r, 0) = 1;
    a(r, 1) = 1 / v[i];
    y[r] = t[i];
    ++r;
  }
  const Eigen::Vector2d c = a.colPivHouseholderQr().solve(y);
  return {c[0], c[1]};
}

}  // namespace

BroccoliCalibration BroccoliCalibration::fit(const TrialData& data) {
  const CsvTable groups(data.text("broccoli_success_by_diameter"), "diameter");
  const CsvTable times(data.text("broccoli_cycle_time_by_arm_speed"), "speed");
  BroccoliCalibration b;
  for (std::size_t r = 0; r < groups.rows(); ++r) {
    b.groups_.push_back({groups.number(r, "diameter_min_mm"), groups.number(r, "diameter_max_mm"),
                         groups.number(r, "picks"), groups.number(r, "successes"),
                         groups.number(r, "height_over_12cm")});
  }
  const std::vector<double> v = times.numbers("arm_speed_m_s");
  const std::vector<double> reach = times.numbers("reach_s");
  const std::vector<double> release = times.numbers("release_to_basket_s");
  const std::vector<double> pick = times.numbers("pick_s");
  const std::vector<double> total = times.numbers("total_s");
  // Cut too low: the heads of either table left at 12 cm or less, pooled (Table 4 shows no
  // trend with arm speed).
  double low = 0, heads = 0;
  for (const Group& g : b.groups_) {
    low += g.picks - g.height_over_12cm;
    heads += g.picks;
  }
  const std::vector<double> plants = times.numbers("plants");
  const std::vector<double> high = times.numbers("height_over_12cm");
  for (std::size_t i = 0; i < plants.size(); ++i) {
    b.height_by_speed_.push_back({v[i], plants[i], high[i]});
    low += plants[i] - high[i];
    heads += plants[i];
  }
  b.cut_too_low_count_ = low;
  b.cut_too_low_heads_ = heads;
  b.reach_ = least_squares(v, reach, v.size());
  b.release_ = least_squares(v, release, v.size());
  double pick_sum = 0;
  for (double p : pick) pick_sum += p;
  b.pick_ = pick_sum / static_cast<double>(pick.size());
  for (std::size_t i = 0; i < v.size(); ++i) {
    const Line r = least_squares(v, reach, i), l = least_squares(v, release, i);
    b.rows_.push_back({v[i], reach[i], pick[i], release[i], total[i],
                       b.reach_.at(v[i]) + b.pick_ + b.release_.at(v[i]),
                       r.at(v[i]) + b.pick_ + l.at(v[i])});
  }
  b.set_odds();
  return b;
}

void BroccoliCalibration::set_odds() {
  odds_.clear();
  for (const Group& g : groups_) {
    // Cut too low is a failure by the paper's criteria (Fig. 15): never more than the
    // group's failures.
    const double s = g.rate();
    odds_.push_back({s, std::min(cut_too_low_count_ / cut_too_low_heads_, 1 - s)});
  }
  // Table 3's groups follow on from each other (and a user's table keeps them: TrialSchema),
  // which group_of's count of lower bounds relies on.
  lower_.clear();
  for (std::size_t g = 0; g < groups_.size(); ++g) {
    const Group& group = groups_[g];
    if (!(group.diameter_min_mm < group.diameter_max_mm) ||
        (g > 0 && group.diameter_min_mm != groups_[g - 1].diameter_max_mm)) {
      throw std::invalid_argument(fmt::format(
          "broccoli diameter group {} ({}..{} mm) does not follow on from the one before", g + 1,
          group.diameter_min_mm, group.diameter_max_mm));
    }
    lower_.push_back(group.diameter_min_mm);
  }
  upper_ = groups_.empty() ? 0.0 : groups_.back().diameter_max_mm;
}

std::size_t BroccoliCalibration::group_of(double d) const {
  // The last group whose lower bound is at or below d (the groups follow on from each other:
  // set_odds), counted without a branch: a ball's diameter is random, and the exit from a scan
  // of the groups was mispredicted at most picks.
  std::size_t at_or_below = 0;
  for (const double lower : lower_) at_or_below += static_cast<std::size_t>(d >= lower);
  return at_or_below > 0 && d <= upper_ ? at_or_below - 1 : groups_.size();
}

BroccoliCalibration::Odds BroccoliCalibration::odds(double d) const {
  // A ball wider than the opening cannot be enveloped at all.
  if (d > kOpeningMm) return {0.0, std::min(cut_too_low_count_ / cut_too_low_heads_, 1.0)};
  const std::size_t g = group_of(d);
  if (g == groups_.size()) {
    throw std::invalid_argument(
        fmt::format("flower ball of {} mm is outside the measured 135..185 mm groups", d));
  }
  return odds_[g];
}

double BroccoliCalibration::success(double d) const {
  return odds(d).success;
}

double BroccoliCalibration::cut_too_low(double d) const {
  return odds(d).cut_too_low;
}

std::optional<std::string> BroccoliCalibration::speed_problem(double v, TimeModel m,
                                                              bool allow) const {
  if (!(v > 0)) return fmt::format("arm speed must be positive, got {} m/s", v);
  const bool outside = v < min_speed() - 1e-12 || v > max_speed() + 1e-12;
  if (outside && !allow) {
    return fmt::format(
        "arm speed {} m/s is outside the measured {}..{} m/s (above 3.4 m/s the test stand "
        "shook); allow extrapolation to use it",
        v, min_speed(), max_speed());
  }
  if (outside && (v < 0.5 * min_speed() || v > 2 * max_speed())) {
    return fmt::format(
        "arm speed {} m/s is more than a factor 2 outside the measured {}..{} m/s: cropline does "
        "not extrapolate that far",
        v, min_speed(), max_speed());
  }
  if (outside && m == TimeModel::table) {
    return fmt::format(
        "arm speed {} m/s is outside the table; only the fitted time model extrapolates", v);
  }
  return std::nullopt;
}

void BroccoliCalibration::check_speed(double v, TimeModel m, bool allow) const {
  if (auto p = speed_problem(v, m, allow)) throw std::invalid_argument(*p);
}

double BroccoliCalibration::interpolate(double v, double Row::*column) const {
  for (std::size_t i = 0; i + 1 < rows_.size(); ++i) {
    if (v <= rows_[i + 1].speed + 1e-12) {
      const double x0 = 1 / rows_[i].speed, x1 = 1 / rows_[i + 1].speed, x = 1 / v;
      const double t = (x - x0) / (x1 - x0);
      return rows_[i].*column + t * (rows_[i + 1].*column - rows_[i].*column);
    }
  }
  return rows_.back().*column;
}

double BroccoliCalibration::reach_time(double v, TimeModel m, bool allow) const {
  check_speed(v, m, allow);
  return m == TimeModel::fit ? reach_.at(v) : interpolate(v, &Row::reach);
}

double BroccoliCalibration::release_time(double v, TimeModel m, bool allow) const {
  check_speed(v, m, allow);
  return m == TimeModel::fit ? release_.at(v) : interpolate(v, &Row::release);
}

double BroccoliCalibration::cycle_time(double v, TimeModel m, bool allow) const {
  return reach_time(v, m, allow) + pick_ + release_time(v, m, allow);
}

BroccoliCalibration BroccoliCalibration::draw(engine::RandomStream& rng,
                                              ParameterGroups groups) const {
  BroccoliCalibration b = *this;
  // Drawn whether or not the group is uncertain, so that the stream stays in step.
  const double u_low = rng.uniform_open01();
  if (groups.has(ParameterGroup::broccoli_cut_height)) {
    const double k = cut_too_low_count_, n = cut_too_low_heads_;
    b.cut_too_low_count_ = n * engine::Quantiles::beta(k + 0.5, n - k + 0.5, u_low);
  }
  if (groups.has(ParameterGroup::broccoli_diameter)) {
    for (Group& g : b.groups_) {
      g.successes =
          g.picks * engine::Quantiles::beta(g.successes + 0.5, g.picks - g.successes + 0.5,
                                            rng.uniform_open01());
    }
  }
  b.set_odds();
  return b;
}

}  // namespace cropline::models
