#include "experiments/Comparison.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <optional>
#include <set>

#include <fmt/format.h>

#include "engine/InputError.hpp"
#include "engine/InputUncertainty.hpp"
#include "models/equipment/MachineState.hpp"
#include "models/line/KpiVocabulary.hpp"
#include "models/line/Limits.hpp"
#include "scenarios/ReplicationPool.hpp"
#include "scenarios/RunSummary.hpp"
#include "scenarios/ScenarioRunner.hpp"
#include "scenarios/WarmupStudy.hpp"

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

// A 95 % interval as `ci95`, as `run` writes it; one at a family's level as `ci` with its
// `level`, so that no key names a level it is not at.
nlohmann::json comparison_ci_json(const engine::ConfidenceInterval& ci) {
  const bool defined = std::isfinite(ci.half_width);
  nlohmann::json out = {
      {"mean", ci.mean},
      {"half_width", defined ? nlohmann::json(ci.half_width) : nlohmann::json()},
      {ci.level == 0.95 ? "ci95" : "ci",
       defined ? nlohmann::json::array({ci.lower(), ci.upper()}) : nlohmann::json()}};
  if (ci.level != 0.95) out["level"] = ci.level;
  return out;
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

// Whether a difference's interval lies wholly above 0 (+1) or below it (-1), or holds it (0).
// A difference within rounding of the levels (a time-weighted mean summed in another order)
// is none: an interval must clear zero by more than that.
int side_of(const engine::ConfidenceInterval& difference, double a, double b) {
  const double rounding = 1e-9 * std::max(std::abs(a), std::abs(b));
  if (difference.lower() > rounding) return 1;
  if (difference.upper() < -rounding) return -1;
  return 0;
}

std::string verdict_of(const engine::ConfidenceInterval& difference, double a, double b,
                       char letter) {
  if (!std::isfinite(difference.half_width)) return "one run: no interval";
  const int side = side_of(difference, a, b);
  if (side > 0) return fmt::format("{} higher", letter);
  if (side < 0) return fmt::format("{} lower", letter);
  return "no difference found";
}

// B set to run as A runs, and what its file said otherwise noted; the rows come later.
Comparison paired(const Scenario& a, Scenario& b, char letter, std::size_t family) {
  if (a.run.parameter_uncertainty != b.run.parameter_uncertainty ||
      (a.run.parameter_uncertainty && a.run.outer_draws != b.run.outer_draws)) {
    const auto design = [](const Scenario& s) {
      return s.run.parameter_uncertainty
                 ? fmt::format("draws its calibrated parameters from their posterior ({} draws)",
                               s.run.outer_draws)
                 : std::string("keeps its calibrated parameters at their estimates");
    };
    throw InputError(fmt::format(
        "compare pairs runs of one design: A ('{}') {}, {} ('{}') {}; give both the same "
        "[run] parameter_uncertainty and outer_draws",
        a.name, design(a), letter, b.name, design(b)));
  }
  Comparison out;
  out.a = {a.name, a.path};
  out.b = {b.name, b.path};
  out.letter = letter;
  out.family = family;
  out.level = engine::ConfidenceInterval::bonferroni_level(family);
  out.seed = a.run.seed;
  out.replications = a.run.replications;
  out.runs = a.run.runs();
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
        "{}'s [run] gives {}; both run with A's, {}, so that run r of each draws the same "
        "random numbers",
        letter, fmt::join(given, " and "), fmt::join(taken, " and ")));
    b.run.seed = a.run.seed;
    b.run.replications = a.run.replications;
  }
  // Rates compare across windows; counts (completed, items.<sink>) do not.
  if (a.run.window() != b.run.window()) {
    out.notes.push_back(fmt::format(
        "A observes {}, {} {}: counts such as completed compare the windows as much as the "
        "lines",
        a.run.window(), letter, b.run.window()));
  }
  return out;
}

// One line's runs as a family reads them: its summary and its KPIs by run, made once however
// many alternatives it is paired with.
struct LineRuns {
  const std::vector<models::LineResult>& results;
  scenarios::RunSummary summary;
  ByName values;
};

// The rows from both lines' runs, run r of each paired; each difference at `out.level`.
void tabulate(Comparison& out, const LineRuns& la, const LineRuns& lb, std::uint64_t draws) {
  const std::vector<models::LineResult>&ra = la.results, &rb = lb.results;
  const scenarios::RunSummary &sa = la.summary, &sb = lb.summary;
  const ByName &va = la.values, &vb = lb.values;
  const double level = out.level;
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
    engine::ConfidenceInterval diff = engine::InputUncertainty::mean_interval(d, draws, level);
    diff = models::KpiVocabulary::resolved(diff, k.name, va);
    diff = models::KpiVocabulary::resolved(diff, k.name, vb);
    std::optional<std::pair<double, double>> given_data;
    if (draws > 0) {
      const engine::InputUncertainty u =
          engine::InputUncertainty::of(d, draws, -std::numeric_limits<double>::infinity(),
                                       std::numeric_limits<double>::infinity(), level);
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
      for (std::uint64_t r = 0; r < ra.size(); ++r) {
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
                            engine::InputUncertainty::mean_interval(d, draws, level)});
    }
  }
}

// "each KPI's on its own", and for a family the level of its differences.
std::string levels_line(const Comparison& c) {
  if (c.family == 1) return "95 % intervals, each KPI's on its own";
  return fmt::format(
      "95 % intervals of the levels, each KPI's on its own; {:.4g} % of each difference, so "
      "that a KPI's {} differences from A hold together at 95 % (Bonferroni)",
      100 * c.level, c.family);
}

// A family holds every line's runs until it is tabulated: at most what two lines at the
// replication limit hold, so that more alternatives never hold more than a pair may.
void check_held(std::size_t alternatives, std::uint64_t runs) {
  const std::uint64_t most = 2 * static_cast<std::uint64_t>(models::Limits::kReplications);
  const std::uint64_t held = (alternatives + 1) * runs;
  if (held > most) {
    throw InputError(fmt::format(
        "compare of {} lines at {} runs each would hold {} runs at once; at most {} (two lines "
        "at the replication limit): fewer alternatives or replications",
        alternatives + 1, runs, held, most));
  }
}

// The components of every line of a family together: each run of each is held.
std::uint64_t components_of(const Scenario& a, const std::vector<Scenario>& alternatives) {
  std::uint64_t n = a.line.components.size();
  for (const Scenario& s : alternatives) n += s.line.components.size();
  return n;
}

// Which line of a family is highest in each KPI that every line reports, and whether clearly:
// its paired difference from each other line, at the family's level and widened as a row's
// difference is, clears 0. The same in every member's row of the KPI.
void rank(std::vector<Comparison>& family, const std::vector<LineRuns>& lines,
          std::uint64_t draws) {
  const double level = family.front().level;
  for (const Comparison::Row& row : family.front().rows) {
    const std::string& kpi = row.kpi;
    if (!std::all_of(lines.begin(), lines.end(),
                     [&](const LineRuns& l) { return l.values.contains(kpi); })) {
      continue;
    }
    std::vector<std::map<std::uint64_t, double>> by_run;
    std::vector<double> means;
    for (const LineRuns& l : lines) {
      const ByRun& v = l.values.at(kpi);
      by_run.emplace_back(v.begin(), v.end());
      double sum = 0;
      for (const auto& [r, x] : v) sum += x;
      means.push_back(v.empty() ? -std::numeric_limits<double>::infinity()
                                : sum / double(v.size()));
    }
    const std::size_t best =
        std::size_t(std::max_element(means.begin(), means.end()) - means.begin());
    bool clearly = true;
    for (std::size_t j = 0; j < lines.size() && clearly; ++j) {
      if (j == best) continue;
      ByRun d;
      for (const auto& [r, x] : by_run[best]) {
        if (const auto it = by_run[j].find(r); it != by_run[j].end()) {
          d.emplace_back(r, x - it->second);
        }
      }
      engine::ConfidenceInterval diff = engine::InputUncertainty::mean_interval(d, draws, level);
      diff = models::KpiVocabulary::resolved(diff, kpi, lines[best].values);
      diff = models::KpiVocabulary::resolved(diff, kpi, lines[j].values);
      clearly = std::isfinite(diff.half_width) && side_of(diff, means[best], means[j]) > 0;
    }
    for (Comparison& c : family) {
      for (Comparison::Row& r : c.rows) {
        if (r.kpi != kpi) continue;
        r.highest = best == 0 ? 'A' : family[best - 1].letter;
        r.clearly = clearly;
      }
    }
  }
}

// A against each alternative at A's replications. `results` holds each line's runs, A's
// first, from an earlier round of fewer replications or from none: only the runs after those
// are run, since run r is the same run however many are run. Each line's runs are measured
// in the intervals its warm-up is checked in at `most_runs` runs of every line (none where it
// cannot be), so that every round's are alike.
std::vector<Comparison> family_of(const Scenario& a, std::vector<Scenario>& alternatives,
                                  std::vector<std::vector<models::LineResult>>& results,
                                  unsigned jobs, const Comparison::Progress& progress,
                                  std::uint64_t most_runs) {
  const std::size_t k = alternatives.size();
  if (k == 0 || k > Comparison::kMaxAlternatives) {
    throw InputError(fmt::format("compare takes 1 to {} alternatives to A (B to Z), got {}",
                                 Comparison::kMaxAlternatives, k));
  }
  const std::uint64_t runs = a.run.runs();
  check_held(k, runs);
  ScenarioRunner::check_held(components_of(a, alternatives), runs);
  std::vector<Comparison> out;
  for (std::size_t j = 0; j < k; ++j) {
    out.push_back(paired(a, alternatives[j], static_cast<char>('B' + j), k));
  }
  const std::size_t lines = k + 1;
  std::vector<std::uint32_t> intervals;
  for (std::size_t l = 0; l < lines; ++l) {
    // Counted over every line, so that the family holds no more intervals than one run does.
    intervals.push_back(scenarios::WarmupStudy::check_intervals(l == 0 ? a : alternatives[l - 1],
                                                                most_runs * lines));
  }
  results.resize(lines);
  const std::uint64_t have = results[0].size();
  for (auto& r : results) r.resize(runs);
  // Every line's new runs on one pool: task i is run have + i / (k + 1) of A (i % (k + 1) =
  // 0) or of alternative i % (k + 1) - 1.
  scenarios::ReplicationPool(jobs).run<models::LineResult>(
      lines * (runs - have),
      [&](std::size_t i) {
        const std::size_t line = i % lines;
        return ScenarioRunner::run_replication(line == 0 ? a : alternatives[line - 1],
                                               have + i / lines, nullptr,
                                               models::ParameterGroups::all(), intervals[line]);
      },
      [&, done = lines * have](std::size_t i, models::LineResult&& r) mutable {
        results[i % lines][have + i / lines] = std::move(r);
        if (progress) progress(++done, lines * runs);
      });
  std::vector<LineRuns> read;
  for (std::size_t l = 0; l < lines; ++l) {
    const Scenario& s = l == 0 ? a : alternatives[l - 1];
    read.push_back(
        {results[l], ScenarioRunner::summarize(s, results[l]), kpis_by_run(s, results[l])});
  }
  // A warm-up that leaves part of the start-up in a line's window biases its side of every
  // difference; common random numbers cancel it only as far as both lines start alike.
  for (std::size_t l = 0; l < lines; ++l) {
    const auto& warmup = read[l].summary.warmup;
    const auto warning = warmup ? warmup->warning() : std::nullopt;
    if (!warning) continue;
    for (std::size_t j = 0; j < k; ++j) {
      if (l == 0 || l == j + 1) {
        out[j].notes.push_back(fmt::format("{}: {}", static_cast<char>('A' + l), *warning));
      }
    }
  }
  const std::uint64_t draws = a.run.parameter_uncertainty ? a.run.outer_draws : 0;
  for (std::size_t j = 0; j < k; ++j) tabulate(out[j], read[0], read[j + 1], draws);
  if (k > 1) rank(out, read, draws);
  return out;
}

// Every KPI's difference from A for each alternative side by side, each with its verdict in
// a word, before each alternative's tables in full: which of several is best is read across.
std::string family_summary(const std::vector<Comparison>& family) {
  // A's order of KPIs: each alternative's rows are in it, so a KPI that an earlier one lacks
  // goes in after the one before it in this alternative's rows.
  std::vector<std::string> kpis;
  std::map<std::string, std::string> level;
  for (const Comparison& c : family) {
    std::size_t next = 0;
    for (const Comparison::Row& r : c.rows) {
      const auto at = std::find(kpis.begin(), kpis.end(), r.kpi);
      if (at != kpis.end()) {
        next = std::size_t(at - kpis.begin()) + 1;
        continue;
      }
      kpis.insert(kpis.begin() + std::ptrdiff_t(next++), r.kpi);
      level[r.kpi] = r.a.text();
    }
  }
  std::size_t name_width = 3, a_width = 1;
  for (const std::string& k : kpis) {
    name_width = std::max(name_width, k.size());
    a_width = std::max(a_width, level[k].size());
  }
  // cells[j][k]: alternative j's difference in KPI k, blank where it does not report it.
  std::vector<std::vector<std::string>> cells(family.size());
  std::vector<std::size_t> widths(family.size());
  for (std::size_t j = 0; j < family.size(); ++j) {
    const Comparison& c = family[j];
    for (const std::string& k : kpis) {
      const auto r = std::find_if(c.rows.begin(), c.rows.end(),
                                  [&](const Comparison::Row& x) { return x.kpi == k; });
      std::string cell;
      if (r != c.rows.end()) {
        const std::string verdict = r->verdict(c.letter);
        const std::string word = verdict.ends_with(" higher")  ? "higher"
                                 : verdict.ends_with(" lower") ? "lower"
                                 : verdict.starts_with("no ")  ? "-"
                                                               : "?";
        cell = std::isfinite(r->difference.half_width)
                   ? fmt::format("{:+.6g} +- {:.3g} {}", r->difference.mean,
                                 r->difference.half_width, word)
                   : fmt::format("{:+.6g} {}", r->difference.mean, word);
      }
      cells[j].push_back(cell);
    }
    widths[j] = fmt::format("{} - A", c.letter).size();
    for (const std::string& cell : cells[j]) widths[j] = std::max(widths[j], cell.size());
  }
  // The line highest in each KPI, with '?' where another is within the noise of it.
  std::map<std::string, std::string> highest;
  for (const Comparison& c : family) {
    for (const Comparison::Row& r : c.rows) {
      if (r.highest != 0) highest[r.kpi] = fmt::format("{}{}", r.highest, r.clearly ? "" : "?");
    }
  }
  std::string out = fmt::format("\n  {:<{}}  {:>{}}", "KPI", name_width, "A", a_width);
  for (std::size_t j = 0; j < family.size(); ++j) {
    out += fmt::format("  {:>{}}", fmt::format("{} - A", family[j].letter), widths[j]);
  }
  out += "  highest\n";
  for (std::size_t k = 0; k < kpis.size(); ++k) {
    std::string line =
        fmt::format("  {:<{}}  {:>{}}", kpis[k], name_width, level[kpis[k]], a_width);
    for (std::size_t j = 0; j < family.size(); ++j) {
      line += fmt::format("  {:>{}}", cells[j][k], widths[j]);
    }
    if (const auto it = highest.find(kpis[k]); it != highest.end()) {
      line += fmt::format("  {:>7}", it->second);
    }
    line.erase(line.find_last_not_of(' ') + 1);  // no blank cells at the end
    out += line + '\n';
  }
  return out +
         "  (higher, lower: the difference's interval excludes 0; -: no difference found; "
         "highest: the line with the highest mean, ? where another line is within the noise "
         "of it; paired by run)\n";
}

}  // namespace

std::string Comparison::Row::verdict(char letter) const {
  return verdict_of(difference, a.mean, b.mean, letter);
}

std::string Comparison::StateRow::verdict(char letter) const {
  return verdict_of(difference, a.mean, b.mean, letter);
}

Comparison Comparison::run(const Scenario& a, Scenario b, unsigned jobs) {
  std::vector<Scenario> alternatives;
  alternatives.push_back(std::move(b));
  return std::move(run(a, std::move(alternatives), jobs).front());
}

std::vector<Comparison> Comparison::run(const Scenario& a, std::vector<Scenario> alternatives,
                                        unsigned jobs, const Progress& progress) {
  std::vector<std::vector<models::LineResult>> results;
  return family_of(a, alternatives, results, jobs, progress, a.run.runs());
}

Comparison Comparison::run(const Scenario& a, const Scenario& b,
                           const scenarios::Precision& precision, unsigned jobs) {
  return std::move(run(a, std::vector<Scenario>{b}, precision, jobs).front());
}

std::vector<Comparison> Comparison::run(const Scenario& a,
                                        const std::vector<Scenario>& alternatives,
                                        const scenarios::Precision& precision, unsigned jobs,
                                        const Progress& progress) {
  precision.check("the difference ");
  const bool uncertain = std::any_of(alternatives.begin(), alternatives.end(),
                                     [](const auto& s) { return s.run.parameter_uncertainty; });
  if (a.run.parameter_uncertainty || uncertain) {
    throw InputError(
        "under parameter uncertainty the difference's Monte Carlo interval is over the "
        "posterior draws' means, which more replications at each draw do not bring together; "
        "raise [run] outer_draws instead");
  }
  check_held(alternatives.size(), precision.max_replications);
  ScenarioRunner::check_held(components_of(a, alternatives), precision.max_replications);
  const std::uint64_t step = precision.first_round(a.run.replications);
  std::vector<std::vector<models::LineResult>> results;  // kept from round to round
  for (std::uint64_t n = step;;) {
    Scenario ta = a;
    ta.run.replications = n;
    std::vector<Scenario> tb = alternatives;
    for (Scenario& s : tb) s.run.replications = n;
    std::vector<Comparison> family =
        family_of(ta, tb, results, jobs, progress, precision.max_replications);
    double widest = 0;  // the half-width of the difference from A, the widest of the family
    for (std::size_t j = 0; j < family.size(); ++j) {
      const auto& rows = family[j].rows;
      const auto row = std::find_if(rows.begin(), rows.end(),
                                    [&](const Row& r) { return r.kpi == precision.kpi; });
      if (row == rows.end()) {
        throw InputError(fmt::format("'{}' is not a KPI that both '{}' and '{}' report",
                                     precision.kpi, a.name, alternatives[j].name));
      }
      // NaN (one run) is never within a target.
      const double hw = row->difference.half_width;
      widest = std::isnan(widest) || std::isnan(hw) ? std::numeric_limits<double>::quiet_NaN()
                                                    : std::max(widest, hw);
    }
    const bool reached = widest <= precision.half_width;
    if (reached || n >= precision.max_replications) {
      for (Comparison& c : family) c.target = precision.outcome(reached);
      return family;
    }
    n = precision.next_round(n, step, widest, family.front().level);
  }
}

nlohmann::json Comparison::json() const {
  nlohmann::json kpis = nlohmann::json::object();
  for (const Row& r : rows) {
    kpis[r.kpi] = {{"a", comparison_ci_json(r.a)},
                   {"b", comparison_ci_json(r.b)},
                   {"difference", comparison_ci_json(r.difference)},
                   {"verdict", r.verdict(letter)}};
    if (r.highest != 0) {
      kpis[r.kpi]["highest"] = {{"line", std::string(1, r.highest)}, {"clearly", r.clearly}};
    }
    if (r.uncertainty) {
      kpis[r.kpi]["difference"][level == 0.95 ? "uncertainty95" : "uncertainty"] = {
          r.uncertainty->first, r.uncertainty->second};
    }
  }
  nlohmann::json machines = nlohmann::json::object();
  for (const StateRow& r : states) {
    machines[r.machine][r.state] = {{"a", comparison_ci_json(r.a)},
                                    {"b", comparison_ci_json(r.b)},
                                    {"difference", comparison_ci_json(r.difference)},
                                    {"verdict", r.verdict(letter)}};
  }
  return {{"a", {{"scenario", a.scenario}, {"file", a.file}}},
          {"b", {{"scenario", b.scenario}, {"file", b.file}, {"letter", std::string(1, letter)}}},
          {"seed", seed},
          {"replications", replications},
          {"runs", runs},
          {"level", level},
          {"family", family},
          {"notes", notes},
          {"target", target ? target->json() : nlohmann::json(nullptr)},
          {"kpis", kpis},
          {"machines", machines},
          {"only_a", only_a},
          {"only_b", only_b}};
}

std::string Comparison::text() const {
  std::string out =
      fmt::format("A: {} ({})\n{}: {} ({})\n", a.scenario, a.file, letter, b.scenario, b.file);
  out += fmt::format("{} runs each, seed {}, paired by run (common random numbers); {}\n", runs,
                     seed, levels_line(*this));
  if (target) out += target->text("the difference in ", replications);
  return out + tables();
}

std::string Comparison::tables() const {
  std::string out;
  const std::string b_title(1, letter), d_title = fmt::format("{} - A (paired)", letter);
  for (const std::string& n : notes) out += "  NOTE: " + n + "\n";
  std::size_t name_width = 3, a_width = 1, b_width = 1, d_width = d_title.size();
  std::vector<std::string> cells_a, cells_b, cells_d;
  for (const Row& r : rows) {
    name_width = std::max(name_width, r.kpi.size());
    cells_a.push_back(r.a.text());
    cells_b.push_back(r.b.text());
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
  out += fmt::format("\n  {:<{}}  {:>{}}  {:>{}}  {:>{}}", "KPI", name_width, "A", a_width, b_title,
                     b_width, d_title, d_width);
  if (u_width > 0) out += fmt::format("  {:>{}}", u_title, u_width);
  out += '\n';
  for (std::size_t i = 0; i < rows.size(); ++i) {
    out += fmt::format("  {:<{}}  {:>{}}  {:>{}}  {:>{}}", rows[i].kpi, name_width, cells_a[i],
                       a_width, cells_b[i], b_width, cells_d[i], d_width);
    if (u_width > 0) out += fmt::format("  {:>{}}", cells_u[i], u_width);
    out += fmt::format("  {}\n", rows[i].verdict(letter));
  }
  if (!states.empty()) {
    std::size_t mw = 7, sa = 1, sb = 1, sd = d_title.size();
    std::vector<std::array<std::string, 3>> cells;
    for (const StateRow& r : states) {
      mw = std::max(mw, r.machine.size() + 1 + r.state.size());
      cells.push_back({comparison_percent(r.a, false), comparison_percent(r.b, false),
                       comparison_percent(r.difference, true)});
      sa = std::max(sa, cells.back()[0].size());
      sb = std::max(sb, cells.back()[1].size());
      sd = std::max(sd, cells.back()[2].size());
    }
    out += fmt::format("\n  {:<{}}  {:>{}}  {:>{}}  {:>{}}\n", "machine", mw, "A", sa, b_title, sb,
                       d_title, sd);
    for (std::size_t i = 0; i < states.size(); ++i) {
      out += fmt::format("  {:<{}}  {:>{}}  {:>{}}  {:>{}}  {}\n",
                         states[i].machine + " " + states[i].state, mw, cells[i][0], sa,
                         cells[i][1], sb, cells[i][2], sd, states[i].verdict(letter));
    }
  }
  if (!only_a.empty()) out += fmt::format("\n  only A reports: {}\n", fmt::join(only_a, ", "));
  if (!only_b.empty()) {
    out += fmt::format("{}  only {} reports: {}\n", only_a.empty() ? "\n" : "", letter,
                       fmt::join(only_b, ", "));
  }
  return out;
}

nlohmann::json Comparison::json(const std::vector<Comparison>& family) {
  if (family.size() == 1) return family.front().json();
  const Comparison& first = family.front();
  nlohmann::json alternatives = nlohmann::json::array(), comparisons = nlohmann::json::array();
  for (const Comparison& c : family) {
    alternatives.push_back(
        {{"letter", std::string(1, c.letter)}, {"scenario", c.b.scenario}, {"file", c.b.file}});
    comparisons.push_back(c.json());
  }
  return {{"a", {{"scenario", first.a.scenario}, {"file", first.a.file}}},
          {"alternatives", alternatives},
          {"seed", first.seed},
          {"replications", first.replications},
          {"runs", first.runs},
          {"family_level", 0.95},
          {"level", first.level},
          {"target", first.target ? first.target->json() : nlohmann::json(nullptr)},
          {"comparisons", comparisons}};
}

std::string Comparison::text(const std::vector<Comparison>& family) {
  if (family.size() == 1) return family.front().text();
  const Comparison& first = family.front();
  std::string out = fmt::format("A: {} ({})\n", first.a.scenario, first.a.file);
  for (const Comparison& c : family) {
    out += fmt::format("{}: {} ({})\n", c.letter, c.b.scenario, c.b.file);
  }
  out += fmt::format(
      "{} alternatives to A, {} runs each, seed {}, paired by run (common random numbers)\n"
      "{}\n",
      family.size(), first.runs, first.seed, levels_line(first));
  if (first.target) out += first.target->text("every difference in ", first.replications);
  out += family_summary(family);
  for (const Comparison& c : family) {
    out += fmt::format("\n{} against A\n", c.letter);
    out += c.tables();
  }
  return out;
}

}  // namespace cropline::experiments
