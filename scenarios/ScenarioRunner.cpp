#include "scenarios/ScenarioRunner.hpp"

#include <algorithm>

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
  std::vector<std::vector<std::pair<std::string, double>>> values;
  for (const auto& r : results) values.push_back(kpi_values(s, r));
  for (std::size_t k = 0; k < values.front().size(); ++k) {
    std::vector<double> v;
    for (const auto& row : values) v.push_back(row[k].second);
    out.kpis.push_back({values.front()[k].first, engine::ConfidenceInterval::student_t(v)});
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

std::string ScenarioRunner::trace_csv(const engine::Trace& trace) {
  std::string out = "start_s,end_s,resource,activity,item\n";
  for (const auto& r : trace.records()) {
    out += fmt::format("{:.9f},{:.9f},{},{},{}\n", r.start.to_seconds(), r.end.to_seconds(),
                       r.resource, r.activity, r.item);
  }
  return out;
}

RunSummary ScenarioRunner::run(const Scenario& s, engine::Trace* trace0, unsigned jobs) {
  std::vector<models::LineResult> results(s.run.replications);
  ReplicationPool(jobs).run<models::LineResult>(
      results.size(),
      [&](std::size_t r) { return run_replication(s, r, r == 0 ? trace0 : nullptr); },
      [&](std::size_t r, models::LineResult&& result) { results[r] = std::move(result); });
  return summarize(s, results);
}

}  // namespace cropline::scenarios
