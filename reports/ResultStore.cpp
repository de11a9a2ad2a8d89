#include "reports/ResultStore.hpp"

#include <chrono>
#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
#include <optional>
#include <thread>

#include <SQLiteCpp/Statement.h>
#include <SQLiteCpp/Transaction.h>
#include <fmt/chrono.h>
#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <sqlite3.h>
#include <unistd.h>

#include "engine/ConfidenceInterval.hpp"
#include "engine/InputError.hpp"
#include "engine/InputUncertainty.hpp"
#include "engine/IoError.hpp"
#include "models/calibration/CalibrationReport.hpp"
#include "models/line/KpiVocabulary.hpp"
#include "reports/OutputFile.hpp"
#include "reports/StoreError.hpp"

namespace cropline::reports {
namespace {

// Each step takes the schema from version i to i + 1.
const char* const kMigrations[] = {
    R"sql(
CREATE TABLE meta(key TEXT PRIMARY KEY, value TEXT NOT NULL);
CREATE TABLE batches(
  id INTEGER PRIMARY KEY, uid TEXT NOT NULL UNIQUE, name TEXT NOT NULL, sweep_text TEXT NOT NULL, sweep_hash TEXT NOT NULL,
  seed INTEGER NOT NULL, replications INTEGER NOT NULL, started TEXT NOT NULL, finished TEXT,
  software_version TEXT NOT NULL);
CREATE TABLE scenarios(
  id INTEGER PRIMARY KEY, hash TEXT NOT NULL UNIQUE, name TEXT NOT NULL, study TEXT NOT NULL,
  text TEXT NOT NULL, swept_values TEXT NOT NULL);
CREATE TABLE batch_scenarios(
  batch_id INTEGER NOT NULL REFERENCES batches(id) ON DELETE CASCADE,
  scenario_id INTEGER NOT NULL REFERENCES scenarios(id) ON DELETE CASCADE,
  PRIMARY KEY(batch_id, scenario_id));
CREATE TABLE runs(
  id INTEGER PRIMARY KEY, scenario_id INTEGER NOT NULL REFERENCES scenarios(id) ON DELETE CASCADE,
  replication INTEGER NOT NULL, seed INTEGER NOT NULL, status TEXT NOT NULL,
  wall_time_s REAL NOT NULL, events INTEGER NOT NULL, finished TEXT NOT NULL,
  batch_id INTEGER REFERENCES batches(id) ON DELETE SET NULL,
  UNIQUE(scenario_id, replication));
CREATE TABLE kpis(
  run_id INTEGER NOT NULL REFERENCES runs(id) ON DELETE CASCADE, name TEXT NOT NULL,
  value REAL NOT NULL, PRIMARY KEY(run_id, name));
CREATE TABLE machine_states(
  run_id INTEGER NOT NULL REFERENCES runs(id) ON DELETE CASCADE, machine TEXT NOT NULL,
  state TEXT NOT NULL, share REAL NOT NULL, PRIMARY KEY(run_id, machine, state));
CREATE TABLE point_kpis(
  scenario_id INTEGER NOT NULL REFERENCES scenarios(id) ON DELETE CASCADE, name TEXT NOT NULL,
  n INTEGER NOT NULL, mean REAL NOT NULL, stddev REAL, half_width REAL, ci_low REAL, ci_high REAL,
  PRIMARY KEY(scenario_id, name));
CREATE INDEX runs_by_batch ON runs(batch_id);
CREATE VIEW run_kpis AS
  SELECT s.hash, s.name AS scenario, s.study, s.swept_values, r.replication, r.seed, k.name, k.value
  FROM kpis k JOIN runs r ON r.id = k.run_id JOIN scenarios s ON s.id = r.scenario_id
  WHERE r.status = 'finished';
)sql",
    // 2: what the report shows is stored with the batch, not recomputed by the report.
    R"sql(
CREATE TABLE point_artifacts(
  scenario_id INTEGER NOT NULL REFERENCES scenarios(id) ON DELETE CASCADE, kind TEXT NOT NULL,
  content TEXT NOT NULL, software_version TEXT NOT NULL, PRIMARY KEY(scenario_id, kind));
ALTER TABLE batches ADD COLUMN calibration TEXT;
)sql",
    // 3: parameter uncertainty as a nested design; baselines a sweep names.
    R"sql(
ALTER TABLE scenarios ADD COLUMN outer_draws INTEGER NOT NULL DEFAULT 0;
ALTER TABLE point_kpis ADD COLUMN uncertainty_low REAL;
ALTER TABLE point_kpis ADD COLUMN uncertainty_high REAL;
ALTER TABLE point_kpis ADD COLUMN parameter_share REAL;
ALTER TABLE batches ADD COLUMN baselines TEXT;
)sql",
};

std::string now_utc() {
  return fmt::format(
      "{:%Y-%m-%dT%H:%M:%SZ}",
      fmt::gmtime(std::chrono::system_clock::to_time_t(std::chrono::system_clock::now())));
}

}  // namespace

std::string ResultStore::software_version() {
  return CROPLINE_VERSION;
}

namespace {

namespace fs = std::filesystem;

// The connection to a store, or a StoreError saying why there is none. A store is read in
// place even in a folder cropline cannot write: then immutably, which is right only when its
// journal holds nothing (a finished batch checkpoints it into the file).
std::unique_ptr<SQLite::Database> open_store(const std::string& path, ResultStore::Access access) {
  if (path.empty() || path == ":memory:" || path.rfind("file:", 0) == 0) {
    throw StoreError(fmt::format(
        "'{}' is not a file name: a results store must be a file, or nothing would be kept", path));
  }
  std::error_code ec;
  if (fs::is_directory(path, ec)) throw StoreError(fmt::format("{} is a folder", path));
  const bool exists = fs::exists(path, ec);
  if (access == ResultStore::Access::read && !exists) {
    throw StoreError(fmt::format("{} does not exist", path));
  }
  if (exists && !fs::is_regular_file(path, ec)) {
    throw StoreError(fmt::format("{} is not a regular file", path));
  }
  if (exists && fs::file_size(path, ec) > 0 && !OutputFile::is_sqlite(path)) {
    throw StoreError(fmt::format("{} is not a results store (it is not a SQLite database)", path));
  }
  // Such a file passed the test above only if it is empty or not there.
  if (const auto db = OutputFile::database_of(path)) {
    throw StoreError(fmt::format(
        "{} is a file of the SQLite database {}: a results store cannot be made there", path, *db));
  }
  try {
    if (access == ResultStore::Access::write) {
      return std::make_unique<SQLite::Database>(path, SQLite::OPEN_READWRITE | SQLite::OPEN_CREATE);
    }
    try {
      auto db = std::make_unique<SQLite::Database>(path, SQLite::OPEN_READONLY);
      (void)db->execAndGet("PRAGMA user_version");  // reading the WAL index needs the folder
      return db;
    } catch (const SQLite::Exception&) {
      const std::string wal = path + "-wal";
      if (fs::exists(wal, ec) && fs::file_size(wal, ec) > 0) {
        throw StoreError(fmt::format(
            "{} cannot be read where it is: its journal {} holds runs not yet in the file, and "
            "SQLite needs to write beside it to read them; copy both to a writable folder",
            path, wal));
      }
      return std::make_unique<SQLite::Database>("file:" + path + "?immutable=1",
                                                SQLite::OPEN_READONLY | SQLite::OPEN_URI);
    }
  } catch (const SQLite::Exception& e) {
    throw StoreError(fmt::format("{} cannot be opened: {}", path, e.what()));
  }
}

}  // namespace

ResultStore::ResultStore(const std::string& path, Access access) : db_(open_store(path, access)) {
  try {
    check(path, access);
  } catch (const SQLite::Exception& e) {
    const int code = e.getErrorCode();
    if (code == SQLITE_READONLY) throw StoreError(fmt::format("{} is read-only", path));
    if (code == SQLITE_NOTADB || code == SQLITE_CORRUPT) {
      throw StoreError(fmt::format("{} is damaged: {}", path, e.what()));
    }
    if (code == SQLITE_FULL) throw IoError(fmt::format("cannot write {}: the disk is full", path));
    throw StoreError(fmt::format("{}: {}", path, e.what()));
  }
}

void ResultStore::check(const std::string& path, Access access) {
  db_->setBusyTimeout(60000);
  // A store with a damaged page is refused before anything is read from or added to it. Another
  // batch opening the same new store may be making it a WAL store meanwhile: SQLite does not
  // always wait for that, so these first reads wait for it here.
  std::string health;
  int version = 0;
  when_free([&] {
    health = db_->execAndGet("PRAGMA quick_check").getString();
    version = db_->execAndGet("PRAGMA user_version").getInt();
  });
  if (health != "ok") throw StoreError(fmt::format("{} is damaged: {}", path, health));
  if (version > kSchemaVersion) {
    throw StoreError(fmt::format("{} has schema version {}, newer than this cropline's {}", path,
                                 version, kSchemaVersion));
  }
  if (access == Access::read) {
    schema_ = version;
    return;
  }
  // Switching a new store to WAL takes the file for itself: the same wait.
  when_free([&] { db_->exec("PRAGMA journal_mode = WAL"); });
  db_->exec("PRAGMA foreign_keys = ON");
  db_->exec("PRAGMA synchronous = NORMAL");
  write([&] {
    int v = db_->execAndGet("PRAGMA user_version").getInt();
    for (; v < kSchemaVersion; ++v) db_->exec(kMigrations[v]);
    schema_ = kSchemaVersion;
    db_->exec(fmt::format("PRAGMA user_version = {}", kSchemaVersion));
    SQLite::Statement meta(*db_, "INSERT OR REPLACE INTO meta(key, value) VALUES (?, ?)");
    meta.bind(1, "schema_version");
    meta.bind(2, std::to_string(kSchemaVersion));
    meta.exec();
    meta.reset();
    meta.bind(1, "software_version");
    meta.bind(2, software_version());
    meta.exec();
  });
}

ResultStore::~ResultStore() {
  // A batch that stops on an error keeps the runs it finished; a store that cannot take them
  // now loses only those, which a resumed batch computes again.
  try {
    flush();
  } catch (...) {
  }
}

template <class F>
void ResultStore::when_free(F&& body) {
  for (int attempt = 0;; ++attempt) {
    try {
      body();
      return;
    } catch (const SQLite::Exception& e) {
      const int code = e.getErrorCode();
      if ((code != SQLITE_BUSY && code != SQLITE_LOCKED) || attempt >= 20) throw;
      std::this_thread::sleep_for(std::chrono::milliseconds(50 * (attempt + 1)));
    }
  }
}

template <class F>
void ResultStore::write(F&& body) {
  when_free([&] {
    SQLite::Transaction t(*db_, SQLite::TransactionBehavior::IMMEDIATE);
    body();
    t.commit();
  });
}

std::int64_t ResultStore::begin_batch(const experiments::Sweep& sweep) {
  write([&] {
    // The same sweep by the same software and calibration is the same batch: a resumed or
    // repeated batch carries on under its id instead of appearing twice in the report.
    const std::string calibration = models::CalibrationReport::json().dump();
    SQLite::Statement same(*db_,
                           "SELECT id FROM batches WHERE sweep_hash = ? AND seed = ? AND "
                           "replications = ? AND software_version = ? AND calibration = ? "
                           "ORDER BY id DESC LIMIT 1");
    same.bind(1, experiments::Sweep::hash_text(sweep.text));
    same.bind(2, static_cast<std::int64_t>(sweep.seed));
    same.bind(3, static_cast<std::int64_t>(sweep.replications));
    same.bind(4, software_version());
    same.bind(5, calibration);
    if (same.executeStep()) {
      batch_ = same.getColumn(0).getInt64();
      return;
    }
    SQLite::Statement s(
        *db_,
        "INSERT INTO batches(uid, name, sweep_text, sweep_hash, seed, replications, "
        "started, software_version, calibration, baselines) VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, "
        "?)");
    // Unique across machines and processes, so that merged shards keep their batches apart.
    const auto ns = std::chrono::system_clock::now().time_since_epoch().count();
    s.bind(1, experiments::Sweep::hash_text(fmt::format("{}/{}/{}/{}", sweep.text, ::getpid(), ns,
                                                        reinterpret_cast<std::uintptr_t>(this))));
    s.bind(2, sweep.name);
    s.bind(3, sweep.text);
    s.bind(4, experiments::Sweep::hash_text(sweep.text));
    s.bind(5, static_cast<std::int64_t>(sweep.seed));
    s.bind(6, static_cast<std::int64_t>(sweep.replications));
    s.bind(7, now_utc());
    s.bind(8, software_version());
    s.bind(9, calibration);
    s.bind(10, nlohmann::json(sweep.baselines).dump());
    s.exec();
    batch_ = db_->getLastInsertRowid();
    for (const auto& p : sweep.points) {
      SQLite::Statement link(
          *db_, "INSERT OR IGNORE INTO batch_scenarios(batch_id, scenario_id) VALUES (?, ?)");
      link.bind(1, batch_);
      link.bind(2, scenario_id(p));
      link.exec();
    }
  });
  return batch_;
}

void ResultStore::finish_batch() {
  flush();
  write([&] {
    SQLite::Statement s(*db_, "UPDATE batches SET finished = ? WHERE id = ?");
    s.bind(1, now_utc());
    s.bind(2, batch_);
    s.exec();
  });
  // Everything into the file itself, so that the store reads whole wherever it is copied,
  // even from a read-only folder. Other writers may hold the journal: then it stays.
  try {
    db_->exec("PRAGMA wal_checkpoint(TRUNCATE)");
  } catch (const SQLite::Exception&) {
  }
}

std::int64_t ResultStore::scenario_id(const experiments::SweepPoint& p) {
  if (const auto it = scenario_ids_.find(p.hash); it != scenario_ids_.end()) return it->second;
  SQLite::Statement ins(*db_,
                        "INSERT OR IGNORE INTO scenarios(hash, name, study, text, swept_values, "
                        "outer_draws) VALUES (?, ?, ?, ?, ?, ?)");
  ins.bind(1, p.hash);
  ins.bind(2, p.scenario.name);
  ins.bind(3, p.study_name);
  ins.bind(4, p.resolved_text);
  ins.bind(5, nlohmann::json(p.values).dump());
  ins.bind(6, static_cast<std::int64_t>(
                  p.scenario.run.parameter_uncertainty ? p.scenario.run.outer_draws : 0));
  ins.exec();
  SQLite::Statement get(*db_, "SELECT id FROM scenarios WHERE hash = ?");
  get.bind(1, p.hash);
  get.executeStep();
  const std::int64_t id = get.getColumn(0).getInt64();
  scenario_ids_[p.hash] = id;
  return id;
}

bool ResultStore::has_run(const experiments::SweepPoint& p, std::uint64_t replication) {
  auto it = done_.find(p.hash);
  if (it == done_.end()) {
    std::set<std::uint64_t> reps;
    SQLite::Statement q(*db_,
                        "SELECT r.replication FROM runs r JOIN scenarios s ON s.id = r.scenario_id "
                        "WHERE s.hash = ? AND r.status = 'finished'");
    q.bind(1, p.hash);
    while (q.executeStep()) reps.insert(static_cast<std::uint64_t>(q.getColumn(0).getInt64()));
    it = done_.emplace(p.hash, std::move(reps)).first;
  }
  return it->second.contains(replication);
}

void ResultStore::record(const experiments::RunOutcome& o) {
  std::int64_t sid = 0;
  if (const auto it = scenario_ids_.find(o.point->hash); it != scenario_ids_.end()) {
    sid = it->second;
  } else {
    write([&] { sid = scenario_id(*o.point); });
  }
  queued_.emplace_back(sid, o).second.point = nullptr;
  queued_work_s_ += o.wall_time_s;
  done_[o.point->hash].insert(o.replication);
  if (queued_work_s_ >= kFlushWork || queued_.size() >= kFlushRuns) flush();
}

void ResultStore::flush() {
  if (queued_.empty()) return;
  write([&] {
    for (const auto& [sid, o] : queued_) insert(sid, o);
  });
  queued_.clear();
  queued_work_s_ = 0;
}

// One run's rows, inside the caller's transaction.
void ResultStore::insert(std::int64_t sid, const experiments::RunOutcome& o) {
  if (!insert_run_) {
    insert_run_ = std::make_unique<SQLite::Statement>(
        *db_,
        "INSERT OR IGNORE INTO runs(scenario_id, replication, seed, status, wall_time_s, events, "
        "finished, batch_id) VALUES (?, ?, ?, 'finished', ?, ?, ?, ?)");
    insert_kpi_ = std::make_unique<SQLite::Statement>(
        *db_, "INSERT INTO kpis(run_id, name, value) VALUES (?, ?, ?)");
    insert_state_ = std::make_unique<SQLite::Statement>(
        *db_, "INSERT INTO machine_states(run_id, machine, state, share) VALUES (?, ?, ?, ?)");
  }
  SQLite::Statement& run = *insert_run_;
  run.reset();  // also after a busy retry
  run.bind(1, sid);
  run.bind(2, static_cast<std::int64_t>(o.replication));
  run.bind(3, static_cast<std::int64_t>(o.seed));
  run.bind(4, o.wall_time_s);
  run.bind(5, static_cast<std::int64_t>(o.events));
  run.bind(6, now_utc());
  if (batch_ != 0) {
    run.bind(7, batch_);
  } else {
    run.bind(7);
  }
  if (run.exec() == 0) return;  // another batch stored this run already
  const std::int64_t run_id = db_->getLastInsertRowid();
  SQLite::Statement& kpi = *insert_kpi_;
  for (const auto& [name, value] : o.kpis) {
    kpi.reset();
    kpi.bind(1, run_id);
    kpi.bind(2, name);
    kpi.bind(3, value);
    kpi.exec();
  }
  SQLite::Statement& st = *insert_state_;
  for (const auto& [machine, state, share] : o.machine_states) {
    st.reset();
    st.bind(1, run_id);
    st.bind(2, machine);
    st.bind(3, state);
    st.bind(4, share);
    st.exec();
  }
}

std::vector<std::pair<std::uint64_t, double>> ResultStore::values(const experiments::SweepPoint& p,
                                                                  const std::string& kpi) {
  flush();
  SQLite::Statement q(*db_,
                      "SELECT r.replication, k.value FROM kpis k JOIN runs r ON r.id = k.run_id "
                      "JOIN scenarios s ON s.id = r.scenario_id WHERE s.hash = ? AND k.name = ? "
                      "ORDER BY r.replication");
  q.bind(1, p.hash);
  q.bind(2, kpi);
  std::vector<std::pair<std::uint64_t, double>> out;
  while (q.executeStep()) {
    out.emplace_back(static_cast<std::uint64_t>(q.getColumn(0).getInt64()),
                     q.getColumn(1).getDouble());
  }
  return out;
}

void ResultStore::summarize(std::int64_t sid) {
  SQLite::Statement d(*db_, "SELECT outer_draws FROM scenarios WHERE id = ?");
  d.bind(1, sid);
  const std::int64_t draws = d.executeStep() ? d.getColumn(0).getInt64() : 0;
  std::map<std::string, std::vector<std::pair<std::uint64_t, double>>> by_name;
  SQLite::Statement q(*db_,
                      "SELECT k.name, r.replication, k.value FROM kpis k JOIN runs r ON r.id = "
                      "k.run_id WHERE r.scenario_id = ? AND r.status = 'finished' ORDER BY "
                      "r.replication");
  q.bind(1, sid);
  while (q.executeStep()) {
    by_name[q.getColumn(0).getString()].emplace_back(
        static_cast<std::uint64_t>(q.getColumn(1).getInt64()), q.getColumn(2).getDouble());
  }
  SQLite::Statement del(*db_, "DELETE FROM point_kpis WHERE scenario_id = ?");
  del.bind(1, sid);
  del.exec();
  SQLite::Statement ins(*db_,
                        "INSERT INTO point_kpis(scenario_id, name, n, mean, stddev, half_width, "
                        "ci_low, ci_high, uncertainty_low, uncertainty_high, parameter_share) "
                        "VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)");
  for (const auto& [name, values] : by_name) {
    const auto [lowest, highest] = models::KpiVocabulary::range(name);
    // The nested design's runs: run r at draw r mod outer_draws.
    const auto outer = static_cast<std::uint64_t>(draws);
    const engine::ConfidenceInterval ci =
        models::KpiVocabulary::resolved(engine::InputUncertainty::mean_interval(values, outer),
                                        name, by_name)
            .within(lowest, highest);
    std::optional<engine::InputUncertainty> u;
    if (draws > 0) u = engine::InputUncertainty::of(values, outer, lowest, highest);
    ins.bind(1, sid);
    ins.bind(2, name);
    ins.bind(3, static_cast<std::int64_t>(ci.n));
    ins.bind(4, ci.mean);
    auto nullable = [&](int col, double x) {
      if (std::isnan(x)) {
        ins.bind(col);
      } else {
        ins.bind(col, x);
      }
    };
    nullable(5, ci.stddev);
    nullable(6, ci.half_width);
    nullable(7, ci.lower());
    nullable(8, ci.upper());
    const double none = std::numeric_limits<double>::quiet_NaN();
    nullable(9, u ? u->low : none);
    nullable(10, u ? u->high : none);
    nullable(11, u ? u->parameter_share() : none);
    ins.exec();
    ins.reset();
  }
}

void ResultStore::point_done(const experiments::SweepPoint& p) {
  flush();
  write([&] { summarize(scenario_id(p)); });
}

void ResultStore::refresh_summaries() {
  flush();
  write([&] {
    std::vector<std::int64_t> ids;
    SQLite::Statement q(*db_, "SELECT id FROM scenarios");
    while (q.executeStep()) ids.push_back(q.getColumn(0).getInt64());
    for (const std::int64_t id : ids) summarize(id);
  });
}

void ResultStore::check_mergeable(const std::string& other) {
  // Read it as a store: a file that is not one is refused with its reason.
  const ResultStore check(other, Access::read);
  if (check.schema() != kSchemaVersion) {
    throw StoreError(fmt::format(
        "{} has schema version {} and this store {}: merge stores of one version (a batch "
        "run into {} brings it up to date)",
        other, check.schema(), kSchemaVersion, other));
  }
}

void ResultStore::merge_from(const std::string& other, bool keep_on_conflict) {
  flush();
  if (OutputFile::same_file(db_->getFilename(), other)) {
    throw StoreError(fmt::format("{} is the store being merged into", other));
  }
  check_mergeable(other);
  {
    SQLite::Statement attach(*db_, "ATTACH DATABASE ? AS src");
    attach.bind(1, other);
    attach.exec();
  }
  // A run both stores hold with another value of a KPI is a conflict: the two cannot come
  // from the same point and replication of one cropline, and neither may win silently.
  std::optional<std::string> conflict;
  try {
    SQLite::Statement q(*db_, R"sql(
SELECT s.hash, r.replication, k.name, k.value, mk.value FROM src.kpis k
  JOIN src.runs r ON r.id = k.run_id JOIN src.scenarios s ON s.id = r.scenario_id
  JOIN main.scenarios ms ON ms.hash = s.hash
  JOIN main.runs mr ON mr.scenario_id = ms.id AND mr.replication = r.replication
  JOIN main.kpis mk ON mk.run_id = mr.id AND mk.name = k.name
  WHERE mk.value <> k.value LIMIT 1)sql");
    if (q.executeStep()) {
      conflict = fmt::format(
          "{} and {} disagree on point {} replication {}: {} is {} in one and {} in the other; "
          "merge with --keep-existing to keep the values already here",
          other, db_->getFilename(), q.getColumn(0).getString(), q.getColumn(1).getInt64(),
          q.getColumn(2).getString(), q.getColumn(3).getDouble(), q.getColumn(4).getDouble());
    }
  } catch (...) {
    db_->exec("DETACH DATABASE src");
    throw;
  }
  if (conflict && !keep_on_conflict) {
    db_->exec("DETACH DATABASE src");
    throw StoreError(*conflict);
  }
  try {
    write([&] {
      db_->exec(R"sql(
INSERT OR IGNORE INTO scenarios(hash, name, study, text, swept_values, outer_draws)
  SELECT hash, name, study, text, swept_values, outer_draws FROM src.scenarios;
CREATE TEMP TABLE batch_map(src_id INTEGER PRIMARY KEY, dst_id INTEGER);
INSERT OR IGNORE INTO batches(uid, name, sweep_text, sweep_hash, seed, replications, started, finished, software_version, calibration, baselines)
  SELECT uid, name, sweep_text, sweep_hash, seed, replications, started, finished, software_version, calibration, baselines
  FROM src.batches;
INSERT OR IGNORE INTO point_artifacts(scenario_id, kind, content, software_version)
  SELECT ms.id, a.kind, a.content, a.software_version FROM src.point_artifacts a
  JOIN src.scenarios s ON s.id = a.scenario_id JOIN main.scenarios ms ON ms.hash = s.hash;
INSERT INTO batch_map(src_id, dst_id)
  SELECT b.id, m.id FROM src.batches b JOIN main.batches m ON m.uid = b.uid;
INSERT OR IGNORE INTO batch_scenarios(batch_id, scenario_id)
  SELECT bm.dst_id, ms.id FROM src.batch_scenarios bs JOIN batch_map bm ON bm.src_id = bs.batch_id
  JOIN src.scenarios s ON s.id = bs.scenario_id JOIN main.scenarios ms ON ms.hash = s.hash;
INSERT OR IGNORE INTO runs(scenario_id, replication, seed, status, wall_time_s, events, finished, batch_id)
  SELECT ms.id, r.replication, r.seed, r.status, r.wall_time_s, r.events, r.finished, bm.dst_id
  FROM src.runs r JOIN src.scenarios s ON s.id = r.scenario_id JOIN main.scenarios ms ON ms.hash = s.hash
  LEFT JOIN batch_map bm ON bm.src_id = r.batch_id;
INSERT OR IGNORE INTO kpis(run_id, name, value)
  SELECT mr.id, k.name, k.value FROM src.kpis k JOIN src.runs r ON r.id = k.run_id
  JOIN src.scenarios s ON s.id = r.scenario_id JOIN main.scenarios ms ON ms.hash = s.hash
  JOIN main.runs mr ON mr.scenario_id = ms.id AND mr.replication = r.replication;
INSERT OR IGNORE INTO machine_states(run_id, machine, state, share)
  SELECT mr.id, m.machine, m.state, m.share FROM src.machine_states m JOIN src.runs r ON r.id = m.run_id
  JOIN src.scenarios s ON s.id = r.scenario_id JOIN main.scenarios ms ON ms.hash = s.hash
  JOIN main.runs mr ON mr.scenario_id = ms.id AND mr.replication = r.replication;
DROP TABLE batch_map;
)sql");
    });
  } catch (...) {
    db_->exec("DETACH DATABASE src");
    throw;
  }
  db_->exec("DETACH DATABASE src");
  refresh_summaries();
  scenario_ids_.clear();
  done_.clear();
}

bool ResultStore::has_artifacts(const experiments::SweepPoint& p) {
  SQLite::Statement q(*db_,
                      "SELECT COUNT(*) FROM point_artifacts a JOIN scenarios s ON s.id = "
                      "a.scenario_id WHERE s.hash = ? AND a.kind != 'stopping'");
  q.bind(1, p.hash);
  return q.executeStep() && q.getColumn(0).getInt64() > 0;
}

void ResultStore::record_artifacts(const experiments::SweepPoint& p,
                                   const std::map<std::string, std::string>& artifacts) {
  write([&] {
    const std::int64_t sid = scenario_id(p);
    SQLite::Statement ins(*db_,
                          "INSERT OR REPLACE INTO point_artifacts(scenario_id, kind, content, "
                          "software_version) VALUES (?, ?, ?, ?)");
    for (const auto& [kind, content] : artifacts) {
      ins.bind(1, sid);
      ins.bind(2, kind);
      ins.bind(3, content);
      ins.bind(4, software_version());
      ins.exec();
      ins.reset();
    }
  });
}

ResultStore::Batch ResultStore::batch(std::optional<std::int64_t> id) {
  if (!id) {
    // The latest: the batch finished (or, unfinished, started) last, which a repeated batch
    // that kept its id can be.
    SQLite::Statement q(*db_,
                        "SELECT id FROM batches ORDER BY COALESCE(finished, started) DESC, id "
                        "DESC LIMIT 1");
    if (!q.executeStep() || q.getColumn(0).isNull()) {
      throw InputError(fmt::format("{} holds no batch", db_->getFilename()));
    }
    id = q.getColumn(0).getInt64();
  }
  SQLite::Statement q(*db_, fmt::format("SELECT name, sweep_text, seed, replications, started, "
                                        "finished, software_version, {}, {} FROM batches WHERE "
                                        "id = ?",
                                        schema_ >= 2 ? "calibration" : "NULL",
                                        schema_ >= 3 ? "baselines" : "NULL"));
  q.bind(1, *id);
  if (!q.executeStep()) {
    throw InputError(fmt::format("{} has no batch {}", db_->getFilename(), *id));
  }
  Batch b;
  b.id = *id;
  b.name = q.getColumn(0).getString();
  b.sweep_text = q.getColumn(1).getString();
  b.seed = q.getColumn(2).getInt64();
  b.replications = q.getColumn(3).getInt64();
  b.started = q.getColumn(4).getString();
  if (!q.getColumn(5).isNull()) b.finished = q.getColumn(5).getString();
  b.software_version = q.getColumn(6).getString();
  if (!q.getColumn(7).isNull()) b.calibration = q.getColumn(7).getString();
  if (!q.getColumn(8).isNull()) b.baselines = q.getColumn(8).getString();
  return b;
}

std::vector<ResultStore::Point> ResultStore::points(std::int64_t batch_id) {
  flush();
  std::vector<Point> out;
  SQLite::Statement q(
      *db_,
      fmt::format("SELECT s.id, s.study, s.hash, s.name, s.swept_values, s.text, {} FROM "
                  "scenarios s JOIN batch_scenarios b ON b.scenario_id = s.id WHERE b.batch_id "
                  "= ? ORDER BY s.id",
                  schema_ >= 3 ? "s.outer_draws" : "0"));
  q.bind(1, batch_id);
  while (q.executeStep()) {
    Point p;
    p.id = q.getColumn(0).getInt64();
    p.study = q.getColumn(1).getString();
    p.hash = q.getColumn(2).getString();
    p.name = q.getColumn(3).getString();
    p.swept_values = q.getColumn(4).getString();
    p.text = q.getColumn(5).getString();
    p.outer_draws = q.getColumn(6).getInt64();
    out.push_back(std::move(p));
  }
  SQLite::Statement k(
      *db_,
      fmt::format("SELECT name, n, mean, ci_low, ci_high, half_width, {} FROM point_kpis WHERE "
                  "scenario_id = ?",
                  schema_ >= 3 ? "uncertainty_low, uncertainty_high, parameter_share"
                               : "NULL, NULL, NULL"));
  for (Point& p : out) {
    k.bind(1, p.id);
    while (k.executeStep()) {
      Summary s;
      s.n = k.getColumn(1).getInt64();
      s.mean = k.getColumn(2).getDouble();
      s.low = k.getColumn(3).isNull() ? s.mean : k.getColumn(3).getDouble();
      s.high = k.getColumn(4).isNull() ? s.mean : k.getColumn(4).getDouble();
      s.half_width = k.getColumn(5).isNull() ? 0.0 : k.getColumn(5).getDouble();
      if (!k.getColumn(6).isNull()) s.uncertainty_low = k.getColumn(6).getDouble();
      if (!k.getColumn(7).isNull()) s.uncertainty_high = k.getColumn(7).getDouble();
      if (!k.getColumn(8).isNull()) s.parameter_share = k.getColumn(8).getDouble();
      p.kpis[k.getColumn(0).getString()] = s;
    }
    k.reset();
  }
  if (schema_ >= 2) {
    SQLite::Statement a(*db_, "SELECT kind, content FROM point_artifacts WHERE scenario_id = ?");
    for (Point& p : out) {
      a.bind(1, p.id);
      while (a.executeStep()) p.artifacts[a.getColumn(0).getString()] = a.getColumn(1).getString();
      a.reset();
    }
  }
  return out;
}

std::map<std::uint64_t, double> ResultStore::run_values(std::int64_t scenario_id,
                                                        const std::string& kpi) {
  flush();
  SQLite::Statement q(*db_,
                      "SELECT r.replication, k.value FROM kpis k JOIN runs r ON r.id = k.run_id "
                      "WHERE r.scenario_id = ? AND r.status = 'finished' AND k.name = ?");
  q.bind(1, scenario_id);
  q.bind(2, kpi);
  std::map<std::uint64_t, double> out;
  while (q.executeStep()) {
    out[static_cast<std::uint64_t>(q.getColumn(0).getInt64())] = q.getColumn(1).getDouble();
  }
  return out;
}

std::vector<ResultStore::MachineShare> ResultStore::machine_shares(std::int64_t scenario_id) {
  flush();
  SQLite::Statement q(*db_,
                      "SELECT m.machine, m.state, AVG(m.share) FROM machine_states m JOIN runs r "
                      "ON r.id = m.run_id WHERE r.scenario_id = ? GROUP BY m.machine, m.state");
  q.bind(1, scenario_id);
  std::vector<MachineShare> out;
  while (q.executeStep()) {
    out.push_back(
        {q.getColumn(0).getString(), q.getColumn(1).getString(), q.getColumn(2).getDouble()});
  }
  return out;
}

namespace {

void read_rows(SQLite::Statement& q, const ResultStore::RowReader& reader) {
  const int n = q.getColumnCount();
  ResultStore::Columns columns;
  for (int c = 0; c < n; ++c) columns.emplace_back(q.getColumnName(c));
  reader.columns(columns);
  ResultStore::Row row(static_cast<std::size_t>(n));
  while (q.executeStep()) {
    for (int c = 0; c < n; ++c) {
      const SQLite::Column col = q.getColumn(c);
      nlohmann::json& v = row[static_cast<std::size_t>(c)];
      if (col.isNull()) {
        v = nullptr;
      } else if (col.isFloat()) {
        v = col.getDouble();
      } else if (col.isInteger()) {
        v = col.getInt64();
      } else {
        v = col.getString();
      }
    }
    reader.row(row);
  }
}

// An export table's query, around the test that keeps the points of batch ?1 (or every point,
// ?1 NULL) among the scenarios `s`.
std::string table_query(ResultStore::Table table) {
  const std::string of_the_batch =
      "(?1 IS NULL OR s.id IN (SELECT scenario_id FROM batch_scenarios WHERE batch_id = ?1))";
  switch (table) {
    case ResultStore::Table::points:
      return "SELECT s.study, s.hash, s.swept_values, p.name, p.n, p.mean, p.stddev, "
             "p.half_width, p.ci_low, p.ci_high FROM point_kpis p JOIN scenarios s ON s.id = "
             "p.scenario_id WHERE " +
             of_the_batch + " ORDER BY s.study, s.id, p.name";
    case ResultStore::Table::runs:
      return "SELECT study, hash, swept_values, replication, seed, name, value FROM run_kpis "
             "WHERE hash IN (SELECT s.hash FROM scenarios s WHERE " +
             of_the_batch + ") ORDER BY study, hash, replication, name";
    case ResultStore::Table::states:
      break;  // below, so that every path returns
  }
  return "SELECT s.study, s.hash, s.swept_values, m.machine, m.state, COUNT(*) AS n, "
         "AVG(m.share) AS share FROM machine_states m JOIN runs r ON r.id = m.run_id JOIN "
         "scenarios s ON s.id = r.scenario_id WHERE r.status = 'finished' AND " +
         of_the_batch +
         " GROUP BY s.id, m.machine, m.state ORDER BY s.study, s.id, m.machine, m.state";
}

}  // namespace

void ResultStore::rows(Table table, const RowReader& reader, std::optional<std::int64_t> batch_id) {
  flush();
  if (batch_id) (void)batch(batch_id);  // refused, by its id, if there is none
  SQLite::Statement q(*db_, table_query(table));
  if (batch_id) q.bind(1, *batch_id);
  read_rows(q, reader);
}

void ResultStore::read_as_one(const std::function<void()>& body) {
  flush();
  db_->exec("BEGIN");
  try {
    body();
  } catch (...) {
    try {
      db_->exec("ROLLBACK");
    } catch (const SQLite::Exception&) {
      // The first failure is the one to tell; a read has nothing to undo.
    }
    throw;
  }
  db_->exec("COMMIT");
}

}  // namespace cropline::reports
