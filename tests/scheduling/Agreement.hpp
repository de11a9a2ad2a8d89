#pragma once

// The scheduler against the simulator: a deterministic run's traced operations, compared with
// the event graph's earliest firing one by one.

#include <map>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "engine/Trace.hpp"
#include "scenarios/ScenarioRunner.hpp"
#include "scheduling/ScheduleBuilder.hpp"

namespace cropline::scheduling {

struct Agreement {
  std::size_t compared = 0;  // traced operation runs compared
  double cycle_time = 0;     // of the graph
  double sim_steady = 0;     // the simulator's time between the last two compared cycles
  std::size_t transient = 0;
};

// Runs the scenario deterministic for `cycles` cycles of its one cell's graph and compares
// every traced operation run that ended within the horizon.
inline Agreement agree(scenarios::Scenario s, std::size_t cycles) {
  s.make_deterministic();
  const std::vector<CellSchedule> cells = ScheduleBuilder::build(s.line);
  EXPECT_EQ(cells.size(), 1u);
  const CellSchedule& cell = cells.front();
  const auto& ops = cell.graph().operations();
  s.run.warmup = engine::Time::zero();
  s.run.items.reset();
  s.run.horizon = engine::Time::seconds(cell.cycle_time() * static_cast<double>(cycles));
  engine::Trace trace;
  (void)scenarios::ScenarioRunner::run_replication(s, 0, &trace);

  std::map<std::pair<std::string, std::string>, std::vector<const engine::TraceRecord*>> runs;
  for (const engine::TraceRecord& r : trace.records()) runs[{r.resource, r.activity}].push_back(&r);
  std::map<std::pair<std::string, std::string>, std::size_t> seen;
  const auto x = cell.graph().earliest_starts(cycles);
  Agreement out{0, cell.cycle_time(), 0, cell.regime().transient};
  const std::size_t c = cell.regime().cyclicity;
  std::size_t first = 0;  // the first traced operation, and how many runs of its kind a cycle has
  while (!ops[first].traced) ++first;
  std::size_t per_cycle = 0;
  for (const auto& op : ops) {
    per_cycle += op.resource == ops[first].resource && op.name == ops[first].name ? 1 : 0;
  }
  for (std::size_t k = 0; k < cycles; ++k) {
    for (std::size_t v = 0; v < ops.size(); ++v) {
      if (!ops[v].traced) continue;
      const engine::Time start = x[k][v], end = start + engine::Time::seconds(ops[v].duration);
      const auto key = std::pair{ops[v].resource, ops[v].name};
      const std::size_t j = seen[key]++;
      if (end >= *s.run.horizon) continue;  // the run stops at the horizon
      const auto& list = runs[key];
      if (j >= list.size()) {
        ADD_FAILURE() << ops[v].resource << " " << ops[v].name << " run " << j
                      << " missing from the trace";
        return out;
      }
      EXPECT_NEAR(list[j]->start.to_seconds(), start.to_seconds(), 1e-9)
          << ops[v].resource << " " << ops[v].name << " [" << ops[v].detail << "] cycle " << k;
      EXPECT_NEAR(list[j]->end.to_seconds(), end.to_seconds(), 1e-9)
          << ops[v].resource << " " << ops[v].name << " [" << ops[v].detail << "] cycle " << k;
      ++out.compared;
      // The steady state, measured on the simulator's own records of the first operation.
      if (v == first && k >= c) {
        out.sim_steady =
            (list[j]->start - list[j - c * per_cycle]->start).to_seconds() / static_cast<double>(c);
      }
    }
  }
  return out;
}

}  // namespace cropline::scheduling
