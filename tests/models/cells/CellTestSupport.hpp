#pragma once

#include <string>
#include <vector>

#include "engine/Simulation.hpp"
#include "models/line/Line.hpp"

namespace cropline::models::testing {

// Saturated source -> cell -> sink, run `reps` replications of `window` after `warmup`.
template <class CellSpec>
std::vector<LineResult> run_cell(const CellSpec& cell, int reps, engine::Time warmup,
                                 engine::Time window, std::uint64_t seed = 99) {
  LineSpec s;
  s.components = {Source::Spec{"feed", Source::Mode::saturated, {}, {}, {}}, cell,
                  Sink::Spec{"out"}};
  s.transfers = {{"feed", cell.name}, {cell.name, "out"}};
  std::vector<LineResult> out;
  for (int r = 0; r < reps; ++r) {
    engine::Simulation sim(seed, static_cast<std::uint64_t>(r));
    Line line(sim, s);
    out.push_back(line.run({warmup, window, std::nullopt}));
  }
  return out;
}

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
