#include "experiments/Optimizer.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <ranges>
#include <stdexcept>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "engine/InputError.hpp"
#include "scenarios/ReplicationPool.hpp"
#include "scenarios/ScenarioError.hpp"
#include "scenarios/ScenarioLoader.hpp"
#include "scenarios/ScenarioRunner.hpp"
#include "scenarios/Suggestion.hpp"
#include "scenarios/TomlText.hpp"

namespace cropline::experiments {
namespace {

using scenarios::Scenario;
using scenarios::ScenarioLoader;
using scenarios::ScenarioRunner;

namespace fs = std::filesystem;

bool meets(const Optimizer::Constraint& c, double v) {
  return c.at_least ? v >= c.bound : v <= c.bound;
}

// Whether the whole interval meets the bound, or the whole misses it.
bool settled(const Optimizer::Constraint& c, const engine::ConfidenceInterval& ci) {
  return meets(c, ci.lower()) == meets(c, ci.upper());
}

// "ok" (met, and every interval says so), "violates" (a constraint missed, and its interval
// says so), or "unsure": a mean within the noise of its bound decides nothing yet.
std::string standing(const Optimizer::Candidate& c) {
  if (!c.settled) return "unsure";
  return c.feasible ? "ok" : "violates";
}

std::string values_of(const Optimizer::Candidate& c) {
  std::string out;
  for (const auto& [path, v] : c.values)
    out += fmt::format("{}{}={}", out.empty() ? "" : " ", path, v);
  return out;
}

}  // namespace

Optimizer::Constraint Optimizer::parse_constraint(const std::string& text) {
  for (const auto& [op, at_least] : {std::pair{">=", true}, std::pair{"<=", false}}) {
    const auto at = text.find(op);
    if (at == std::string::npos || at == 0) continue;
    try {
      std::size_t used = 0;
      const std::string number = text.substr(at + 2);
      const double bound = std::stod(number, &used);
      if (used == number.size() && std::isfinite(bound)) {
        const std::string kpi = text.substr(0, at);
        if (!models::KpiVocabulary::find(kpi)) {
          const auto guess = scenarios::Suggestion::closest(kpi, models::KpiVocabulary::names());
          throw InputError(fmt::format("--constraint: unknown KPI '{}'{}", kpi,
                                       guess ? fmt::format("; did you mean '{}'?", *guess) : ""));
        }
        return {kpi, at_least, bound};
      }
    } catch (const std::invalid_argument&) {  // from std::stod: not a number
    } catch (const std::out_of_range&) {
    }
  }
  throw InputError(fmt::format(
      "--constraint takes KPI>=NUMBER or KPI<=NUMBER, such as success_rate>=0.95; got '{}'", text));
}

Optimizer::Variable Optimizer::parse_variable(const std::string& text) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0 || eq + 1 == text.size()) {
    throw InputError(fmt::format(
        "--vary takes PATH=VALUES, such as component.harvester.grippers=1,2,4,8; got '{}'", text));
  }
  return {text.substr(0, eq), text.substr(eq + 1)};
}

Optimizer::Cost Optimizer::parse_cost(const std::string& text) {
  const auto eq = text.find('=');
  if (eq != std::string::npos && eq > 0) {
    const std::string number = text.substr(eq + 1);
    char* end = nullptr;
    const double x = std::strtod(number.c_str(), &end);
    if (!number.empty() && end == number.c_str() + number.size() && std::isfinite(x)) {
      return {text.substr(0, eq), x};
    }
  }
  throw InputError(fmt::format(
      "--cost takes PATH=NUMBER, the objective's units a unit of the variable costs, such as "
      "component.pots.capacity=0.5; got '{}'",
      text));
}

std::string Optimizer::toml_values(const std::string& values) {
  // The values at the top level: commas inside quotes or brackets belong to one value.
  std::vector<std::string> parts(1);
  int depth = 0;
  char quote = 0;
  for (std::size_t i = 0; i < values.size(); ++i) {
    const char c = values[i];
    if (quote) {
      if (c == '\\' && quote == '"' && i + 1 < values.size()) {
        parts.back() += c;
        parts.back() += values[++i];
        continue;
      }
      if (c == quote) quote = 0;
    } else if (c == '"' || c == '\'') {
      quote = c;
    } else if (c == '[' || c == '{') {
      ++depth;
    } else if ((c == ']' || c == '}') && depth > 0) {
      --depth;
    } else if (c == ',' && depth == 0) {
      parts.emplace_back();
      continue;
    }
    parts.back() += c;
  }
  std::string out;
  for (std::string& part : parts) {
    const auto first = part.find_first_not_of(" \t");
    const auto last = part.find_last_not_of(" \t");
    part = first == std::string::npos ? std::string() : part.substr(first, last - first + 1);
    bool value = !part.empty();
    if (value) {
      try {
        // One value, and nothing else (a line break could bring in more keys).
        value = scenarios::TomlText::parse("v = " + part, "--vary").size() == 1;
      } catch (const scenarios::ScenarioError&) {
        value = false;
      }
    }
    if (!out.empty()) out += ", ";
    // An empty part stays empty, for the sweep to refuse where the user wrote it.
    out += value || part.empty() ? part
                                 : nlohmann::json(part).dump(
                                       -1, ' ', false, nlohmann::json::error_handler_t::replace);
  }
  return out;
}

Sweep Optimizer::candidates(const std::string& scenario_path,
                            const std::vector<Variable>& variables, std::uint64_t replications) {
  const Scenario base = ScenarioLoader::load_file(scenario_path);
  std::string text = fmt::format(
      "[sweep]\nname = \"--vary\"\nseed = {}\nreplications = {}\n\n[[study]]\nname = "
      "\"candidates\"\nbase = {}\n",
      base.run.seed, replications,
      nlohmann::json(fs::path(scenario_path).filename().string()).dump());
  // Where each variable's lines start, so that a problem in them is told at its --vary.
  std::vector<std::size_t> first_line;
  for (const Variable& v : variables) {
    first_line.push_back(std::size_t(std::count(text.begin(), text.end(), '\n')) + 1);
    text += fmt::format("[[study.parameter]]\npath = {}\n", nlohmann::json(v.path).dump());
    text += !v.values.empty() && v.values.front() == '{'
                ? fmt::format("range = {}\n", v.values)
                : fmt::format("values = [{}]\n", toml_values(v.values));
  }
  const std::string dir = fs::path(scenario_path).parent_path().string();
  try {
    return Sweep::load_string(text, "--vary", dir.empty() ? "." : dir);
  } catch (const scenarios::ScenarioError& e) {
    std::string what;
    for (const scenarios::Diagnostic& d : e.diagnostics()) {
      if (!what.empty()) what += "\n";
      if (d.file != "--vary") {  // in the scenario itself
        what += d.to_string();
        continue;
      }
      const auto after = std::upper_bound(first_line.begin(), first_line.end(), d.line);
      if (after == first_line.begin()) {
        what += fmt::format("--vary: {}", scenarios::Diagnostic::printable(d.message));
        continue;
      }
      const Variable& v = variables[std::size_t(after - first_line.begin()) - 1];
      what += fmt::format("--vary '{}={}': {}", scenarios::Diagnostic::printable(v.path),
                          scenarios::Diagnostic::printable(v.values),
                          scenarios::Diagnostic::printable(d.message));
    }
    throw InputError(what);
  }
}

Optimizer::Result Optimizer::run(const Spec& spec) {
  if (spec.variables.empty()) {
    throw InputError("optimize needs at least one decision variable (--vary)");
  }
  for (const Cost& cost : spec.costs) {
    if (std::none_of(spec.variables.begin(), spec.variables.end(),
                     [&](const Variable& v) { return v.path == cost.path; })) {
      throw InputError(
          fmt::format("--cost {}: not a decision variable (give it with --vary)", cost.path));
    }
  }
  if (spec.screening_replications < 2 || spec.final_replications < spec.screening_replications) {
    throw InputError(
        "optimize needs at least 2 screening replications and no fewer confirming ones");
  }
  const Sweep sweep = candidates(spec.scenario_path, spec.variables, spec.screening_replications);

  Result out;
  const std::string goal = spec.costs.empty() ? spec.objective : "net_" + spec.objective;
  out.objective = goal;
  out.constraints = spec.constraints;
  if (!spec.constraints.empty()) out.quality = spec.constraints.front().kpi;
  // Runs candidates up to n replications each, all on the pool at once; what a candidate
  // already has is not run again, as replication r is the same run whenever it is made
  // (common random numbers).
  const scenarios::ReplicationPool pool(spec.jobs);
  using Values = std::vector<std::pair<std::string, double>>;
  auto extend = [&](const std::vector<std::size_t>& which, std::uint64_t n) {
    std::vector<std::pair<std::size_t, std::uint64_t>> tasks;
    for (const std::size_t i : which) {
      for (std::uint64_t r = out.candidates[i].replications; r < n; ++r) tasks.emplace_back(i, r);
    }
    std::vector<Values> values(tasks.size());
    pool.run<Values>(
        tasks.size(),
        [&](std::size_t k) {
          const Scenario& sc = sweep.points[tasks[k].first].scenario;
          return ScenarioRunner::kpi_values(sc,
                                            ScenarioRunner::run_replication(sc, tasks[k].second));
        },
        [&](std::size_t k, Values&& v) { values[k] = std::move(v); });
    for (std::size_t k = 0; k < tasks.size(); ++k) {
      for (const auto& [name, v] : values[k])
        out.candidates[tasks[k].first].samples[name].push_back(v);
    }
    for (const std::size_t i : which) {
      Candidate& c = out.candidates[i];
      c.replications = n;
      if (!spec.costs.empty() && c.samples.contains(spec.objective)) {
        // The objective less the cost, replication by replication: the cost is the same in
        // every replication, so the net values keep the pairing of common random numbers.
        std::vector<double>& net = c.samples[goal];
        net.clear();
        for (const double x : c.samples.at(spec.objective)) net.push_back(x - c.cost);
      }
      c.kpis.clear();
      for (const auto& [name, v] : c.samples)
        c.kpis[name] = engine::ConfidenceInterval::student_t(v);
      auto require = [&](const std::string& k) {
        if (!c.kpis.contains(k)) {
          throw InputError(fmt::format("the scenario reports no KPI '{}'; it has {}", k,
                                       fmt::join(std::views::keys(c.kpis), ", ")));
        }
      };
      require(spec.objective);
      require(goal);
      for (const Constraint& con : spec.constraints) require(con.kpi);
      c.feasible =
          std::all_of(spec.constraints.begin(), spec.constraints.end(),
                      [&](const Constraint& con) { return meets(con, c.kpis[con.kpi].mean); });
      // Settled: every interval meets its bound, or one misses its bound wholly.
      const auto sure_miss = [&](const Constraint& con) {
        return settled(con, c.kpis[con.kpi]) && !meets(con, c.kpis[con.kpi].mean);
      };
      c.settled =
          std::any_of(spec.constraints.begin(), spec.constraints.end(), sure_miss) ||
          std::all_of(spec.constraints.begin(), spec.constraints.end(), [&](const Constraint& con) {
            return settled(con, c.kpis[con.kpi]) && meets(con, c.kpis[con.kpi].mean);
          });
    }
  };
  std::vector<std::size_t> all;
  for (const SweepPoint& p : sweep.points) {
    Candidate c;
    c.values = p.values;
    for (const Cost& cost : spec.costs) {
      const std::string& v = c.values.at(cost.path);
      char* end = nullptr;
      const double x = std::strtod(v.c_str(), &end);
      if (end == v.c_str()) {
        throw InputError(fmt::format("--cost {}: the value '{}' is not a number", cost.path, v));
      }
      c.cost += cost.per_unit * x;
    }
    all.push_back(out.candidates.size());
    out.candidates.push_back(std::move(c));
  }
  extend(all, spec.screening_replications);
  // Confirm the most promising feasible candidates with more replications.
  std::vector<std::size_t> order(out.candidates.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  auto objective = [&](std::size_t i) { return out.candidates[i].kpis.at(goal).mean; };
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return objective(a) > objective(b); });
  std::vector<std::size_t> confirmed;
  for (const std::size_t i : order) {
    if (confirmed.size() == spec.keep) break;
    const Candidate& c = out.candidates[i];
    if (!c.feasible && c.settled) continue;  // misses a bound beyond the screening's noise
    out.candidates[i].confirmed = true;
    confirmed.push_back(i);
  }
  extend(confirmed, spec.final_replications);
  std::stable_sort(confirmed.begin(), confirmed.end(),
                   [&](std::size_t a, std::size_t b) { return objective(a) > objective(b); });
  std::erase_if(confirmed, [&](std::size_t i) { return !out.candidates[i].feasible; });
  if (!confirmed.empty()) out.best = confirmed[0];
  if (confirmed.size() > 1) {
    out.runner_up = confirmed[1];
    // Paired differences: replication r of both candidates used the same random numbers.
    const auto& a = out.candidates[confirmed[0]].samples.at(goal);
    const auto& b = out.candidates[confirmed[1]].samples.at(goal);
    std::vector<double> d;
    for (std::size_t r = 0; r < a.size(); ++r) d.push_back(a[r] - b[r]);
    out.best_minus_runner_up = engine::ConfidenceInterval::student_t(d);
  }
  // The trade-off curve: candidates no other beats in both the objective and the quality.
  if (!out.quality.empty()) {
    const bool up = spec.constraints.front().at_least;
    for (Candidate& c : out.candidates) {
      const double o = c.kpis.at(out.objective).mean, q = c.kpis.at(out.quality).mean;
      c.pareto =
          std::none_of(out.candidates.begin(), out.candidates.end(), [&](const Candidate& d) {
            const double od = d.kpis.at(out.objective).mean, qd = d.kpis.at(out.quality).mean;
            const bool q_better = up ? qd > q : qd < q, q_as_good = up ? qd >= q : qd <= q;
            return (od > o && q_as_good) || (od >= o && q_better);
          });
    }
  }
  return out;
}

std::string Optimizer::text(const Result& r) {
  std::string out;
  if (r.best) {
    const Candidate& b = r.candidates[*r.best];
    const auto& ci = b.kpis.at(r.objective);
    out += fmt::format("best: {}\n  {} {:.4g} +- {:.3g} (95 %, {} replications)\n", values_of(b),
                       r.objective, ci.mean, ci.half_width, b.replications);
    if (b.cost != 0) out += fmt::format("  of which its values cost {:.4g}\n", b.cost);
    for (const Constraint& c : r.constraints) {
      const auto& k = b.kpis.at(c.kpi);
      out += fmt::format("  {} {:.4g} +- {:.3g} (needs {} {:g}{})\n", c.kpi, k.mean, k.half_width,
                         c.at_least ? ">=" : "<=", c.bound,
                         settled(c, k) ? "" : "; the interval reaches the bound: unsure");
    }
    if (r.best_minus_runner_up) {
      out += fmt::format("  ahead of {} by {:.4g} +- {:.3g} {} (paired, common random numbers)\n",
                         values_of(r.candidates[*r.runner_up]), r.best_minus_runner_up->mean,
                         r.best_minus_runner_up->half_width, r.objective);
      // A lead whose interval holds 0 (or a pair that cannot be judged) does not say which is
      // better; select runs the candidates until it can.
      if (!(r.best_minus_runner_up->lower() > 0)) {
        out +=
            "  the lead's interval holds 0, so the two are not told apart: `cropline select` "
            "with the same --vary and a --delta runs the candidates until the best is known\n";
      }
    }
  } else {
    out += "no candidate meets the constraints\n";
  }
  out += fmt::format("\ncandidates ({} = objective{}):\n", r.objective,
                     r.quality.empty() ? "" : fmt::format(", {} = quality", r.quality));
  // A KPI's column as wide as its name (net_good_per_h, quality.integrity_pct); without a
  // quality KPI its columns say so rather than show zeros.
  const std::size_t ow = std::max<std::size_t>(12, r.objective.size());
  const std::size_t qw = std::max<std::size_t>(12, r.quality.size());
  out += fmt::format("  {:>{}} {:>10} {:>{}} {:>10}  {:<14} {}\n", r.objective, ow, "+-",
                     r.quality.empty() ? "-" : r.quality, qw, "+-", "status", "values");
  for (const Candidate& c : r.candidates) {
    const auto& o = c.kpis.at(r.objective);
    std::string quality = fmt::format("{:>{}} {:>10}", "-", qw, "-");
    if (!r.quality.empty()) {
      const auto& q = c.kpis.at(r.quality);
      quality = fmt::format("{:>{}.4g} {:>10.3g}", q.mean, qw, q.half_width);
    }
    std::string status = standing(c);
    if (c.pareto) status += " front";
    out += fmt::format("  {:>{}.4g} {:>10.3g} {}  {:<14} {}{}\n", o.mean, ow, o.half_width, quality,
                       status, values_of(c),
                       c.confirmed ? fmt::format("  ({} replications)", c.replications) : "");
  }
  return out;
}

nlohmann::json Optimizer::json(const Result& r) {
  nlohmann::json cs = nlohmann::json::array();
  for (const Candidate& c : r.candidates) {
    nlohmann::json kpis = nlohmann::json::object();
    for (const auto& [name, ci] : c.kpis) {
      kpis[name] = {{"mean", ci.mean}, {"half_width", ci.half_width}};
    }
    cs.push_back({{"values", c.values},
                  {"replications", c.replications},
                  {"feasible", c.feasible},
                  {"status", standing(c)},
                  {"confirmed", c.confirmed},
                  {"pareto", c.pareto},
                  {"cost", c.cost},
                  {"kpis", kpis}});
  }
  nlohmann::json out = {{"objective", r.objective}, {"quality", r.quality}, {"candidates", cs}};
  out["best"] = r.best ? nlohmann::json(*r.best) : nlohmann::json();
  out["runner_up"] = r.runner_up ? nlohmann::json(*r.runner_up) : nlohmann::json();
  if (r.best_minus_runner_up) {
    out["best_minus_runner_up"] = {{"mean", r.best_minus_runner_up->mean},
                                   {"half_width", r.best_minus_runner_up->half_width}};
  }
  return out;
}

}  // namespace cropline::experiments
