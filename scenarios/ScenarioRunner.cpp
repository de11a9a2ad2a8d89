#include "scenarios/ScenarioRunner.hpp"

#include <algorithm>
#include <map>

#include <fmt/format.h>

#include "engine/Simulation.hpp"
#include "models/equipment/MachineState.hpp"
#include "models/line/KpiVocabulary.hpp"
#include "models/line/Line.hpp"
#include "scenarios/ReplicationPool.hpp"

namespace cropline::scenarios {

models::LineResult ScenarioRunner::run_replication(const Scenario& s, std::uint64_t replication,
                                                   engine::Trace* trace) {
  engine::Simulation sim(s.run.seed, replication);
  sim.set_trace(trace);
  models::Line line(sim, s.line, s.run.options());
  return line.run({s.run.warmup, s.run.horizon, s.run.items});
}

std::vector<std::pair<std::string, double>> ScenarioRunner::kpi_values(
    const Scenario& s, const models::LineResult& r) {
  return models::KpiVocabulary::values(r, s.kpis);
}

RunSummary ScenarioRunner::summarize(const Scenario& s,
                                     const std::vector<models::LineResult>& results) {
  RunSummary out;
  out.scenario = s.name;
  out.replications = results.size();
  out.seed = s.run.seed;
  out.warnings = s.warnings;
  if (results.empty()) return out;
  // Each KPI over the replications in which it is defined, in the order the KPIs first
  // appear (the vocabulary's).
  std::vector<std::string> names;
  std::map<std::string, std::vector<double>> by_name;
  for (const auto& r : results) {
    for (auto& [name, v] : kpi_values(s, r)) {
      auto [it, fresh] = by_name.try_emplace(name);
      if (fresh) names.push_back(name);
      it->second.push_back(v);
    }
  }
  for (const std::string& name : names) {
    out.kpis.push_back({name, engine::ConfidenceInterval::student_t(by_name[name])});
  }
  for (const auto& r : results) out.events += r.events;
  for (std::size_t m = 0; m < results.front().machines.size(); ++m) {
    RunSummary::Machine machine{results.front().machines[m].name, {}};
    for (std::size_t k = 0; k < models::kMachineStateNames.size(); ++k) {
      std::vector<double> v;
      for (const auto& r : results) v.push_back(r.machines[m].shares[k]);
      machine.states.push_back(
          {models::kMachineStateNames[k], engine::ConfidenceInterval::student_t(v)});
    }
    out.machines.push_back(std::move(machine));
  }
  return out;
}

RunSummary ScenarioRunner::run(const Scenario& s, engine::Trace* trace0, unsigned jobs,
                               const std::function<void(std::uint64_t, std::uint64_t)>& progress) {
  std::vector<models::LineResult> results(s.run.replications);
  std::uint64_t done = 0;
  ReplicationPool(jobs).run<models::LineResult>(
      results.size(),
      [&](std::size_t r) { return run_replication(s, r, r == 0 ? trace0 : nullptr); },
      [&](std::size_t r, models::LineResult&& result) {
        results[r] = std::move(result);
        if (progress) progress(++done, results.size());
      });
  return summarize(s, results);
}

}  // namespace cropline::scenarios
