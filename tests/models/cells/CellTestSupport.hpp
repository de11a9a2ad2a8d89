#pragma once

#include <algorithm>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "engine/Simulation.hpp"
#include "models/cells/WorkcellSpec.hpp"
#include "models/equipment/BreakdownSpec.hpp"
#include "models/equipment/MachineState.hpp"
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

// A part failing every Exp(100 s) of its work and repaired in Exp(5 s) is failed 5 s for every
// 100 s it is busy, whatever else it waits for: its failures in busy time B are Poisson(B /
// 100), so its failed time F has variance B / 100 x E[R^2] = B / 2 (E[R^2] = 2 x 5^2). Checks
// F / B = 0.05 within 4 standard errors sqrt(B / 2) / B for each of the rows `parts` over runs
// of `window_s` each, and that no other row of the cell fails.
inline void expect_fail_in_their_work(const std::vector<LineResult>& rs,
                                      const std::vector<std::string>& parts, double window_s) {
  for (const std::string& part : parts) {
    double busy = 0, failed = 0;
    for (const auto& r : rs) {
      for (const auto& m : r.machines) {
        if (m.name == part) {
          busy += m.shares[MachineState::busy] * window_s;
          failed += m.shares[MachineState::failed] * window_s;
        }
      }
    }
    ASSERT_GT(busy, 0.0) << part;
    EXPECT_NEAR(failed / busy, 0.05, 4 * std::sqrt(busy / 2) / busy) << part;
  }
  for (const auto& r : rs) {
    for (const auto& m : r.machines) {
      const bool failing = std::find(parts.begin(), parts.end(), m.name) != parts.end();
      if (!failing && m.name.find('/') != std::string::npos) {
        EXPECT_EQ(m.shares[MachineState::failed], 0.0) << m.name;
      }
    }
  }
}

inline BreakdownSpec fails_every_100_s_of_work() {
  return BreakdownSpec{engine::TimeDistribution::canonical(engine::Distribution::exponential(100)),
                       engine::TimeDistribution::canonical(engine::Distribution::exponential(5))};
}

// An operation of resource `resource` taking a time drawn from `d`.
inline WorkcellSpec::Operation op(std::string name, std::size_t resource, engine::Distribution d) {
  WorkcellSpec::Operation o;
  o.name = std::move(name);
  o.resource = resource;
  o.duration = engine::TimeDistribution::canonical(std::move(d));
  return o;
}

// One gantry: grasp (taking a seedling), transfer, plant (deciding and delivering), return.
inline WorkcellSpec transplanter(engine::Distribution transfer, std::string name = "cell") {
  WorkcellSpec s;
  s.name = std::move(name);
  s.resources = {"gantry"};
  s.operations = {op("grasp", 0, engine::Distribution::constant(0.5)),
                  op("transfer", 0, std::move(transfer)),
                  op("plant", 0, engine::Distribution::constant(0.4)),
                  op("return", 0, engine::Distribution::constant(1.0))};
  s.operations[0].takes = true;
  s.operations[2].outcome = true;
  s.operations[2].delivers = true;
  s.crop.kind = WorkcellSpec::Crop::Kind::seedling;
  s.crop.seedling.frequency = engine::units::per_min(20);
  return s;
}

}  // namespace cropline::models::testing
