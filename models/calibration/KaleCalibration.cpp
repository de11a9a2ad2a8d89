#include "models/calibration/KaleCalibration.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <stdexcept>

#include <Eigen/Cholesky>
#include <Eigen/Dense>
#include <fmt/format.h>

#include "engine/Quantiles.hpp"
#include "models/calibration/CsvTable.hpp"

namespace cropline::models {
namespace {

constexpr std::size_t P = KaleCalibration::kPositions, I = KaleCalibration::kInclinations,
                      S = KaleCalibration::kSpeeds;
// mu, a[P1..P8], b[inclination], c[speed], then the inclination and speed experiments' offsets
// against the position experiment's.
constexpr Eigen::Index kEffects = 1 + (P - 1) + (I - 1) + (S - 1);
constexpr Eigen::Index kParams = kEffects + 2;

double logistic(double x) {
  return 1.0 / (1.0 + std::exp(-x));
}
double logit(double p) {
  return std::log(p / (1 - p));
}

// The design row of a cell in experiment `experiment` (0 position, 1 inclination, 2 speed).
Eigen::VectorXd cell_row(std::size_t pos, std::size_t inc, std::size_t spd, int experiment) {
  Eigen::VectorXd x = Eigen::VectorXd::Zero(kParams);
  x[0] = 1;
  if (experiment > 0) x[kEffects + experiment - 1] = 1;
  if (pos > 0) x[static_cast<Eigen::Index>(pos)] = 1;
  if (inc > 0) x[static_cast<Eigen::Index>(P - 1 + inc)] = 1;
  if (spd > 0) x[static_cast<Eigen::Index>(P - 1 + I - 1 + spd)] = 1;
  return x;
}

struct Observation {
  int factor;  // 0 position, 1 inclination, 2 speed
  std::size_t level;
  double successes, trials;
};

bool in_level(int factor, std::size_t level, std::size_t p, std::size_t i, std::size_t s) {
  return (factor == 0 && p == level) || (factor == 1 && i == level) || (factor == 2 && s == level);
}

}  // namespace

std::string KaleCalibration::reconciliation() {
  return "the three figures are three experiments of 480 grabs whose totals disagree (429, 426 "
         "and 460 successes): each experiment has an effect of its own on the logit scale, so "
         "that every published marginal is fitted; the forecast uses the mean of the three "
         "experiments' effects (each 480 grabs, weighted alike), and their sampling error is "
         "in the posterior but not their disagreement beyond it (an assumption); every marginal "
         "is binomial data with half a success and half a failure added (Jeffreys)";
}

KaleCalibration KaleCalibration::fit(const TrialData& data) {
  const CsvTable pos(data.text("kale_grab_success_by_position"), "position");
  const CsvTable inc(data.text("kale_grab_success_by_inclination"), "inclination");
  const CsvTable spd(data.text("kale_grab_success_by_finger_speed"), "speed");
  if (pos.rows() != P || inc.rows() != I || spd.rows() != S) {
    throw std::invalid_argument("kale tables do not have 8 positions, 4 inclinations, 5 speeds");
  }
  KaleCalibration k;
  std::vector<Observation> obs;
  for (std::size_t r = 0; r < P; ++r) {
    const double s = pos.number(r, "successes_if_60");
    obs.push_back({0, r, s, 60});
    k.marginals_.push_back({"position", pos.text(r, "position"), 60,
                            pos.number(r, "success_rate_pct") / 100, s / 60, 0});
  }
  for (std::size_t r = 0; r < I; ++r) {
    const double s = inc.number(r, "successes_if_120");
    obs.push_back({1, r, s, 120});
    k.marginals_.push_back({"inclination",
                            fmt::format("{}-{} deg", inc.text(r, "inclination_min_deg"),
                                        inc.text(r, "inclination_max_deg")),
                            120, inc.number(r, "success_rate_pct") / 100, s / 120, 0});
  }
  for (std::size_t r = 0; r < S; ++r) {
    const double n = spd.number(r, "trials"), sc = spd.number(r, "successes");
    obs.push_back({2, r, sc, n});
    k.marginals_.push_back({"finger_speed",
                            fmt::format("{} deg/s", spd.text(r, "finger_speed_deg_s")), n,
                            spd.number(r, "success_rate_pct") / 100, sc / n, 0});
  }

  // Fisher scoring on the marginal likelihood.
  const auto m = static_cast<Eigen::Index>(obs.size());
  Eigen::VectorXd y(m), n(m);
  for (Eigen::Index o = 0; o < m; ++o) {
    const auto& ob = obs[static_cast<std::size_t>(o)];
    n[o] = ob.trials + 1;
    y[o] = (ob.successes + 0.5) / n[o];
  }
  Eigen::VectorXd beta = Eigen::VectorXd::Zero(kParams);
  beta[0] = logit(y.mean());
  Eigen::MatrixXd info;
  auto evaluate = [&](Eigen::VectorXd& pbar, Eigen::MatrixXd& jac) {
    pbar = Eigen::VectorXd::Zero(m);
    jac = Eigen::MatrixXd::Zero(m, kParams);
    Eigen::VectorXd count = Eigen::VectorXd::Zero(m);
    for (std::size_t p = 0; p < P; ++p) {
      for (std::size_t i = 0; i < I; ++i) {
        for (std::size_t s = 0; s < S; ++s) {
          for (Eigen::Index o = 0; o < m; ++o) {
            const auto& ob = obs[static_cast<std::size_t>(o)];
            if (!in_level(ob.factor, ob.level, p, i, s)) continue;
            const Eigen::VectorXd x = cell_row(p, i, s, ob.factor);
            const double pr = logistic(x.dot(beta));
            pbar[o] += pr;
            jac.row(o) += pr * (1 - pr) * x.transpose();
            count[o] += 1;
          }
        }
      }
    }
    for (Eigen::Index o = 0; o < m; ++o) {
      pbar[o] /= count[o];
      jac.row(o) /= count[o];
    }
  };
  Eigen::VectorXd pbar;
  Eigen::MatrixXd jac;
  for (k.iterations_ = 1; k.iterations_ <= 100; ++k.iterations_) {
    evaluate(pbar, jac);
    const Eigen::VectorXd w = n.array() / (pbar.array() * (1 - pbar.array()));
    info = jac.transpose() * w.asDiagonal() * jac;
    const Eigen::VectorXd step = info.ldlt().solve(jac.transpose() * (w.asDiagonal() * (y - pbar)));
    beta += step;
    if (step.lpNorm<Eigen::Infinity>() < 1e-12) break;
  }
  evaluate(pbar, jac);
  const Eigen::VectorXd w = n.array() / (pbar.array() * (1 - pbar.array()));
  info = jac.transpose() * w.asDiagonal() * jac;
  k.beta_ = beta;
  k.covariance_ = info.inverse();
  for (Eigen::Index o = 0; o < m; ++o)
    k.marginals_[static_cast<std::size_t>(o)].fitted_rate = pbar[o];
  return k;
}

double KaleCalibration::speed_term(double speed, bool allow) const {
  const auto& lv = kSpeedLevels;
  if (!(speed >= lv.front() && speed <= lv.back()) && !allow) {
    throw std::invalid_argument(fmt::format(
        "finger speed {} deg/s is outside the measured 20..100 deg/s; allow extrapolation to "
        "use it",
        speed));
  }
  auto c = [&](std::size_t s) {
    return s == 0 ? 0.0 : beta_[static_cast<Eigen::Index>(P - 1 + I - 1 + s)];
  };
  std::size_t hi = 1;
  while (hi + 1 < S && speed > lv[hi]) ++hi;
  const double t = (speed - lv[hi - 1]) / (lv[hi] - lv[hi - 1]);
  return c(hi - 1) + t * (c(hi) - c(hi - 1));
}

double KaleCalibration::intercept() const {
  return beta_[0] + (beta_[kEffects] + beta_[kEffects + 1]) / 3;
}

std::array<double, 3> KaleCalibration::experiment_effects() const {
  return {0.0, beta_[kEffects], beta_[kEffects + 1]};
}

double KaleCalibration::eta(std::size_t p, std::size_t i, double speed_logit) const {
  if (p >= P || i >= I) {
    throw std::out_of_range(
        fmt::format("kale position {} or inclination class {} out of range", p, i));
  }
  double e = intercept() + speed_logit;
  if (p > 0) e += beta_[static_cast<Eigen::Index>(p)];
  if (i > 0) e += beta_[static_cast<Eigen::Index>(P - 1 + i)];
  return e;
}

double KaleCalibration::success(std::size_t p, std::size_t i, double speed, bool allow) const {
  return logistic(eta(p, i, speed_term(speed, allow)));
}

std::array<double, 3> KaleCalibration::failures(std::size_t p, std::size_t i, double speed,
                                                bool allow) const {
  auto coef = [&](std::size_t offset, std::size_t level) {
    return level == 0 ? 0.0 : beta_[static_cast<Eigen::Index>(offset + level)];
  };
  double best_pos = 0, best_inc = 0, best_spd = 0;
  for (std::size_t l = 0; l < P; ++l) best_pos = std::max(best_pos, coef(0, l));
  for (std::size_t l = 0; l < I; ++l) best_inc = std::max(best_inc, coef(P - 1, l));
  for (std::size_t l = 0; l < S; ++l) best_spd = std::max(best_spd, coef(P - 1 + I - 1, l));
  const double d_pos = best_pos - coef(0, p);
  const double d_inc = best_inc - coef(P - 1, i);
  const double d_spd = best_spd - speed_term(speed, allow);
  const double fail = 1 - success(p, i, speed, allow);
  const double best_fail = 1 - logistic(intercept() + best_pos + best_inc + best_spd);
  const double excess = std::max(0.0, fail - best_fail);
  const double total = d_pos + d_inc + std::max(0.0, d_spd);
  std::array<double, 3> out{};
  if (total <= 0) {
    out[0] = fail;
    return out;
  }
  out[0] = fail - excess + excess * std::max(0.0, d_spd) / total;
  out[1] = excess * d_pos / total;
  out[2] = excess * d_inc / total;
  return out;
}

KaleCalibration KaleCalibration::draw(engine::RandomStream& rng, ParameterGroups groups) const {
  KaleCalibration k = *this;
  const Eigen::Index n = beta_.size();
  if (groups.has(ParameterGroup::kale_position) && groups.has(ParameterGroup::kale_inclination) &&
      groups.has(ParameterGroup::kale_finger_speed)) {
    // Every coefficient, the intercept with them, from the joint approximate posterior.
    const Eigen::MatrixXd l = covariance_.llt().matrixL();
    Eigen::VectorXd z(n);
    for (Eigen::Index j = 0; j < n; ++j) z[j] = engine::Quantiles::normal(rng.uniform_open01());
    k.beta_ = beta_ + l * z;
    return k;
  }
  // Some factors alone: their coefficients from the posterior conditional on the others at
  // their estimates, whose covariance is the inverse of their block of the information.
  std::vector<Eigen::Index> chosen;
  const auto add = [&](ParameterGroup g, std::size_t first, std::size_t count) {
    if (!groups.has(g)) return;
    for (std::size_t j = 0; j < count; ++j) chosen.push_back(static_cast<Eigen::Index>(first + j));
  };
  add(ParameterGroup::kale_position, 1, P - 1);
  add(ParameterGroup::kale_inclination, P, I - 1);
  add(ParameterGroup::kale_finger_speed, P + I - 1, S - 1);
  if (chosen.empty()) return k;
  const Eigen::MatrixXd info = covariance_.inverse();
  const auto m = static_cast<Eigen::Index>(chosen.size());
  Eigen::MatrixXd block(m, m);
  for (Eigen::Index a = 0; a < m; ++a) {
    for (Eigen::Index b = 0; b < m; ++b) block(a, b) = info(chosen[a], chosen[b]);
  }
  const Eigen::MatrixXd l = Eigen::MatrixXd(block.inverse()).llt().matrixL();
  Eigen::VectorXd z(m);
  for (Eigen::Index j = 0; j < m; ++j) z[j] = engine::Quantiles::normal(rng.uniform_open01());
  const Eigen::VectorXd d = l * z;
  for (Eigen::Index a = 0; a < m; ++a) k.beta_[chosen[a]] += d[a];
  return k;
}

}  // namespace cropline::models
