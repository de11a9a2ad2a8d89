#include "scenarios/ScenarioRunner.hpp"

#include <algorithm>

#include <fmt/format.h>

#include "engine/Simulation.hpp"
#include "models/equipment/MachineState.hpp"
#include "models/line/Line.hpp"

namespace cropline::scenarios {

models::LineResult ScenarioRunner::run_replication(const Scenario& s, std::uint64_t replication,
                                                   engine::Trace* trace) {
  engine::Simulation sim(s.run.seed, replication);
  sim.set_trace(trace);
  models::Line line(sim, s.line);
  return line.run({s.run.warmup, s.run.horizon, s.run.items});
}

RunSummary ScenarioRunner::summarize(const Scenario& s,
                                     const std::vector<models::LineResult>& results) {
  RunSummary out;
  out.scenario = s.name;
  out.replications = results.size();
  out.seed = s.run.seed;
  auto kpi = [&](const char* name, auto get) {
    if (!s.kpis.empty() && std::find(s.kpis.begin(), s.kpis.end(), name) == s.kpis.end()) return;
    std::vector<double> v;
    for (const auto& r : results) v.push_back(get(r));
    out.kpis.push_back({name, engine::ConfidenceInterval::student_t(v)});
  };
  kpi("throughput_per_h", [](const models::LineResult& r) { return r.throughput_per_h; });
  kpi("wip", [](const models::LineResult& r) { return r.wip; });
  kpi("time_in_system_s", [](const models::LineResult& r) { return r.time_in_system_s; });
  kpi("completed", [](const models::LineResult& r) { return double(r.completed); });
  kpi("scrapped", [](const models::LineResult& r) { return double(r.scrapped); });
  if (!results.empty() && results.front().attempts + results.front().failures.size() > 0) {
    auto per_h = [](const models::LineResult& r, double n) {
      return r.window_s > 0 ? 3600.0 * n / r.window_s : 0.0;
    };
    kpi("attempts_per_h",
        [&](const models::LineResult& r) { return per_h(r, double(r.attempts)); });
    kpi("good_per_h", [&](const models::LineResult& r) { return per_h(r, double(r.good)); });
    kpi("success_rate", [](const models::LineResult& r) {
      return r.attempts ? double(r.good) / double(r.attempts) : 0.0;
    });
    kpi("cycle_time_s", [](const models::LineResult& r) {
      return r.attempts ? r.window_s / double(r.attempts) : 0.0;
    });
    const bool failures =
        s.kpis.empty() || std::find(s.kpis.begin(), s.kpis.end(), "failures") != s.kpis.end();
    const bool quality =
        s.kpis.empty() || std::find(s.kpis.begin(), s.kpis.end(), "quality") != s.kpis.end();
    for (const auto& [kind, count] : results.front().failures) {
      if (!failures) break;
      std::vector<double> v;
      for (const auto& r : results) {
        v.push_back(r.attempts ? double(r.failures.at(kind)) / double(r.attempts) : 0.0);
      }
      out.kpis.push_back({"failures." + kind, engine::ConfidenceInterval::student_t(v)});
    }
    for (const auto& [name, mean] : results.front().quality) {
      if (!quality) break;
      std::vector<double> v;
      for (const auto& r : results) v.push_back(r.quality.at(name));
      out.kpis.push_back({"quality." + name, engine::ConfidenceInterval::student_t(v)});
    }
  }
  out.warnings = s.warnings;
  for (const auto& r : results) out.events += r.events;
  if (!results.empty()) {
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
  }
  return out;
}

std::string ScenarioRunner::trace_csv(const Scenario& s) {
  engine::Trace trace;
  (void)run_replication(s, 0, &trace);
  std::string out = "start_s,end_s,resource,activity,item\n";
  for (const auto& r : trace.records()) {
    out += fmt::format("{:.9f},{:.9f},{},{},{}\n", r.start.to_seconds(), r.end.to_seconds(),
                       r.resource, r.activity, r.item);
  }
  return out;
}

RunSummary ScenarioRunner::run(const Scenario& s) {
  std::vector<models::LineResult> results;
  for (std::uint64_t r = 0; r < s.run.replications; ++r) results.push_back(run_replication(s, r));
  return summarize(s, results);
}

}  // namespace cropline::scenarios
