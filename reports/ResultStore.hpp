#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "experiments/RunSink.hpp"
#include "experiments/Sweep.hpp"
#include <SQLiteCpp/Database.h>
#include <nlohmann/json.hpp>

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
//   point_kpis(scenario_id, name, n, mean, stddev, half_width, ci_low, ci_high,  -- 95 % t
//              uncertainty_low, uncertainty_high, parameter_share)  -- nested points only
//   point_artifacts(scenario_id, kind, content, software_version)  -- what the report shows
//   (batches also keep the calibration they used and each study's baselines, as JSON;
//   scenarios their outer_draws, 0 without parameter uncertainty)
//   meta(key, value)                                        -- schema_version, software_version
// A run is identified by its scenario's hash and its replication (unique), and is written
// with its KPIs and machine states in one transaction, so a resumed batch adds each missing
// run exactly once. Runs are committed in groups (kFlushWork of computing, or kFlushRuns
// runs, whichever comes first, and before anything reads them): one commit per run was most
// of a batch's store time. A killed batch loses at most the group in progress, which the
// resumed batch computes again. Every statement is prepared: names
// from a scenario are data, never SQL.
class ResultStore final : public experiments::RunSink {
 public:
  static constexpr int kSchemaVersion = 3;
  static constexpr double kFlushWork = 0.5;  // seconds of computing the queued runs stand for
  static constexpr std::size_t kFlushRuns = 256;
  // Read: for reports and exports, which never change a store (and read one of an older
  // schema as it is).
  enum class Access { write, read };

  explicit ResultStore(const std::string& path, Access access = Access::write);
  ~ResultStore() override;

  // What the report and the exports read, as the store holds it.
  struct Batch {
    std::int64_t id = 0;
    std::string name, sweep_text, started, software_version;
    std::optional<std::string> finished;
    std::int64_t seed = 0, replications = 0;
    std::string calibration;  // JSON of the calibration the batch used; empty in old stores
    // {study: {parameter path: value as written}} the sweep names as baselines; "{}" if none.
    std::string baselines = "{}";
  };
  struct Summary {
    std::int64_t n = 0;
    double mean = 0, low = 0, high = 0, half_width = 0;  // an undefined interval is the mean
    // Of a point under parameter uncertainty: the 95 % uncertainty interval of the long-run
    // value and the share of a run's variance from the parameters (the interval above is then
    // the Monte Carlo one over the draw means).
    std::optional<double> uncertainty_low, uncertainty_high, parameter_share;
  };
  struct Point {
    std::int64_t id = 0;
    std::string study, hash, name, text, swept_values;  // swept_values: JSON
    std::int64_t outer_draws = 0;  // posterior draws of a nested design; 0 without
    std::map<std::string, Summary> kpis;
    std::map<std::string, std::string> artifacts;  // by kind, JSON text
  };
  struct MachineShare {
    std::string machine, state;
    double share = 0;  // mean over the point's runs
  };
  // The schema version the file has (an older one is read as it is, not migrated).
  int schema() const { return schema_; }
  // The batch (the latest without an id); InputError when there is none.
  Batch batch(std::optional<std::int64_t> id);
  std::vector<Point> points(std::int64_t batch_id);
  std::vector<MachineShare> machine_shares(std::int64_t scenario_id);
  // One KPI's value in each finished run of a scenario, by replication (for paired
  // differences between points, which share their random numbers replication by replication).
  std::map<std::uint64_t, double> run_values(std::int64_t scenario_id, const std::string& kpi);
  // A table for export, read a row at a time so that no table is ever held whole: `columns`
  // is called once with the column names, then `row` with each row's values (null, integer,
  // real or text). The vector passed to `row` is reused from row to row. With `batch`, only
  // the points that batch ran, and their runs (whichever batch made them); InputError if the
  // store has no such batch.
  //   points: every KPI's mean, spread and 95 % interval at each point;
  //   runs: every KPI of every finished run;
  //   states: each machine's mean share of each state over a point's runs, and their count.
  enum class Table { points, runs, states };
  using Columns = std::vector<std::string>;
  using Row = std::vector<nlohmann::json>;
  struct RowReader {
    std::function<void(const Columns&)> columns;
    std::function<void(const Row&)> row;
  };
  void rows(Table table, const RowReader& reader, std::optional<std::int64_t> batch = {});
  // Runs `body`'s reads as one snapshot of the file, so that reading a table twice (the wide
  // export) cannot see a batch that writes meanwhile half-way.
  void read_as_one(const std::function<void()>& body);

  std::int64_t begin_batch(const experiments::Sweep& sweep);
  void finish_batch();

  bool has_run(const experiments::SweepPoint& point, std::uint64_t replication) override;
  void record(const experiments::RunOutcome& outcome) override;
  std::vector<std::pair<std::uint64_t, double>> values(const experiments::SweepPoint& point,
                                                       const std::string& kpi) override;
  void point_done(const experiments::SweepPoint& point) override;
  bool has_artifacts(const experiments::SweepPoint& point) override;
  void record_artifacts(const experiments::SweepPoint& point,
                        const std::map<std::string, std::string>& artifacts) override;

  // Copies every scenario, batch and run of another store that this one lacks, value for value.
  // Conflicting values of a run are an error unless `keep_on_conflict`.
  void merge_from(const std::string& other_path, bool keep_on_conflict = false);
  // Refuses, with its reason, a store merge_from would refuse to merge from: a merge of
  // several checks them all before the first is merged.
  static void check_mergeable(const std::string& other_path);
  // Recomputes point_kpis for every scenario.
  void refresh_summaries();

  SQLite::Database& db() { return *db_; }
  static std::string software_version();

 private:
  std::int64_t scenario_id(const experiments::SweepPoint& point);
  void summarize(std::int64_t scenario_id);
  template <class F>
  void when_free(F&& body);  // `body`, retried while another process holds the file
  template <class F>
  void write(F&& body);  // one IMMEDIATE transaction, retried while the file is busy
  void check(const std::string& path, Access access);
  void flush();  // commits the queued runs, in one transaction
  void insert(std::int64_t scenario_id, const experiments::RunOutcome& outcome);

  std::unique_ptr<SQLite::Database> db_;
  int schema_ = 0;
  std::int64_t batch_ = 0;
  std::map<std::string, std::int64_t> scenario_ids_;
  std::map<std::string, std::set<std::uint64_t>> done_;  // by hash, loaded on first use
  // record()'s statements, prepared once: preparing them per run was most of the store's CPU.
  // Declared after db_, so that they are finalised before it closes.
  std::unique_ptr<SQLite::Statement> insert_run_, insert_kpi_, insert_state_;
  // With their scenario's id: a queued run does not point into the caller's sweep.
  std::vector<std::pair<std::int64_t, experiments::RunOutcome>> queued_;
  double queued_work_s_ = 0;
};

}  // namespace cropline::reports
