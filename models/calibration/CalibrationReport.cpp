#include "models/calibration/CalibrationReport.hpp"

#include <fmt/format.h>

#include "models/calibration/AssumptionLedger.hpp"
#include "models/calibration/BinomialInterval.hpp"
#include "models/calibration/BroccoliCalibration.hpp"
#include "models/calibration/CalibrationSet.hpp"
#include "models/calibration/Fitted.hpp"
#include "models/calibration/KaleCalibration.hpp"
#include "models/calibration/SeedlingCalibration.hpp"

namespace cropline::models {

nlohmann::json CalibrationReport::json() {
  nlohmann::json j;
  const KaleCalibration& kale = fitted<KaleCalibration>();
  auto& k = j["kale"];
  k["model"] =
      "logit p = mu + e[experiment] + a[position] + b[inclination] + c[finger speed]; the "
      "forecast at the mean of e";
  k["reconciliation"] = KaleCalibration::reconciliation();
  const auto effects = kale.experiment_effects();
  k["experiment_effects"] = {
      {"position", effects[0]}, {"inclination", effects[1]}, {"finger_speed", effects[2]}};
  k["iterations"] = kale.iterations();
  k["coefficients"] = std::vector<double>(kale.coefficients().begin(), kale.coefficients().end());
  for (const auto& m : kale.marginals()) {
    const auto ci = BinomialInterval::clopper_pearson(m.published_rate * m.trials, m.trials);
    k["marginals"].push_back({{"factor", m.factor},
                              {"level", m.level},
                              {"trials", m.trials},
                              {"published", m.published_rate},
                              {"calibrated_to", m.calibrated_rate},
                              {"fitted", m.fitted_rate},
                              {"residual", m.residual()},
                              {"binomial_ci95", {ci.lower, ci.upper}},
                              {"inside", ci.lower <= m.fitted_rate && m.fitted_rate <= ci.upper}});
  }
  k["failure_kinds"] =
      "excess failure over the best cell split by logit deficit: inclination -> "
      "only_leaves, position -> stalk_stuck, speed and the rest -> not_grasped";

  const BroccoliCalibration& b = fitted<BroccoliCalibration>();
  auto& bj = j["broccoli"];
  bj["reach_fit"] = {{"a", b.reach_fit().a}, {"b", b.reach_fit().b}};
  bj["release_fit"] = {{"a", b.release_fit().a}, {"b", b.release_fit().b}};
  bj["pick_s"] = b.pick_time();
  bj["default_time_model"] =
      "table (interpolated in 1/v); the a + b/v fit is 3.3 % high at 3.1 m/s";
  for (const auto& r : b.rows()) {
    bj["timing"].push_back({{"speed_m_s", r.speed},
                            {"published_total_s", r.total},
                            {"fitted_total_s", r.fit_total},
                            {"residual_s", r.fit_total - r.total},
                            {"leave_one_out_s", r.loo_total},
                            {"leave_one_out_error_s", r.loo_total - r.total}});
  }
  for (const auto& g : b.groups()) {
    bj["groups"].push_back({{"diameter_mm", {g.diameter_min_mm, g.diameter_max_mm}},
                            {"picks", g.picks},
                            {"successes", g.successes},
                            {"rate", g.rate()},
                            {"height_over_12cm", g.height_over_12cm / g.picks}});
  }
  for (const auto& h : b.height_by_speed()) {
    bj["height_by_speed"].push_back(
        {{"speed_m_s", h.speed}, {"plants", h.plants}, {"height_over_12cm", h.height_over_12cm}});
  }
  bj["cut_too_low"] = {{"heads", b.cut_too_low_heads()},
                       {"cut_too_low", b.cut_too_low_count()},
                       {"probability", b.cut_too_low_count() / b.cut_too_low_heads()}};
  bj["assumptions"] = {
      "success by diameter group was measured at 2.8 m/s only (Table 3): it is used at every "
      "arm speed",
      "a head cut at 12 cm or less is a failed pick (Fig. 15's criteria); its probability is "
      "the same at every arm speed and diameter (Table 4 shows no trend)"};

  const SeedlingCalibration& s = fitted<SeedlingCalibration>();
  auto& sj = j["seedling"];
  sj["assumption"] =
      "the failure modes were measured at 15 plants/min only (and integrity on tomato only): by "
      "default (failure_scaling = \"integrity\") each failure probability scales with "
      "(100 - integrity) relative to 15 plants/min, 1.2 N, 35 mm; \"none\" keeps Table 6's, "
      "\"frequency\" scales with f / 15";
  sj["integrity_grand_mean_pct"] = s.grand_mean();
  for (const auto& f : s.factors()) {
    sj["integrity_main_effects"].push_back(
        {{"factor", f.name}, {"levels", f.levels}, {"means", f.means}});
  }
  for (double f : {15.0, 20.0, 25.0}) {
    using Scaling = SeedlingCalibration::FailureScaling;
    sj["damage_factor"].push_back(
        {{"frequency_per_min", f},
         {"factor", s.damage_factor(f, 1.2, 35)},
         {"integrity_pct", s.integrity(f, 1.2, 35)},
         {"factor_none", s.failure_factor(Scaling::none, f, 1.2, 35)},
         {"factor_frequency", s.failure_factor(Scaling::frequency, f, 1.2, 35)}});
  }
  for (const auto& p : s.table()) {
    const auto probs = s.failure_probabilities(p.tray_cells, p.crop, 15, 1.2, 35);
    double fail = 0;
    for (double x : probs) fail += x;
    sj["performance"].push_back({{"tray_cells", p.tray_cells},
                                 {"crop", p.crop},
                                 {"fed", p.fed},
                                 {"published_success_pct", p.published_success_pct},
                                 {"model_success_pct", 100 * (1 - fail)},
                                 {"failure_probabilities", probs}});
  }
  j["assumptions"] = AssumptionLedger::json();
  return j;
}

std::string CalibrationReport::text() {
  const nlohmann::json j = json();
  std::string out;
  out += "Kale: " + j["kale"]["model"].get<std::string>() + "\n";
  out += "  reconciliation: " + j["kale"]["reconciliation"].get<std::string>() + "\n";
  const auto& e = j["kale"]["experiment_effects"];
  out += fmt::format(
      "  experiment effects (logit, against the position figure's): inclination {:+.4f}, finger "
      "speed {:+.4f}; Fisher scoring converged in {} iterations\n",
      e["inclination"].get<double>(), e["finger_speed"].get<double>(),
      j["kale"]["iterations"].get<int>());
  out += fmt::format("  {:<13}{:<12}{:>8}{:>11}{:>10}{:>10}   {:<15}{}\n", "factor", "level",
                     "trials", "published", "fitted", "residual", "binomial 95 %", "fit");
  for (const auto& m : j["kale"]["marginals"]) {
    out += fmt::format("  {:<13}{:<12}{:>8.0f}{:>10.2f}%{:>9.2f}%{:>+9.2f}%   {:<15}{}\n",
                       m["factor"].get<std::string>(), m["level"].get<std::string>(),
                       m["trials"].get<double>(), 100 * m["published"].get<double>(),
                       100 * m["fitted"].get<double>(), 100 * m["residual"].get<double>(),
                       fmt::format("{:.1f}..{:.1f} %", 100 * m["binomial_ci95"][0].get<double>(),
                                   100 * m["binomial_ci95"][1].get<double>()),
                       m["inside"].get<bool>() ? "inside" : "OUTSIDE");
  }
  out += "  failure kinds: " + j["kale"]["failure_kinds"].get<std::string>() + "\n\n";

  const auto& b = j["broccoli"];
  out += fmt::format(
      "Broccoli: reach = {:.4f} + {:.4f} / v s, release = {:.4f} + {:.4f} / v s, pick {:.2f} s\n",
      b["reach_fit"]["a"].get<double>(), b["reach_fit"]["b"].get<double>(),
      b["release_fit"]["a"].get<double>(), b["release_fit"]["b"].get<double>(),
      b["pick_s"].get<double>());
  out += "  time model used by default: " + b["default_time_model"].get<std::string>() + "\n";
  out += fmt::format("  {:>8}{:>12}{:>10}{:>10}{:>16}\n", "v (m/s)", "published", "fitted",
                     "residual", "leave-one-out");
  for (const auto& r : b["timing"]) {
    out += fmt::format("  {:>8.1f}{:>11.2f}s{:>9.2f}s{:>+9.2f}s{:>15.2f}s\n",
                       r["speed_m_s"].get<double>(), r["published_total_s"].get<double>(),
                       r["fitted_total_s"].get<double>(), r["residual_s"].get<double>(),
                       r["leave_one_out_s"].get<double>());
  }
  for (const auto& g : b["groups"]) {
    out += fmt::format(
        "  {:.0f}..{:.0f} mm: {:.0f} of {:.0f} picked ({:.0f} %), {:.0f} % of the heads above 12 "
        "cm\n",
        g["diameter_mm"][0].get<double>(), g["diameter_mm"][1].get<double>(),
        g["successes"].get<double>(), g["picks"].get<double>(), 100 * g["rate"].get<double>(),
        100 * g["height_over_12cm"].get<double>());
  }
  std::string by_speed;
  for (const auto& h : b["height_by_speed"]) {
    by_speed += fmt::format("{}{:.0f} of {:.0f} at {:.1f} m/s", by_speed.empty() ? "" : ", ",
                            h["plants"].get<double>() - h["height_over_12cm"].get<double>(),
                            h["plants"].get<double>(), h["speed_m_s"].get<double>());
  }
  out += fmt::format(
      "  cut at 12 cm or less (a failure): {:.0f} of {:.0f} heads, {:.1f} % (Table 3, and Table 4: "
      "{})\n",
      b["cut_too_low"]["cut_too_low"].get<double>(), b["cut_too_low"]["heads"].get<double>(),
      100 * b["cut_too_low"]["probability"].get<double>(), by_speed);
  for (const auto& a : b["assumptions"]) out += "  assumption: " + a.get<std::string>() + "\n";
  out += "\n";
  const auto& s = j["seedling"];
  out += "Seedlings: integrity main effects (Table 4), grand mean " +
         fmt::format("{:.2f} %\n", s["integrity_grand_mean_pct"].get<double>());
  for (const auto& f : s["integrity_main_effects"]) {
    out +=
        fmt::format("  {:<38} levels {} -> {:.2f} / {:.2f} / {:.2f} %\n",
                    f["factor"].get<std::string>(), f["levels"].dump(), f["means"][0].get<double>(),
                    f["means"][1].get<double>(), f["means"][2].get<double>());
  }
  out += "  assumption: " + s["assumption"].get<std::string>() + "\n";
  for (const auto& d : s["damage_factor"]) {
    out += fmt::format(
        "  {:.0f} plants/min: integrity {:.2f} %, failure factor {:.3f} (none {:.3f}, frequency "
        "{:.3f})\n",
        d["frequency_per_min"].get<double>(), d["integrity_pct"].get<double>(),
        d["factor"].get<double>(), d["factor_none"].get<double>(),
        d["factor_frequency"].get<double>());
  }
  for (const auto& p : s["performance"]) {
    out +=
        fmt::format("  {:>3}-cell {:<9} success {:.2f} % (published {:.2f} %)\n",
                    p["tray_cells"].get<int>(), p["crop"].get<std::string>(),
                    p["model_success_pct"].get<double>(), p["published_success_pct"].get<double>());
  }
  out += '\n';
  out += AssumptionLedger::text();
  return out;
}

namespace {

// Success over the balanced design (every position and inclination alike) at a finger speed:
// one number that two kale fits can be compared by.
double balanced_success(const KaleCalibration& k, double speed) {
  double sum = 0;
  for (std::size_t p = 0; p < KaleCalibration::kPositions; ++p) {
    for (std::size_t i = 0; i < KaleCalibration::kInclinations; ++i) sum += k.success(p, i, speed);
  }
  return sum / double(KaleCalibration::kPositions * KaleCalibration::kInclinations);
}

double seedling_success(const SeedlingCalibration& s, int cells, const std::string& crop) {
  double fail = 0;
  for (double x : s.failure_probabilities(cells, crop, 15, 1.2, 35)) fail += x;
  return 1 - fail;
}

}  // namespace

nlohmann::json CalibrationReport::trials_json(const CalibrationSet& trials) {
  const CalibrationSet paper{TrialData{}};
  const TrialData& data = trials.data();
  nlohmann::json j;
  for (const auto& t : data.replaced())
    j["tables"].push_back({{"table", t.name}, {"file", t.source}});
  if (data.replaces_any("kale")) {
    auto& k = j["kale"];
    const auto& mine = trials.kale().marginals();
    const auto& theirs = paper.kale().marginals();
    for (std::size_t m = 0; m < mine.size(); ++m) {
      const auto ci = BinomialInterval::clopper_pearson(mine[m].calibrated_rate * mine[m].trials,
                                                        mine[m].trials);
      const char* table = mine[m].factor == "position"      ? "kale_grab_success_by_position"
                          : mine[m].factor == "inclination" ? "kale_grab_success_by_inclination"
                                                            : "kale_grab_success_by_finger_speed";
      k["marginals"].push_back(
          {{"factor", mine[m].factor},
           {"from_trials", data.replaces(table)},
           {"level", mine[m].level},
           {"paper_measured", theirs[m].calibrated_rate},
           {"paper_fitted", theirs[m].fitted_rate},
           {"trials", mine[m].trials},
           {"measured", mine[m].calibrated_rate},
           {"fitted", mine[m].fitted_rate},
           {"binomial_ci95", {ci.lower, ci.upper}},
           {"inside", ci.lower <= mine[m].fitted_rate && mine[m].fitted_rate <= ci.upper}});
    }
    for (double v : KaleCalibration::kSpeedLevels) {
      k["balanced_success"].push_back({{"finger_speed_deg_s", v},
                                       {"paper", balanced_success(paper.kale(), v)},
                                       {"trials", balanced_success(trials.kale(), v)}});
    }
  }
  if (data.replaces_any("broccoli")) {
    auto& b = j["broccoli"];
    const auto& mine = trials.broccoli().groups();
    const auto& theirs = paper.broccoli().groups();
    for (std::size_t g = 0; g < mine.size(); ++g) {
      b["groups"].push_back({{"diameter_mm", {mine[g].diameter_min_mm, mine[g].diameter_max_mm}},
                             {"paper_picks", theirs[g].picks},
                             {"paper_successes", theirs[g].successes},
                             {"picks", mine[g].picks},
                             {"successes", mine[g].successes}});
    }
    const auto low = [](const BroccoliCalibration& c) {
      return c.cut_too_low_count() / c.cut_too_low_heads();
    };
    b["cut_too_low"] = {{"paper", low(paper.broccoli())}, {"trials", low(trials.broccoli())}};
  }
  if (data.replaces_any("seedling")) {
    auto& sj = j["seedling"];
    for (const auto& p : trials.seedling().table()) {
      sj["performance"].push_back(
          {{"tray_cells", p.tray_cells},
           {"crop", p.crop},
           {"fed", p.fed},
           {"paper_success", seedling_success(paper.seedling(), p.tray_cells, p.crop)},
           {"success", seedling_success(trials.seedling(), p.tray_cells, p.crop)}});
    }
    for (std::size_t f = 0; f < 3; ++f) {
      sj["integrity_main_effects"].push_back({{"factor", trials.seedling().factors()[f].name},
                                              {"levels", trials.seedling().factors()[f].levels},
                                              {"paper", paper.seedling().factors()[f].means},
                                              {"trials", trials.seedling().factors()[f].means}});
    }
  }
  return j;
}

std::string CalibrationReport::trials_text(const CalibrationSet& trials) {
  const nlohmann::json j = trials_json(trials);
  std::string out = "Your trials, in place of the papers' tables:\n";
  for (const auto& t : j["tables"]) {
    out += fmt::format("  {} <- {}\n", t["table"].get<std::string>(), t["file"].get<std::string>());
  }
  auto pct = [](const nlohmann::json& v) { return 100 * v.get<double>(); };
  if (j.contains("kale")) {
    out += "\nKale grab success, each marginal: paper (measured, fitted) beside yours\n";
    out += fmt::format("  {:<13}{:<12}{:>9}{:>9}{:>8}{:>10}{:>9}   {:<15}{}\n", "factor", "level",
                       "paper", "fitted", "trials", "yours", "fitted", "binomial 95 %", "fit");
    for (const auto& m : j["kale"]["marginals"]) {
      if (!m["from_trials"].get<bool>()) {
        out += fmt::format("  {:<13}{:<12}{:>8.2f}%{:>8.2f}%   (the paper's table: not replaced)\n",
                           m["factor"].get<std::string>(), m["level"].get<std::string>(),
                           pct(m["paper_measured"]), pct(m["paper_fitted"]));
        continue;
      }
      out += fmt::format(
          "  {:<13}{:<12}{:>8.2f}%{:>8.2f}%{:>8.0f}{:>9.2f}%{:>8.2f}%   {:<15}{}\n",
          m["factor"].get<std::string>(), m["level"].get<std::string>(), pct(m["paper_measured"]),
          pct(m["paper_fitted"]), m["trials"].get<double>(), pct(m["measured"]), pct(m["fitted"]),
          fmt::format("{:.1f}..{:.1f} %", pct(m["binomial_ci95"][0]), pct(m["binomial_ci95"][1])),
          m["inside"].get<bool>() ? "inside" : "OUTSIDE");
    }
    out += "  success over every position and inclination alike:";
    for (const auto& b : j["kale"]["balanced_success"]) {
      out += fmt::format(" {:.0f} deg/s {:.2f} % (paper {:.2f} %);",
                         b["finger_speed_deg_s"].get<double>(), pct(b["trials"]), pct(b["paper"]));
    }
    out.back() = '\n';
  }
  if (j.contains("broccoli")) {
    out += "\nBroccoli picking success by diameter: paper beside yours\n";
    for (const auto& g : j["broccoli"]["groups"]) {
      out += fmt::format(
          "  {:.0f}..{:.0f} mm: paper {:.0f} of {:.0f}, yours {:.0f} of {:.0f} "
          "({:.1f} %)\n",
          g["diameter_mm"][0].get<double>(), g["diameter_mm"][1].get<double>(),
          g["paper_successes"].get<double>(), g["paper_picks"].get<double>(),
          g["successes"].get<double>(), g["picks"].get<double>(),
          100 * g["successes"].get<double>() / g["picks"].get<double>());
    }
    out += fmt::format("  cut at 12 cm or less: paper {:.1f} %, yours {:.1f} %\n",
                       pct(j["broccoli"]["cut_too_low"]["paper"]),
                       pct(j["broccoli"]["cut_too_low"]["trials"]));
  }
  if (j.contains("seedling")) {
    out +=
        "\nSeedling transplanting success at 15 plants/min, 1.2 N, 35 mm: paper's model "
        "beside yours\n";
    for (const auto& p : j["seedling"]["performance"]) {
      out += fmt::format("  {:>3}-cell {:<9} paper {:.2f} %, yours {:.2f} % ({:.0f} fed)\n",
                         p["tray_cells"].get<int>(), p["crop"].get<std::string>(),
                         pct(p["paper_success"]), pct(p["success"]), p["fed"].get<double>());
    }
    for (const auto& f : j["seedling"]["integrity_main_effects"]) {
      out += fmt::format(
          "  integrity by {}: paper {:.2f} / {:.2f} / {:.2f} %, yours {:.2f} / "
          "{:.2f} / {:.2f} %\n",
          f["factor"].get<std::string>(), f["paper"][0].get<double>(), f["paper"][1].get<double>(),
          f["paper"][2].get<double>(), f["trials"][0].get<double>(), f["trials"][1].get<double>(),
          f["trials"][2].get<double>());
    }
  }
  return out;
}

}  // namespace cropline::models
