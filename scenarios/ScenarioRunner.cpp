#include "scenarios/ScenarioRunner.hpp"

#include <algorithm>

#include <fmt/format.h>

#include "engine/Simulation.hpp"
#include "models/equipment/MachineState.hpp"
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
  std::vector<std::pair<std::string, double>> out;
  auto wanted = [&](const std::string& name) {
    const std::string group = name.substr(0, name.find('.'));
    return s.kpis.empty() || std::find(s.kpis.begin(), s.kpis.end(), group) != s.kpis.end();
  };
  auto add = [&](const std::string& name, double v) {
    if (wanted(name)) out.emplace_back(name, v);
  };
  const double hours = r.window_s / 3600.0;
  auto per_h = [&](double n) { return hours > 0 ? n / hours : 0.0; };
  add("throughput_per_h", r.throughput_per_h);
  add("wip", r.wip);
  add("time_in_system_s", r.time_in_system_s);
  add("completed", double(r.completed));
  add("scrapped", double(r.scrapped));
  if (r.attempts + r.failures.size() > 0) {
    const double attempts = double(r.attempts);
    add("attempts_per_h", per_h(attempts));
    add("good_per_h", per_h(double(r.good)));
    add("success_rate", attempts > 0 ? double(r.good) / attempts : 0.0);
    add("cycle_time_s", attempts > 0 ? r.window_s / attempts : 0.0);
    for (const auto& [kind, count] : r.failures) {
      add("failures." + kind, attempts > 0 ? double(count) / attempts : 0.0);
    }
    for (const auto& [name, mean] : r.quality) add("quality." + name, mean);
  }
  return out;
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
