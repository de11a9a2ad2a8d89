#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include <SQLiteCpp/Database.h>

#include "experiments/RunSink.hpp"
#include "experiments/Sweep.hpp"

namespace cropline::reports {

// The results store: one SQLite file in WAL mode. Users query it with their own SQL, so these
// names are stable (see docs/results-store.md):
//   batches(id, uid, name, sweep_text, sweep_hash, seed, replications, started, finished,
//           software_version)
//   scenarios(id, hash, name, study, text, swept_values)      -- swept_values is JSON
//   batch_scenarios(batch_id, scenario_id)
//   runs(id, scenario_id, replication, seed, status, wall_time_s, events, finished, batch_id)
//   kpis(run_id, name, value)
//   machine_states(run_id, machine, state, share)
//   point_kpis(scenario_id, name, n, mean, stddev, half_width, ci_low, ci_high)  -- 95 % t
//   meta(key, value)                                        -- schema_version, software_version
// A run is identified by its scenario's hash and its replication (unique), and is written
// with its KPIs and machine states in one transaction, so a killed batch keeps every finished
// run and a resumed one adds each missing run exactly once. Every statement is prepared: names
// from a scenario are data, never SQL.
class ResultStore final : public experiments::RunSink {
 public:
  static constexpr int kSchemaVersion = 1;

  explicit ResultStore(const std::string& path);
  ~ResultStore() override;

  std::int64_t begin_batch(const experiments::Sweep& sweep);
  void finish_batch();

  bool has_run(const experiments::SweepPoint& point, std::uint64_t replication) override;
  void record(const experiments::RunOutcome& outcome) override;
  std::vector<double> values(const experiments::SweepPoint& point, const std::string& kpi) override;
  void point_done(const experiments::SweepPoint& point) override;

  // Copies every scenario, batch and run of another store that this one lacks, value for value.
  void merge_from(const std::string& other_path);
  // Recomputes point_kpis for every scenario.
  void refresh_summaries();

  SQLite::Database& db() { return *db_; }
  static std::string software_version();

 private:
  std::int64_t scenario_id(const experiments::SweepPoint& point);
  void summarize(std::int64_t scenario_id);
  template <class F>
  void write(F&& body);  // one IMMEDIATE transaction, retried while the file is busy

  std::unique_ptr<SQLite::Database> db_;
  std::int64_t batch_ = 0;
  std::map<std::string, std::int64_t> scenario_ids_;
  std::map<std::string, std::set<std::uint64_t>> done_;  // by hash, loaded on first use
};

}  // namespace cropline::reports
