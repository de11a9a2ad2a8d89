#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "experiments/Sweep.hpp"

namespace cropline::experiments {

// One finished run of a batch, as it is stored.
struct RunOutcome {
  const SweepPoint* point = nullptr;
  std::uint64_t replication = 0;
  std::uint64_t seed = 0;
  double wall_time_s = 0;
  std::uint64_t events = 0;
  std::vector<std::pair<std::string, double>> kpis;
  std::vector<std::tuple<std::string, std::string, double>>
      machine_states;  // machine, state, share
};

// Where a batch puts what it computes. The batch asks it which runs exist already (a run is
// its point's hash and its replication, never a position in a list) and hands it each
// finished run, from one thread.
class RunSink {
 public:
  virtual ~RunSink() = default;
  virtual bool has_run(const SweepPoint& point, std::uint64_t replication) = 0;
  virtual void record(const RunOutcome& outcome) = 0;
  // The stored values of one KPI over a point's runs, by replication, in order (for
  // sequential stopping).
  virtual std::vector<std::pair<std::uint64_t, double>> values(const SweepPoint& point,
                                                               const std::string& kpi) = 0;
  // Called once a point has all its runs (for summaries).
  virtual void point_done(const SweepPoint& point) = 0;
  // What a report shows of a point besides its runs (its schedule, a traced cycle, its
  // components), computed once, when the batch runs, so that a report of the store never
  // recomputes it with another version: by kind, as JSON text.
  virtual bool has_artifacts(const SweepPoint& point) = 0;
  virtual void record_artifacts(const SweepPoint& point,
                                const std::map<std::string, std::string>& artifacts) = 0;
};

}  // namespace cropline::experiments
