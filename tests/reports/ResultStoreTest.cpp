#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "experiments/BatchRunner.hpp"
#include "experiments/Sweep.hpp"
#include <SQLiteCpp/Statement.h>
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "engine/ConfidenceInterval.hpp"
#include "reports/ResultStore.hpp"
#include "reports/StoreError.hpp"
#include "scenarios/Precision.hpp"

namespace cropline::reports {
namespace {

namespace fs = std::filesystem;

std::string fresh(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("cropline_" + name + ".db");
  for (const char* ext : {"", "-wal", "-shm"}) fs::remove(p.string() + ext);
  return p.string();
}

const experiments::Sweep& sweep() {
  static const experiments::Sweep s =
      experiments::Sweep::load_file(CROPLINE_SWEEPS_DIR "/examples.toml");
  return s;
}

experiments::BatchRunner::Stats batch(const std::string& db, unsigned jobs,
                                      experiments::BatchRunner::Shard shard = {}) {
  ResultStore store(db);
  store.begin_batch(sweep());
  experiments::BatchRunner runner(sweep(), store, {jobs, shard, {}, {}});
  const auto stats = runner.run();
  store.finish_batch();
  return stats;
}

// Every KPI of every run, by scenario hash and replication: what "identical results" means.
std::vector<std::string> kpi_rows(const std::string& db) {
  SQLite::Database d(db, SQLite::OPEN_READONLY);
  SQLite::Statement q(d,
                      "SELECT hash, replication, name, printf('%.17g', value) FROM run_kpis "
                      "ORDER BY hash, replication, name");
  std::vector<std::string> rows;
  while (q.executeStep()) {
    rows.push_back(q.getColumn(0).getString() + " " + q.getColumn(1).getString() + " " +
                   q.getColumn(2).getString() + " " + q.getColumn(3).getString());
  }
  return rows;
}

std::int64_t count(const std::string& db, const char* sql) {
  SQLite::Database d(db, SQLite::OPEN_READONLY);
  return d.execAndGet(sql).getInt64();
}

TEST(ResultStore, OneAndTwoThreadsStoreTheSameValues) {
  const std::string a = fresh("jobs1"), b = fresh("jobs2");
  EXPECT_EQ(batch(a, 1).ran, 24u);
  EXPECT_EQ(batch(b, 2).ran, 24u);
  const auto rows = kpi_rows(a);
  // Five line KPIs a run, the items of its source and its sink, and four for each of the
  // three-station line's two buffers.
  EXPECT_EQ(rows.size(), 12u * (5 + 2 + 2 * 4) + 12u * (5 + 2));
  EXPECT_EQ(rows, kpi_rows(b));
  // Five states for each machine: 4 in the three-station line (feed and three stations), 2 for
  // the unreliable machine (feed and press), 12 runs each.
  EXPECT_EQ(count(a, "SELECT COUNT(*) FROM machine_states"), (4 + 2) * 5 * 12);
}

TEST(ResultStore, ResumeAddsEachMissingRunOnce) {
  const std::string db = fresh("resume");
  batch(db, 2);
  {
    SQLite::Database d(db, SQLite::OPEN_READWRITE);
    d.exec("PRAGMA foreign_keys = ON");
    d.exec("DELETE FROM runs WHERE replication IN (1, 3)");
  }
  EXPECT_EQ(count(db, "SELECT COUNT(*) FROM runs"), 12);
  const auto stats = batch(db, 2);
  EXPECT_EQ(stats.ran, 12u);
  EXPECT_EQ(stats.skipped, 12u);
  EXPECT_EQ(count(db, "SELECT COUNT(*) FROM runs"), 24);
  EXPECT_EQ(
      count(db, "SELECT COUNT(*) FROM (SELECT scenario_id, replication FROM runs GROUP BY 1, 2)"),
      24);
  EXPECT_EQ(kpi_rows(db), kpi_rows([] {
              const std::string full = fresh("resume_full");
              batch(full, 1);
              return full;
            }()));
  // The resumed batch is the batch it resumes, not a second one.
  EXPECT_EQ(count(db, "SELECT COUNT(*) FROM batches"), 1);
  EXPECT_EQ(count(db, "SELECT COUNT(*) FROM batches WHERE finished IS NOT NULL"), 1);
}

TEST(ResultStore, ShardsMergeToTheSameValues) {
  const std::string whole = fresh("whole"), s1 = fresh("shard1"), s2 = fresh("shard2"),
                    merged = fresh("merged");
  batch(whole, 2);
  const auto a = batch(s1, 2, {0, 2});
  const auto b = batch(s2, 2, {1, 2});
  EXPECT_EQ(a.ran + b.ran, 24u);
  EXPECT_GT(a.ran, 0u);
  EXPECT_GT(b.ran, 0u);
  {
    ResultStore m(merged);
    m.merge_from(s1);
    m.merge_from(s2);
    m.merge_from(s2);  // merging twice adds nothing
  }
  EXPECT_EQ(kpi_rows(merged), kpi_rows(whole));
  EXPECT_EQ(count(merged, "SELECT COUNT(*) FROM batches"), 2);
  EXPECT_EQ(count(merged, "SELECT COUNT(*) FROM point_kpis WHERE name = 'throughput_per_h'"), 6);
}

// Reads made together see one state of the file, whatever a writer commits meanwhile; one
// that fails leaves the store ready for the next.
TEST(ResultStore, ReadsMadeAsOneSeeOneSnapshot) {
  const std::string db = fresh("snapshot");
  batch(db, 1);
  ResultStore reader(db, ResultStore::Access::read);
  const auto rows = [&] {
    std::size_t n = 0;
    reader.rows(ResultStore::Table::runs,
                {[](const ResultStore::Columns&) {}, [&](const ResultStore::Row&) { ++n; }});
    return n;
  };
  const std::size_t before = rows();
  ASSERT_EQ(before, 12u * (5 + 2 + 2 * 4) + 12u * (5 + 2));
  reader.read_as_one([&] {
    EXPECT_EQ(rows(), before);
    SQLite::Database writer(db, SQLite::OPEN_READWRITE);
    writer.exec("DELETE FROM kpis WHERE run_id = (SELECT MIN(id) FROM runs)");
    EXPECT_EQ(rows(), before);
  });
  EXPECT_LT(rows(), before);
  EXPECT_THROW(reader.read_as_one([] { throw std::runtime_error("a failed read"); }),
               std::runtime_error);
  std::size_t again = 0;
  reader.read_as_one([&] { again = rows(); });
  EXPECT_EQ(again, rows());
}

TEST(ResultStore, AConflictingRunIsNotMergedSilently) {
  const std::string a = fresh("conflict_a"), b = fresh("conflict_b");
  batch(a, 1);
  batch(b, 1);
  {
    SQLite::Database d(b, SQLite::OPEN_READWRITE);
    d.exec("UPDATE kpis SET value = value + 1 WHERE name = 'throughput_per_h'");
  }
  const auto before = kpi_rows(a);
  {
    ResultStore m(a);
    try {
      m.merge_from(b);
      FAIL();
    } catch (const StoreError& e) {
      EXPECT_NE(std::string(e.what()).find("disagree on point"), std::string::npos) << e.what();
    }
    m.merge_from(b, true);  // keeping what is already there
  }
  EXPECT_EQ(kpi_rows(a), before);
  ResultStore m(a);
  EXPECT_THROW(m.merge_from(a), StoreError);  // itself
}

TEST(ResultStore, ANestedPointIsSummarisedOverItsDraws) {
  const experiments::Sweep sweep =
      experiments::Sweep::load_file(CROPLINE_SWEEPS_DIR "/uncertain_broccoli.toml");
  const std::string db = fresh("nested");
  {
    ResultStore store(db);
    store.begin_batch(sweep);
    experiments::BatchRunner(sweep, store, {2, {}, {}, {}}).run();
    store.finish_batch();
  }
  // 3 points x 2 replications x 5 draws.
  EXPECT_EQ(count(db, "SELECT COUNT(*) FROM runs"), 30);
  ResultStore store(db, ResultStore::Access::read);
  const auto batch = store.batch({});
  EXPECT_EQ(batch.baselines, R"({"speed":{"component.picker.arm_speed":"3.4 m/s"}})");
  for (const auto& p : store.points(batch.id)) {
    EXPECT_EQ(p.outer_draws, 5);
    const auto& k = p.kpis.at("success_rate");
    // The interval is over the 5 draw means; their mean is the mean of the runs (balanced).
    EXPECT_EQ(k.n, 5);
    const auto runs = store.run_values(p.id, "success_rate");
    std::vector<std::vector<double>> by_draw(5);
    double sum = 0;
    for (const auto& [r, v] : runs) {
      by_draw[r % 5].push_back(v);
      sum += v;
    }
    EXPECT_NEAR(k.mean, sum / 10, 1e-12);
    std::vector<double> means;
    for (const auto& d : by_draw) means.push_back((d[0] + d[1]) / 2);
    EXPECT_NEAR(k.half_width, engine::ConfidenceInterval::student_t(means).half_width, 1e-12);
    ASSERT_TRUE(k.uncertainty_low && k.uncertainty_high && k.parameter_share);
    EXPECT_LT(*k.uncertainty_low, k.mean);
    EXPECT_GT(*k.uncertainty_high, k.mean);
    EXPECT_LE(*k.uncertainty_high, 1.0);
    // Each group's variance of each KPI, stored when the batch ran.
    const auto u = nlohmann::json::parse(p.artifacts.at("uncertainty"));
    EXPECT_GT(u["success_rate"]["broccoli.diameter"].get<double>(), 0.0);
    EXPECT_EQ(u["success_rate"]["broccoli.damage"].get<double>(), 0.0);
  }
}

TEST(ResultStore, AStoreOfSchemaTwoIsMigratedWhenABatchWritesToIt) {
  const std::string db = fresh("schema2");
  batch(db, 1);
  {
    // What a store of schema 2 lacked.
    SQLite::Database d(db, SQLite::OPEN_READWRITE);
    d.exec(
        "ALTER TABLE scenarios DROP COLUMN outer_draws; ALTER TABLE point_kpis DROP COLUMN "
        "uncertainty_low; ALTER TABLE point_kpis DROP COLUMN uncertainty_high; ALTER TABLE "
        "point_kpis DROP COLUMN parameter_share; ALTER TABLE batches DROP COLUMN baselines; "
        "PRAGMA user_version = 2");
  }
  {
    // Read as it is: its points have no posterior draws.
    ResultStore old(db, ResultStore::Access::read);
    EXPECT_EQ(old.schema(), 2);
    for (const auto& p : old.points(old.batch({}).id)) EXPECT_EQ(p.outer_draws, 0);
  }
  const experiments::Sweep nested =
      experiments::Sweep::load_file(CROPLINE_SWEEPS_DIR "/uncertain_broccoli.toml");
  {
    ResultStore store(db);
    store.begin_batch(nested);
    experiments::BatchRunner(nested, store, {1, {}, {}, {}}).run();
    store.finish_batch();
  }
  EXPECT_EQ(count(db, "PRAGMA user_version"), 3);
  EXPECT_EQ(count(db, "SELECT COUNT(*) FROM batches"), 2);
  EXPECT_EQ(count(db, "SELECT COUNT(*) FROM point_kpis WHERE uncertainty_low IS NOT NULL"),
            count(db,
                  "SELECT COUNT(*) FROM point_kpis p JOIN scenarios s ON s.id = "
                  "p.scenario_id WHERE s.outer_draws = 5"));
  EXPECT_GT(count(db, "SELECT COUNT(*) FROM point_kpis WHERE uncertainty_low IS NOT NULL"), 0);
}

TEST(ResultStore, SchemaVersionIntegrityAndSummaries) {
  const std::string db = fresh("schema");
  batch(db, 2);
  EXPECT_EQ(count(db, "PRAGMA user_version"), ResultStore::kSchemaVersion);
  SQLite::Database d(db, SQLite::OPEN_READONLY);
  EXPECT_EQ(d.execAndGet("PRAGMA integrity_check").getString(), "ok");
  EXPECT_EQ(d.execAndGet("PRAGMA journal_mode").getString(), "wal");
  EXPECT_EQ(d.execAndGet("SELECT value FROM meta WHERE key = 'schema_version'").getString(), "3");
  // point_kpis agrees with the runs it summarises.
  SQLite::Statement q(
      d,
      "SELECT p.mean, (SELECT AVG(k.value) FROM kpis k JOIN runs r ON r.id = k.run_id "
      "WHERE r.scenario_id = p.scenario_id AND k.name = p.name), p.n, p.ci_low, "
      "p.ci_high FROM point_kpis p");
  int rows = 0;
  while (q.executeStep()) {
    ++rows;
    EXPECT_NEAR(q.getColumn(0).getDouble(), q.getColumn(1).getDouble(), 1e-9);
    EXPECT_EQ(q.getColumn(2).getInt(), 4);
    EXPECT_LE(q.getColumn(3).getDouble(), q.getColumn(0).getDouble());
    EXPECT_GE(q.getColumn(4).getDouble(), q.getColumn(0).getDouble());
  }
  EXPECT_EQ(rows, 3 * (5 + 2 + 2 * 4) + 3 * (5 + 2));
}

// The three-station line at two buffer sizes, in rounds of 4 replications until the 95 %
// half-width of throughput is at most `half_width` parts/h or `max` runs.
experiments::Sweep stopping_sweep(double half_width, int max, const char* horizon) {
  const std::string text = fmt::format(R"(
[sweep]
name = "stopping"
seed = 3
replications = 4
stop = {{ kpi = "throughput_per_h", half_width = {}, max_replications = {} }}

[[study]]
base = "../../scenarios/examples/three_station_line.toml"
[[study.parameter]]
path = "component.b1.capacity"
values = [1, 4]
[[study.parameter]]
path = "run.horizon"
values = ["{}"]
)",
                                       half_width, max, horizon);
  return experiments::Sweep::load_string(text, "stopping.toml", CROPLINE_SWEEPS_DIR);
}

// A target no point can reach in 8 runs: every point stops at the maximum, the batch says
// which with the half-width it reached, and the store keeps the verdict for the report.
TEST(ResultStore, AStoppingRuleThatEndsAtItsMaximumSaysSo) {
  const auto sw = stopping_sweep(0.001, 8, "2000 s");
  const std::string db = fresh("unreachable");
  ResultStore store(db);
  store.begin_batch(sw);
  const auto stats = experiments::BatchRunner(sw, store, {2, {}, {}, {}}).run();
  store.finish_batch();
  ASSERT_EQ(stats.unreached.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    const auto& u = stats.unreached[i];
    EXPECT_EQ(u.point, i);
    EXPECT_EQ(u.runs, 8u);
    std::vector<double> v;
    for (const auto& [rep, x] : store.values(sw.points[i], "throughput_per_h")) v.push_back(x);
    EXPECT_DOUBLE_EQ(u.half_width, engine::ConfidenceInterval::student_t(v).half_width);
    EXPECT_GT(u.half_width, 0.001);
  }
  const auto points = store.points(store.batch(std::nullopt).id);
  ASSERT_EQ(points.size(), 2u);
  for (const auto& p : points) {
    const auto verdict = nlohmann::json::parse(p.artifacts.at("stopping"));
    EXPECT_EQ(verdict["reached"], false);
    EXPECT_EQ(verdict["runs"], 8);
    EXPECT_EQ(verdict["kpi"], "throughput_per_h");
  }
}

TEST(ResultStore, SequentialStoppingReplicatesUntilTheIntervalIsNarrowEnough) {
  // A first round of 4 replications, then rounds sized by the half-width and the t quantile
  // (at least 4 more), up to 16, until the 95 % half-width of throughput is under 40 parts/h.
  // The expected count for each point follows from its own first 16 values.
  const auto sw = stopping_sweep(40, 16, "5000 s");
  auto stored = [&](unsigned jobs) {
    const std::string db = fresh("stopping" + std::to_string(jobs));
    ResultStore store(db);
    store.begin_batch(sw);
    experiments::BatchRunner(sw, store, {jobs, {}, {}, {}}).run();
    std::vector<std::size_t> counts;
    for (const auto& p : sw.points) counts.push_back(store.values(p, "throughput_per_h").size());
    return counts;
  };
  const auto counts = stored(2);
  EXPECT_EQ(counts, stored(1));
  for (std::size_t i = 0; i < sw.points.size(); ++i) {
    std::vector<double> all;
    for (std::uint64_t r = 0; r < 16; ++r) {
      const auto o = experiments::BatchRunner::execute(sw.points[i], r);
      all.push_back(o.kpis.front().second);
    }
    const scenarios::Precision rule{"throughput_per_h", 40, 16};
    std::uint64_t expected = 4;
    for (;;) {
      const std::vector<double> head(all.begin(),
                                     all.begin() + static_cast<std::ptrdiff_t>(expected));
      const double hw = engine::ConfidenceInterval::student_t(head).half_width;
      if (hw <= 40 || expected >= 16) break;
      expected = rule.next_round(expected, 4, hw);
    }
    EXPECT_EQ(counts[i], expected) << "point " << i;
  }
  // A target of 12 parts/h, which a point reaches at about 24 runs: the first round's
  // half-width asks for 27 at once, where rounds of 4 take six rounds to reach 24. The rule
  // is told apart from rounds of 4 by the counts it stores.
  const auto fine = stopping_sweep(12, 96, "5000 s");
  const std::string fine_db = fresh("stopping_fine");
  {
    ResultStore store(fine_db);
    store.begin_batch(fine);
    experiments::BatchRunner(fine, store, {2, {}, {}, {}}).run();
    bool differs = false;  // from rounds of 4, for some point
    for (std::size_t i = 0; i < fine.points.size(); ++i) {
      std::vector<double> all;
      for (std::uint64_t r = 0; r < 96; ++r) {
        all.push_back(experiments::BatchRunner::execute(fine.points[i], r).kpis.front().second);
      }
      const auto hw_of = [&](std::uint64_t n) {
        return engine::ConfidenceInterval::student_t(
                   std::vector<double>(all.begin(), all.begin() + static_cast<std::ptrdiff_t>(n)))
            .half_width;
      };
      const scenarios::Precision rule{"throughput_per_h", 12, 96};
      std::uint64_t sized = 4, stepped = 4;
      while (hw_of(sized) > 12 && sized < 96) sized = rule.next_round(sized, 4, hw_of(sized));
      while (hw_of(stepped) > 12 && stepped < 96) stepped += 4;
      EXPECT_EQ(store.values(fine.points[i], "throughput_per_h").size(), sized) << "point " << i;
      differs = differs || sized != stepped;
    }
    EXPECT_TRUE(differs) << "the target must tell the two rules apart";
  }
  // A batch killed after it had stored more than its first round decides, when resumed, as
  // the uninterrupted batch did: decisions look at the replications of their round only.
  const std::string db = fresh("stopping_resumed");
  {
    ResultStore store(db);
    store.begin_batch(sw);
    for (std::size_t i = 0; i < sw.points.size(); ++i) {
      for (std::uint64_t r = 0; r < 16; r += 3) {  // a killed batch's scattered runs
        store.record(experiments::BatchRunner::execute(sw.points[i], r));
      }
    }
  }
  ResultStore store(db);
  store.begin_batch(sw);
  experiments::BatchRunner(sw, store, {1, {}, {}, {}}).run();
  for (std::size_t i = 0; i < sw.points.size(); ++i) {
    std::size_t below = 0;
    for (const auto& [rep, v] : store.values(sw.points[i], "throughput_per_h")) {
      if (rep < counts[i]) ++below;
    }
    EXPECT_EQ(below, counts[i]) << "point " << i;
  }
}

}  // namespace
}  // namespace cropline::reports
