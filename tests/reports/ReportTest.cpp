// The report is a view of the results store: what it shows of a point is what the batch
// stored, whatever today's binary would compute.

#include <filesystem>
#include <set>
#include <string>
#include <vector>

#include "experiments/BatchRunner.hpp"
#include "experiments/Sweep.hpp"
#include <SQLiteCpp/Database.h>
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "engine/ConfidenceInterval.hpp"
#include "reports/Report.hpp"
#include "reports/ResultStore.hpp"

namespace cropline::reports {
namespace {

namespace fs = std::filesystem;

// The sweep run into a fresh store named after `name`; returns the store's path.
std::string stored(const std::string& name, const experiments::Sweep& sweep) {
  const fs::path p = fs::temp_directory_path() / ("cropline_report_" + name + ".db");
  for (const char* ext : {"", "-wal", "-shm"}) fs::remove(p.string() + ext);
  ResultStore store(p.string());
  store.begin_batch(sweep);
  experiments::BatchRunner(sweep, store, {1, {}, {}, {}}).run();
  store.finish_batch();
  return p.string();
}

std::string stored_batch(const std::string& name) {
  return stored(name, experiments::Sweep::load_string(R"(
[sweep]
name = "view"
seed = 3
replications = 2
[[study]]
name = "kale"
base = "../../scenarios/kale_pipeline.toml"
[[study.parameter]]
path = "run.horizon"
values = ["10 min"]
[[study]]
name = "line"
base = "../../scenarios/examples/three_station_line.toml"
[[study.parameter]]
path = "run.horizon"
values = ["500 s"]
)",
                                                      "view.toml", CROPLINE_SWEEPS_DIR));
}

TEST(Report, EveryPointCarriesWhatTheReportShows) {
  const std::string db = stored_batch("artifacts");
  ResultStore store(db, ResultStore::Access::read);
  const auto points = store.points(store.batch({}).id);
  ASSERT_EQ(points.size(), 2u);
  for (const auto& p : points) {
    // Each the first point of its study: its sensitivity study and its cycle's replay too.
    EXPECT_EQ(p.artifacts.size(), 5u) << p.study;
    EXPECT_TRUE(nlohmann::json::parse(p.artifacts.at("components")).is_array());
  }
  // The kale arm's speed moves good items most, and so does its draw-out, which the calibrated
  // arm speed follows (a shorter lift slows the arm to keep the paper's 3 s); the station line
  // has no named assumption.
  const auto kale_sensitivity = nlohmann::json::parse(points[0].artifacts.at("sensitivity"));
  EXPECT_EQ(kale_sensitivity["kpi"], "good_per_h");
  const std::set<std::string> top = {kale_sensitivity["tornado"][0]["key"].get<std::string>(),
                                     kale_sensitivity["tornado"][1]["key"].get<std::string>()};
  EXPECT_EQ(top, (std::set<std::string>{"arm_speed", "draw_out"}));
  EXPECT_TRUE(nlohmann::json::parse(points[1].artifacts.at("sensitivity"))["tornado"].empty());
  const std::string html = Report::html(db);
  EXPECT_NE(html.find("<h2>Assumptions</h2>"), std::string::npos);
  EXPECT_NE(html.find("<td>kale_harvester</td><td>inclination_weights</td>"), std::string::npos);
  EXPECT_NE(html.find("<div class=\"tornado\"><svg"), std::string::npos);
  // The kale line has a schedule and a traced cycle of the arm; the station line is refused.
  const auto kale = nlohmann::json::parse(points[0].artifacts.at("schedule"));
  EXPECT_NEAR(kale["cells"][0]["cycle_time_s"].get<double>(), 7.424448, 1e-6);
  const auto cycle = nlohmann::json::parse(points[0].artifacts.at("cycle"));
  EXPECT_NEAR(cycle["length_s"].get<double>(), 7.424448, 1e-6);
  EXPECT_EQ(cycle["rows"].size(), 7u);  // reach in .. return, and the pipeline's index
  // Its replay holds that cycle: the arm's operations in it, its state as the cycle begins.
  const auto replay = nlohmann::json::parse(points[0].artifacts.at("replay"));
  EXPECT_DOUBLE_EQ(replay["from"].get<double>(), cycle["from_s"].get<double>());
  EXPECT_NEAR(replay["to"].get<double>() - replay["from"].get<double>(), 7.424448, 1e-6);
  std::set<std::string> acts;
  for (const auto& r : replay["records"])
    acts.insert(replay["activities"][r[3].get<std::size_t>()]);
  for (const char* a : {"reach in", "draw out", "swing to belt", "return", "ride"}) {
    EXPECT_TRUE(acts.contains(a)) << a;
  }
  EXPECT_TRUE(std::any_of(acts.begin(), acts.end(),
                          [](const std::string& a) { return a.starts_with("state "); }));
  EXPECT_NE(html.find("<div class=\"replay\" data-replay=\"0\">"), std::string::npos);
  const auto line = nlohmann::json::parse(points[1].artifacts.at("schedule"));
  EXPECT_TRUE(line.contains("refused"));
  EXPECT_FALSE(store.batch({}).calibration.empty());
}

TEST(Report, ShowsWhatTheStoreHoldsNotWhatItWouldCompute) {
  const std::string db = stored_batch("view");
  {
    SQLite::Database d(db, SQLite::OPEN_READWRITE);
    d.exec(
        "UPDATE point_artifacts SET content = json_set(content, '$.length_s', 99.5) "
        "WHERE kind = 'cycle'");
  }
  const std::string html = Report::html(db);
  EXPECT_NE(html.find("one cycle, 99.50 s"), std::string::npos);
  EXPECT_EQ(html.find("$schema\":\"https://vega.github.io/schema/vega-lite/v5"), std::string::npos);
}

TEST(Report, ANestedBatchShowsWhatTheCalibrationLeavesUnknown) {
  const std::string html = Report::html(stored(
      "nested", experiments::Sweep::load_file(CROPLINE_SWEEPS_DIR "/uncertain_broccoli.toml")));
  EXPECT_NE(html.find("<h2>What the calibration data leave unknown</h2>"), std::string::npos);
  EXPECT_NE(html.find("broccoli.diameter 100 %"), std::string::npos);
  EXPECT_NE(html.find("<span class=\"uncertainty\">["), std::string::npos);
  EXPECT_NE(html.find("<td>5 draws</td>"), std::string::npos);
  // The sweep's baseline, not the first value.
  EXPECT_NE(html.find("against arm_speed 3.4 m/s"), std::string::npos);
  EXPECT_EQ(html.find("against arm_speed 2.8 m/s"), std::string::npos);
}

// Two finger speeds against the baseline's 40 deg/s: a chart of two differences, each at
// 1 - 0.05 / 2 = 97.5 % so that both verdicts hold together at 95 %, computed here from the
// stored runs as Student t over the paired differences.
TEST(Report, AChartOfSeveralDifferencesReadsThemAsAFamily) {
  const std::string db =
      stored("family", experiments::Sweep::load_string(R"(
[sweep]
name = "family"
seed = 5
replications = 3
[[study]]
name = "kale"
base = "../../scenarios/kale_pipeline.toml"
[[study.parameter]]
path = "component.harvester.finger_speed"
values = ["40 deg/s", "60 deg/s", "80 deg/s"]
[[study.parameter]]
path = "run.horizon"
values = ["10 min"]
)",
                                                       "family.toml", CROPLINE_SWEEPS_DIR));
  const std::string html = Report::html(db);
  ResultStore store(db, ResultStore::Access::read);
  const auto points = store.points(store.batch({}).id);
  ASSERT_EQ(points.size(), 3u);
  const auto base = store.run_values(points[0].id, "good_per_h");
  for (std::size_t i = 1; i < 3; ++i) {
    std::vector<double> d;
    for (const auto& [rep, v] : store.run_values(points[i].id, "good_per_h")) {
      d.push_back(v - base.at(rep));
    }
    ASSERT_EQ(d.size(), 3u);
    const auto family = engine::ConfidenceInterval::student_t(d, 0.975);
    const auto alone = engine::ConfidenceInterval::student_t(d, 0.95);
    const std::string speed = i == 1 ? "60 deg/s" : "80 deg/s";
    const std::string shown =
        fmt::format("{} ({:+.1f} &plusmn; {:.1f})", speed, family.mean, family.half_width);
    EXPECT_NE(html.find(shown), std::string::npos) << shown;
    const std::string at95 =
        fmt::format("{} ({:+.1f} &plusmn; {:.1f})", speed, alone.mean, alone.half_width);
    if (at95 != shown) {
      EXPECT_EQ(html.find(at95), std::string::npos) << at95;
    }
  }
  EXPECT_NE(html.find("mean with its 97.5 % interval, so that the 2 hold together at 95 %"),
            std::string::npos);
  EXPECT_NE(html.find("\"title\":\"97.5 % low\""), std::string::npos);
}

TEST(Report, AStoreOfTheFirstSchemaStillReports) {
  const std::string db = stored_batch("old");
  {
    SQLite::Database d(db, SQLite::OPEN_READWRITE);
    d.exec(
        "DROP TABLE point_artifacts; ALTER TABLE batches DROP COLUMN calibration; "
        "PRAGMA user_version = 1");
  }
  const std::string html = Report::html(db);
  EXPECT_NE(html.find("no traced cycle in this store"), std::string::npos);
  EXPECT_NE(html.find("does not hold the calibration its batch used"), std::string::npos);
  // And the report changed nothing in it.
  SQLite::Database d(db, SQLite::OPEN_READONLY);
  EXPECT_EQ(d.execAndGet("PRAGMA user_version").getInt(), 1);
}

}  // namespace
}  // namespace cropline::reports
