#include "scenarios/ScenarioRunner.hpp"

#include <algorithm>
#include <cmath>
#include <map>

#include <fmt/format.h>

#include "engine/InputError.hpp"
#include "engine/InputUncertainty.hpp"
#include "engine/Simulation.hpp"
#include "models/calibration/CalibrationSet.hpp"
#include "models/equipment/MachineState.hpp"
#include "models/line/KpiVocabulary.hpp"
#include "models/line/Limits.hpp"
#include "models/line/Line.hpp"
#include "scenarios/ReplicationPool.hpp"
#include "scenarios/WarmupStudy.hpp"

namespace cropline::scenarios {
namespace {

using ByRun = engine::InputUncertainty::ByRun;

// The posterior draws of a nested design; none without parameter uncertainty.
std::uint64_t draws_of(const Scenario& s) {
  return s.run.parameter_uncertainty ? s.run.outer_draws : 0;
}

}  // namespace

models::LineResult ScenarioRunner::run_replication(const Scenario& s, std::uint64_t run,
                                                   engine::Trace* trace,
                                                   models::ParameterGroups groups,
                                                   std::uint32_t intervals) {
  engine::Simulation sim(s.run.seed, run);
  sim.set_trace(trace);
  models::Line line(sim, s.line, s.run.options(run, groups));
  return line.run({s.run.warmup, s.run.horizon, s.run.items, intervals});
}

std::vector<std::pair<std::string, double>> ScenarioRunner::kpi_values(
    const Scenario& s, const models::LineResult& r) {
  return models::KpiVocabulary::values(r, s.kpis);
}

models::ParameterGroups ScenarioRunner::parameter_groups(const Scenario& s) {
  engine::Simulation sim(s.run.seed, 0);
  const models::Line line(sim, s.line, s.run.options());
  return line.parameter_groups();
}

RunSummary ScenarioRunner::summarize(const Scenario& s,
                                     const std::vector<models::LineResult>& results) {
  RunSummary out;
  out.scenario = s.name;
  out.replications = results.size();
  out.outer_draws = s.run.parameter_uncertainty ? s.run.outer_draws : 0;
  out.seed = s.run.seed;
  out.window = s.run.window();
  out.warnings = s.warnings;
  if (s.run.calibrations) {
    for (const auto& t : s.run.calibrations->data().replaced())
      out.trials.emplace_back(t.name, t.source);
  }
  if (results.empty()) return out;
  // Runs measured in intervals (run's own) judge their warm-up.
  if (const std::size_t n = results.front().intervals.size();
      n > 0 && !WarmupStudy::unfit(s, results.size(), static_cast<std::uint32_t>(n))) {
    out.warmup = WarmupStudy::of(s, results);
    if (auto w = out.warmup->warning()) out.warnings.push_back(std::move(*w));
  }
  // Each KPI over the runs in which it is defined, in the order the KPIs first appear (the
  // vocabulary's).
  std::vector<std::string> names;
  std::map<std::string, ByRun> by_name;
  for (std::uint64_t r = 0; r < results.size(); ++r) {
    for (auto& [name, v] : kpi_values(s, results[r])) {
      auto [it, fresh] = by_name.try_emplace(name);
      if (fresh) names.push_back(name);
      it->second.emplace_back(r, v);
    }
  }
  for (const std::string& name : names) {
    const auto range = models::KpiVocabulary::range(name);
    RunSummary::Kpi k{
        name,
        models::KpiVocabulary::resolved(
            engine::InputUncertainty::mean_interval(by_name[name], draws_of(s)), name, by_name)
            .within(range.first, range.second),
        std::nullopt};
    if (s.run.parameter_uncertainty) {
      const auto u =
          engine::InputUncertainty::of(by_name[name], draws_of(s), range.first, range.second);
      k.uncertainty = KpiUncertainty{u.low, u.high, u.parameter_share(), u.low_se, u.high_se, {}};
    }
    out.kpis.push_back(std::move(k));
  }
  for (const auto& r : results) out.events += r.events;
  for (std::size_t m = 0; m < results.front().machines.size(); ++m) {
    RunSummary::Machine machine{results.front().machines[m].name, {}};
    for (std::size_t k = 0; k < models::kMachineStateNames.size(); ++k) {
      ByRun v;
      for (std::uint64_t r = 0; r < results.size(); ++r) {
        v.emplace_back(r, results[r].machines[m].shares[k]);
      }
      machine.states.push_back(
          {models::kMachineStateNames[k],
           engine::InputUncertainty::mean_interval(v, draws_of(s)).within(0.0, 1.0),
           {}});
    }
    out.machines.push_back(std::move(machine));
  }
  return out;
}

ScenarioRunner::GroupVariances ScenarioRunner::group_variances(
    const Scenario& s, const std::vector<models::ParameterGroup>& groups,
    std::span<const std::vector<models::LineResult>> results_by_group) {
  GroupVariances out;
  for (std::size_t g = 0; g < groups.size(); ++g) {
    const models::ParameterGroup group = groups[g];
    const std::vector<models::LineResult>& results = results_by_group[g];
    std::map<std::string, ByRun> by_name;
    for (std::uint64_t r = 0; r < results.size(); ++r) {
      for (auto& [name, v] : kpi_values(s, results[r])) by_name[name].emplace_back(r, v);
    }
    for (const auto& [name, values] : by_name) {
      out[name].emplace_back(std::string(models::info(group).name),
                             engine::InputUncertainty::of(values, draws_of(s)).parameter_variance);
    }
  }
  return out;
}

std::vector<models::ParameterGroup> ScenarioRunner::groups_of(const Scenario& s) {
  std::vector<models::ParameterGroup> out;
  if (!s.run.parameter_uncertainty) return out;
  const models::ParameterGroups used = parameter_groups(s);
  for (std::size_t g = 0; g < models::kParameterGroups; ++g) {
    const auto group = static_cast<models::ParameterGroup>(g);
    if (used.has(group)) out.push_back(group);
  }
  return out;
}

void ScenarioRunner::check_held(std::uint64_t components, std::uint64_t runs) {
  const std::uint64_t held = components * runs;
  if (held > models::Limits::kComponentRunsHeld) {
    throw InputError(fmt::format(
        "the runs' results are held until they are summarised: {} components x {} runs are {} "
        "component-runs, more than the {} (about 3 GB) held at most: fewer replications",
        components, runs, held, models::Limits::kComponentRunsHeld));
  }
}

std::vector<std::vector<models::LineResult>> ScenarioRunner::run_designs(
    const Scenario& s, const std::vector<models::ParameterGroups>& designs, engine::Trace* trace0,
    unsigned jobs, const Progress& progress, std::uint32_t intervals) {
  const std::uint64_t runs = s.run.runs();
  check_held(s.line.components.size(), runs * designs.size());
  std::vector<std::vector<models::LineResult>> results(designs.size(),
                                                       std::vector<models::LineResult>(runs));
  std::uint64_t done = 0;
  const std::uint64_t total = runs * designs.size();
  ReplicationPool(jobs).run<models::LineResult>(
      total,
      [&](std::size_t i) {
        const std::size_t d = i / runs, r = i % runs;
        return run_replication(s, r, d == 0 && r == 0 ? trace0 : nullptr, designs[d],
                               d == 0 ? intervals : 0);
      },
      [&](std::size_t i, models::LineResult&& result) {
        results[i / runs][i % runs] = std::move(result);
        if (progress) progress(++done, total);
      });
  return results;
}

ScenarioRunner::GroupVariances ScenarioRunner::weigh_groups(const Scenario& s, unsigned jobs) {
  const std::vector<models::ParameterGroup> groups = groups_of(s);
  std::vector<models::ParameterGroups> designs;
  for (const models::ParameterGroup g : groups) designs.push_back(models::ParameterGroups::only(g));
  return group_variances(s, groups, run_designs(s, designs, nullptr, jobs, {}));
}

RunSummary ScenarioRunner::run(const Scenario& s, engine::Trace* trace0, unsigned jobs,
                               const Progress& progress) {
  // The runs of the full design and, under parameter uncertainty, those of each group the line
  // uses drawn alone, all on the pool at once (design 0 is the full one).
  const std::vector<models::ParameterGroup> groups = groups_of(s);
  std::vector<models::ParameterGroups> designs = {models::ParameterGroups::all()};
  for (const models::ParameterGroup g : groups) designs.push_back(models::ParameterGroups::only(g));
  auto results = run_designs(s, designs, trace0, jobs, progress,
                             WarmupStudy::check_intervals(s, s.run.runs()));
  RunSummary summary = summarize(s, results[0]);
  if (groups.empty()) return summary;
  attribute(summary, group_variances(s, groups, std::span(results).subspan(1)));
  return summary;
}

void ScenarioRunner::attribute(RunSummary& summary, const GroupVariances& variances) {
  for (RunSummary::Kpi& k : summary.kpis) {
    if (const auto it = variances.find(k.name); it != variances.end() && k.uncertainty) {
      k.uncertainty->attribute(it->second);
    }
  }
}

RunSummary ScenarioRunner::run(const Scenario& s, const Precision& precision, engine::Trace* trace0,
                               unsigned jobs, const Progress& progress) {
  precision.check("");
  if (s.run.parameter_uncertainty) {
    throw InputError(fmt::format(
        "'{}' runs under parameter uncertainty: its Monte Carlo interval is over the means of "
        "its {} posterior draws, which more replications at each draw do not bring together; "
        "raise [run] outer_draws instead",
        s.name, s.run.outer_draws));
  }
  check_held(s.line.components.size(), precision.max_replications);
  Scenario t = s;
  const std::uint64_t step = precision.first_round(s.run.replications);
  std::uint64_t n = step;
  std::vector<models::LineResult> results;
  RunSummary summary;
  // Every round in the same intervals, so that the last judges the warm-up from all of them.
  const std::uint32_t intervals = WarmupStudy::check_intervals(s, precision.max_replications);
  for (;;) {
    t.run.replications = n;
    const std::uint64_t have = results.size(), runs = t.run.runs();
    std::uint64_t done = have;
    results.resize(runs);
    ReplicationPool(jobs).run<models::LineResult>(
        runs - have,
        [&](std::size_t i) {
          const std::uint64_t r = have + i;
          return run_replication(t, r, r == 0 ? trace0 : nullptr, models::ParameterGroups::all(),
                                 intervals);
        },
        [&](std::size_t i, models::LineResult&& result) {
          results[have + i] = std::move(result);
          if (progress) progress(++done, runs);
        });
    summary = summarize(t, results);
    const auto kpi =
        std::find_if(summary.kpis.begin(), summary.kpis.end(),
                     [&](const RunSummary::Kpi& k) { return k.name == precision.kpi; });
    if (kpi == summary.kpis.end()) {
      throw InputError(
          fmt::format("'{}' does not report '{}', which it was asked to run to a "
                      "precision of",
                      s.name, precision.kpi));
    }
    const double hw = kpi->ci.half_width;
    const bool reached = hw <= precision.half_width;
    if (reached || n >= precision.max_replications) {
      summary.target = precision.outcome(reached);
      break;
    }
    n = precision.next_round(n, step, hw);
  }
  return summary;
}

}  // namespace cropline::scenarios
