#include "experiments/Comparison.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <optional>
#include <set>

#include <fmt/format.h>

#include "engine/InputError.hpp"
#include "engine/InputUncertainty.hpp"
#include "models/equipment/MachineState.hpp"
#include "models/line/KpiVocabulary.hpp"
#include "scenarios/ReplicationPool.hpp"
#include "scenarios/RunSummary.hpp"
#include "scenarios/ScenarioRunner.hpp"

namespace cropline::experiments {
namespace {

using scenarios::Scenario;
using scenarios::ScenarioRunner;
using ByRun = engine::InputUncertainty::ByRun;
using ByName = std::map<std::string, ByRun>;

// Every KPI's values by run, as the runner reports them.
ByName kpis_by_run(const Scenario& s, const std::vector<models::LineResult>& results) {
  ByName out;
  for (std::uint64_t r = 0; r < results.size(); ++r) {
    for (const auto& [name, v] : ScenarioRunner::kpi_values(s, results[r])) {
      out[name].emplace_back(r, v);
    }
  }
  return out;
}

nlohmann::json comparison_ci_json(const engine::ConfidenceInterval& ci) {
  const bool defined = std::isfinite(ci.half_width);
  return {{"mean", ci.mean},
          {"half_width", defined ? nlohmann::json(ci.half_width) : nlohmann::json()},
          {"ci95", defined ? nlohmann::json::array({ci.lower(), ci.upper()}) : nlohmann::json()}};
}

// As `cropline run` writes a level: mean +- half-width, or the clipped ends where the KPI's
// range cuts the interval.
std::string comparison_cell(const engine::ConfidenceInterval& ci) {
  if (!std::isfinite(ci.half_width)) return fmt::format("{:.6g}", ci.mean);
  if (ci.clipped()) return fmt::format("{:.6g} [{:.3g}, {:.3g}]", ci.mean, ci.lower(), ci.upper());
  return fmt::format("{:.6g} +- {:.3g}", ci.mean, ci.half_width);
}

// A share as a percentage: mean +- half-width, or its clipped ends; a difference signed.
std::string comparison_percent(const engine::ConfidenceInterval& ci, bool difference) {
  const double m = 100 * ci.mean, h = 100 * ci.half_width;
  if (!std::isfinite(h))
    return difference ? fmt::format("{:+.1f} %", m) : fmt::format("{:.1f} %", m);
  if (difference) return fmt::format("{:+.1f} +- {:.1f} %", m, h);
  if (ci.clipped()) {
    return fmt::format("{:.1f} [{:.1f}, {:.1f}] %", m, 100 * ci.lower(), 100 * ci.upper());
  }
  return fmt::format("{:.1f} +- {:.1f} %", m, h);
}

// A difference within rounding of the levels (a time-weighted mean summed in another order)
// is none: an interval must clear zero by more than that.
std::string verdict_of(const engine::ConfidenceInterval& difference, double a, double b) {
  if (!std::isfinite(difference.half_width)) return "one run: no interval";
  const double rounding = 1e-9 * std::max(std::abs(a), std::abs(b));
  if (difference.lower() > rounding) return "B higher";
  if (difference.upper() < -rounding) return "B lower";
  return "no difference found";
}

}  // namespace

std::string Comparison::Row::verdict() const {
  return verdict_of(difference, a.mean, b.mean);
}

std::string Comparison::StateRow::verdict() const {
  return verdict_of(difference, a.mean, b.mean);
}

Comparison Comparison::run(const Scenario& a, Scenario b, unsigned jobs) {
  if (a.run.parameter_uncertainty != b.run.parameter_uncertainty ||
      (a.run.parameter_uncertainty && a.run.outer_draws != b.run.outer_draws)) {
    const auto design = [](const Scenario& s) {
      return s.run.parameter_uncertainty
                 ? fmt::format("draws its calibrated parameters from their posterior ({} draws)",
                               s.run.outer_draws)
                 : std::string("keeps its calibrated parameters at their estimates");
    };
    throw InputError(fmt::format(
        "compare pairs runs of one design: A ('{}') {}, B ('{}') {}; give both the same "
        "[run] parameter_uncertainty and outer_draws",
        a.name, design(a), b.name, design(b)));
  }
  Comparison out;
  out.a = {a.name, a.path};
  out.b = {b.name, b.path};
  out.seed = a.run.seed;
  out.replications = a.run.replications;
  // Only what differs is named.
  std::vector<std::string> given, taken;
  if (b.run.seed != a.run.seed) {
    given.push_back(fmt::format("seed {}", b.run.seed));
    taken.push_back(fmt::format("seed {}", a.run.seed));
  }
  if (b.run.replications != a.run.replications) {
    given.push_back(fmt::format("{} replications", b.run.replications));
    taken.push_back(fmt::format("{} replications", a.run.replications));
  }
  if (!given.empty()) {
    out.notes.push_back(fmt::format(
        "B's [run] gives {}; both run with A's, {}, so that run r of each draws the same random "
        "numbers",
        fmt::join(given, " and "), fmt::join(taken, " and ")));
    b.run.seed = a.run.seed;
    b.run.replications = a.run.replications;
  }
  // Rates compare across windows; counts (completed, items.<sink>) do not.
  if (a.run.window() != b.run.window()) {
    out.notes.push_back(fmt::format(
        "A observes {}, B {}: counts such as completed compare the windows as much as the lines",
        a.run.window(), b.run.window()));
  }
  const std::uint64_t runs = a.run.runs();
  out.runs = runs;
  // Both scenarios' runs on one pool: task i is run i / 2 of A (even) or of B (odd).
  std::vector<models::LineResult> ra(runs), rb(runs);
  scenarios::ReplicationPool(jobs).run<models::LineResult>(
      2 * runs,
      [&](std::size_t i) { return ScenarioRunner::run_replication(i % 2 ? b : a, i / 2); },
      [&](std::size_t i, models::LineResult&& r) { (i % 2 ? rb : ra)[i / 2] = std::move(r); });

  const scenarios::RunSummary sa = ScenarioRunner::summarize(a, ra);
  const scenarios::RunSummary sb = ScenarioRunner::summarize(b, rb);
  const ByName va = kpis_by_run(a, ra), vb = kpis_by_run(b, rb);
  const std::uint64_t draws = a.run.parameter_uncertainty ? a.run.outer_draws : 0;
  const std::string resolution = std::string(models::kpi::resolution) + ".";
  std::set<std::string> in_a;
  for (const auto& k : sa.kpis) {
    in_a.insert(k.name);
    if (k.name.starts_with(resolution)) continue;  // how finely another KPI is resolved
    const auto other = std::find_if(sb.kpis.begin(), sb.kpis.end(),
                                    [&](const auto& kb) { return kb.name == k.name; });
    if (other == sb.kpis.end()) {
      out.only_a.push_back(k.name);
      continue;
    }
    // The runs in which both define the KPI (a mean of nothing is undefined), paired.
    std::map<std::uint64_t, double> of_a(va.at(k.name).begin(), va.at(k.name).end());
    ByRun d;
    for (const auto& [r, v] : vb.at(k.name)) {
      if (const auto it = of_a.find(r); it != of_a.end()) d.emplace_back(r, v - it->second);
    }
    engine::ConfidenceInterval diff = engine::InputUncertainty::mean_interval(d, draws);
    diff = models::KpiVocabulary::resolved(diff, k.name, va);
    diff = models::KpiVocabulary::resolved(diff, k.name, vb);
    std::optional<std::pair<double, double>> given_data;
    if (draws > 0) {
      const engine::InputUncertainty u = engine::InputUncertainty::of(d, draws);
      given_data = std::pair{u.low, u.high};
    }
    out.rows.push_back({k.name, k.ci, other->ci, diff, given_data});
  }
  for (const auto& k : sb.kpis) {
    if (!in_a.contains(k.name) && !k.name.starts_with(resolution)) out.only_b.push_back(k.name);
  }
  // Where each machine both lines have spends its time: which one starves the line in B.
  for (std::size_t m = 0; m < ra.front().machines.size(); ++m) {
    const std::string& name = ra.front().machines[m].name;
    const auto& in_b = rb.front().machines;
    const auto at =
        std::find_if(in_b.begin(), in_b.end(), [&](const auto& x) { return x.name == name; });
    if (at == in_b.end()) continue;
    const std::size_t mb = std::size_t(at - in_b.begin());
    for (std::size_t k = 0; k < models::kMachineStateNames.size(); ++k) {
      ByRun xa, xb, d;
      bool ever = false;
      for (std::uint64_t r = 0; r < runs; ++r) {
        const double sa_r = ra[r].machines[m].shares[k], sb_r = rb[r].machines[mb].shares[k];
        ever = ever || sa_r != 0 || sb_r != 0;
        xa.emplace_back(r, sa_r);
        xb.emplace_back(r, sb_r);
        d.emplace_back(r, sb_r - sa_r);
      }
      if (!ever) continue;
      out.states.push_back({name, models::kMachineStateNames[k],
                            engine::InputUncertainty::mean_interval(xa, draws).within(0.0, 1.0),
                            engine::InputUncertainty::mean_interval(xb, draws).within(0.0, 1.0),
                            engine::InputUncertainty::mean_interval(d, draws)});
    }
  }
  return out;
}

Comparison Comparison::run(const Scenario& a, const Scenario& b,
                           const scenarios::Precision& precision, unsigned jobs) {
  precision.check("the difference ");
  if (a.run.parameter_uncertainty || b.run.parameter_uncertainty) {
    throw InputError(
        "under parameter uncertainty the difference's Monte Carlo interval is over the "
        "posterior draws' means, which more replications at each draw do not bring together; "
        "raise [run] outer_draws instead");
  }
  const std::uint64_t step = precision.first_round(a.run.replications);
  for (std::uint64_t n = step;;) {
    Scenario ta = a, tb = b;
    ta.run.replications = tb.run.replications = n;
    Comparison c = run(ta, tb, jobs);
    const auto row = std::find_if(c.rows.begin(), c.rows.end(),
                                  [&](const Row& r) { return r.kpi == precision.kpi; });
    if (row == c.rows.end()) {
      throw InputError(fmt::format("'{}' is not a KPI that both '{}' and '{}' report",
                                   precision.kpi, a.name, b.name));
    }
    const double hw = row->difference.half_width;
    const bool reached = hw <= precision.half_width;
    if (reached || n >= precision.max_replications) {
      c.target = precision.outcome(reached);
      return c;
    }
    n = precision.next_round(n, step, hw);
  }
}

nlohmann::json Comparison::json() const {
  nlohmann::json kpis = nlohmann::json::object();
  for (const Row& r : rows) {
    kpis[r.kpi] = {{"a", comparison_ci_json(r.a)},
                   {"b", comparison_ci_json(r.b)},
                   {"difference", comparison_ci_json(r.difference)},
                   {"verdict", r.verdict()}};
    if (r.uncertainty) {
      kpis[r.kpi]["difference"]["uncertainty95"] = {r.uncertainty->first, r.uncertainty->second};
    }
  }
  nlohmann::json machines = nlohmann::json::object();
  for (const StateRow& r : states) {
    machines[r.machine][r.state] = {{"a", comparison_ci_json(r.a)},
                                    {"b", comparison_ci_json(r.b)},
                                    {"difference", comparison_ci_json(r.difference)},
                                    {"verdict", r.verdict()}};
  }
  return {{"a", {{"scenario", a.scenario}, {"file", a.file}}},
          {"b", {{"scenario", b.scenario}, {"file", b.file}}},
          {"seed", seed},
          {"replications", replications},
          {"runs", runs},
          {"notes", notes},
          {"target", target ? target->json() : nlohmann::json(nullptr)},
          {"kpis", kpis},
          {"machines", machines},
          {"only_a", only_a},
          {"only_b", only_b}};
}

std::string Comparison::text() const {
  std::string out = fmt::format("A: {} ({})\nB: {} ({})\n", a.scenario, a.file, b.scenario, b.file);
  out += fmt::format(
      "{} runs each, seed {}, paired by run (common random numbers); 95 % intervals, each "
      "KPI's on its own\n",
      runs, seed);
  if (target) out += target->text("the difference in ", replications);

  for (const std::string& n : notes) out += "  NOTE: " + n + "\n";
  std::size_t name_width = 3, a_width = 1, b_width = 1, d_width = 15;
  std::vector<std::string> cells_a, cells_b, cells_d;
  for (const Row& r : rows) {
    name_width = std::max(name_width, r.kpi.size());
    cells_a.push_back(comparison_cell(r.a));
    cells_b.push_back(comparison_cell(r.b));
    cells_d.push_back(
        std::isfinite(r.difference.half_width)
            ? fmt::format("{:+.6g} +- {:.3g}", r.difference.mean, r.difference.half_width)
            : fmt::format("{:+.6g}", r.difference.mean));
    a_width = std::max(a_width, cells_a.back().size());
    b_width = std::max(b_width, cells_b.back().size());
    d_width = std::max(d_width, cells_d.back().size());
  }
  // Under parameter uncertainty, the difference's interval given the calibration data too.
  std::vector<std::string> cells_u;
  std::size_t u_width = 0;
  for (const Row& r : rows) {
    cells_u.push_back(r.uncertainty ? fmt::format("[{:+.6g}, {:+.6g}]", r.uncertainty->first,
                                                  r.uncertainty->second)
                                    : std::string());
    u_width = std::max(u_width, cells_u.back().size());
  }
  const std::string u_title = "given the data";
  if (u_width > 0) u_width = std::max(u_width, u_title.size());
  out += fmt::format("\n  {:<{}}  {:>{}}  {:>{}}  {:>{}}", "KPI", name_width, "A", a_width, "B",
                     b_width, "B - A (paired)", d_width);
  if (u_width > 0) out += fmt::format("  {:>{}}", u_title, u_width);
  out += '\n';
  for (std::size_t i = 0; i < rows.size(); ++i) {
    out += fmt::format("  {:<{}}  {:>{}}  {:>{}}  {:>{}}", rows[i].kpi, name_width, cells_a[i],
                       a_width, cells_b[i], b_width, cells_d[i], d_width);
    if (u_width > 0) out += fmt::format("  {:>{}}", cells_u[i], u_width);
    out += fmt::format("  {}\n", rows[i].verdict());
  }
  if (!states.empty()) {
    std::size_t mw = 7, sa = 1, sb = 1, sd = 14;
    std::vector<std::array<std::string, 3>> cells;
    for (const StateRow& r : states) {
      mw = std::max(mw, r.machine.size() + 1 + r.state.size());
      cells.push_back({comparison_percent(r.a, false), comparison_percent(r.b, false),
                       comparison_percent(r.difference, true)});
      sa = std::max(sa, cells.back()[0].size());
      sb = std::max(sb, cells.back()[1].size());
      sd = std::max(sd, cells.back()[2].size());
    }
    out += fmt::format("\n  {:<{}}  {:>{}}  {:>{}}  {:>{}}\n", "machine", mw, "A", sa, "B", sb,
                       "B - A (paired)", sd);
    for (std::size_t i = 0; i < states.size(); ++i) {
      out += fmt::format("  {:<{}}  {:>{}}  {:>{}}  {:>{}}  {}\n",
                         states[i].machine + " " + states[i].state, mw, cells[i][0], sa,
                         cells[i][1], sb, cells[i][2], sd, states[i].verdict());
    }
  }
  if (!only_a.empty()) out += fmt::format("\n  only A reports: {}\n", fmt::join(only_a, ", "));
  if (!only_b.empty()) {
    out += fmt::format("{}  only B reports: {}\n", only_a.empty() ? "\n" : "",
                       fmt::join(only_b, ", "));
  }
  return out;
}

}  // namespace cropline::experiments
