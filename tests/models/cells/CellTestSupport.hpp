#pragma once

#include <optional>
#include <string>
#include <vector>

#include "engine/Simulation.hpp"
#include "models/equipment/Sink.hpp"
#include "models/equipment/Source.hpp"
#include "models/line/Line.hpp"
#include "models/line/LineContext.hpp"

namespace cropline::models::testing {

// Saturated source -> cell -> sink, run `reps` replications of `window` after `warmup`; under
// parameter uncertainty replication r is at posterior draw r.
template <class Cell>
std::vector<LineResult> run_cell(const typename Cell::Spec& cell, int reps, engine::Time warmup,
                                 engine::Time window, std::uint64_t seed = 99,
                                 RunOptions options = {}) {
  LineSpec s;
  s.add<Source>({"feed", Source::Mode::saturated, {}, {}, {}});
  s.add<Cell>(cell);
  s.add<Sink>({"out"});
  s.connect("feed", cell.name).connect(cell.name, "out");
  std::vector<LineResult> out;
  for (int r = 0; r < reps; ++r) {
    engine::Simulation sim(seed, static_cast<std::uint64_t>(r));
    options.parameter_draw = static_cast<std::uint64_t>(r);
    Line line(sim, s, options);
    out.push_back(line.run({warmup, window, std::nullopt}));
  }
  return out;
}

// What a cell is built with outside a line.
struct Harness {
  explicit Harness(std::uint64_t seed = 0, RunOptions run = {})
      : sim(seed, 0), options(run), parameters(sim, run) {}
  engine::Simulation sim;
  FlowStats flow;
  RunOptions options;
  ReplicationParameters parameters;
  std::optional<ShiftCalendar> shifts;
  const std::map<std::string, std::unique_ptr<engine::Resource>> crews;
  LineContext context{sim, flow, options, parameters, shifts, crews, nullptr, nullptr};
};

inline double success_rate(const std::vector<LineResult>& rs) {
  double good = 0, attempts = 0;
  for (const auto& r : rs) {
    good += static_cast<double>(r.good);
    attempts += static_cast<double>(r.attempts);
  }
  return good / attempts;
}

inline double attempts(const std::vector<LineResult>& rs) {
  double a = 0;
  for (const auto& r : rs) a += static_cast<double>(r.attempts);
  return a;
}

}  // namespace cropline::models::testing
