#include <algorithm>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <iterator>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "engine/ConfidenceInterval.hpp"
#include "engine/InputError.hpp"
#include "engine/Quantiles.hpp"
#include "engine/Trace.hpp"
#include "models/calibration/BroccoliCalibration.hpp"
#include "models/calibration/Fitted.hpp"
#include "models/equipment/MachineState.hpp"
#include "scenarios/ScenarioError.hpp"
#include "scenarios/ScenarioLoader.hpp"
#include "scenarios/ScenarioRunner.hpp"
#include "scenarios/WarmupStudy.hpp"
#include "tests/scenarios/LongLine.hpp"

namespace cropline::scenarios {
namespace {

Scenario example(const char* name) {
  return ScenarioLoader::load_file(fmt::format("{}/{}", CROPLINE_EXAMPLES_DIR, name));
}

TEST(ScenarioRunner, JsonCarriesMeansAndIntervals) {
  Scenario s = example("unreliable_machine.toml");
  const RunSummary r = ScenarioRunner::run(s);
  const nlohmann::json j = r.to_json();
  ASSERT_TRUE(j["kpis"]["throughput_per_h"]["ci95"].is_array());
  const double lo = j["kpis"]["throughput_per_h"]["ci95"][0];
  const double hi = j["kpis"]["throughput_per_h"]["ci95"][1];
  // 1/2 part/s x 300 / 330 up share = 1636.36 per hour.
  EXPECT_LE(lo, 1636.3636);
  EXPECT_GE(hi, 1636.3636);
  EXPECT_DOUBLE_EQ(j["kpis"]["throughput_per_h"]["mean"].get<double>(),
                   r.kpi("throughput_per_h").mean);
  EXPECT_TRUE(j["machines"]["press"]["busy"]["mean"].is_number());
  EXPECT_TRUE(j["machines"]["press"]["failed"]["ci95"].is_array());
  EXPECT_EQ(j["replications"], 10);
}

// The gantry's two working-time failure modes, from the file: each second of work brings
// 20 / 600 s of clearing and 600 / 7200 s of repair, so a seedling takes 3.1 x 1.11667 s, the
// gantry is failed 0.11667 / 1.11667 of the time and the fitter at work 0.08333 / 1.11667. Each
// inside the 99 % interval of the example's 10 replications.
TEST(ScenarioRunner, AWorkcellResourceFailsByEachOfItsModes) {
  const RunSummary r = ScenarioRunner::run(example("gantry_with_two_failure_modes.toml"));
  const double down = 20.0 / 600 + 600.0 / 7200,
               widen = engine::ConfidenceInterval::t_quantile(0.99, 9) /
                       engine::ConfidenceInterval::t_quantile(0.95, 9);
  auto inside = [&](const engine::ConfidenceInterval& ci, double exact) {
    EXPECT_NEAR(ci.mean, exact, ci.half_width * widen) << exact;
  };
  inside(r.kpi("throughput_per_h"), 3600 / (3.1 * (1 + down)));
  inside(r.kpi("crew.fitter.utilisation"), 600.0 / 7200 / (1 + down));
  const auto gantry = std::find_if(r.machines.begin(), r.machines.end(),
                                   [](const auto& m) { return m.name == "cell/gantry"; });
  ASSERT_NE(gantry, r.machines.end());
  inside(gantry->states[models::MachineState::failed].ci, down / (1 + down));
}

// A pick of 150 years in a run of 200: the first pick's four plants are packed, and the
// second pick would end past the clock's 292 years. That end is the clock's own, which no run
// reaches, so the run ends at its horizon (a wrapped time would have sent the clock back, and
// the run round forever).
TEST(ScenarioRunner, AnOperationThatWouldEndPastTheClocksRangeNeverEnds) {
  std::ifstream in(fmt::format("{}/cell_to_packer.toml", CROPLINE_EXAMPLES_DIR));
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  for (const auto& [from, to] : std::vector<std::pair<std::string, std::string>>{
           {"horizon = \"1 h\"", "horizon = \"73000 d\""},
           {"warmup = \"2 min\"", "warmup = \"0 s\""},
           {"duration = \"5 s\"", "duration = \"54750 d\""}}) {
    const std::size_t at = text.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    text.replace(at, from.size(), to);
  }
  const RunSummary r = ScenarioRunner::run(ScenarioLoader::load_string(text, "long.toml"));
  EXPECT_EQ(r.kpi("completed").mean, 4.0);
  EXPECT_EQ(r.kpi("completed").n, 3u);
}

// Every run's result is held until the summary: a line of 999 components at the replication
// limit would hold 14 GB, so it is refused before any run; 20,000 runs of it are the most.
TEST(ScenarioRunner, ResultsHeldPastTheirLimitAreRefused) {
  const Scenario s = ScenarioLoader::load_string(testing::long_line(499, 100000), "long.toml");
  ASSERT_EQ(s.line.components.size(), 999u);
  try {
    (void)ScenarioRunner::run(s, nullptr, 1);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(),
                 "the runs' results are held until they are summarised: 999 components x 100000 "
                 "runs are 99900000 component-runs, more than the 20000000 (about 3 GB) held at "
                 "most: fewer replications");
  }
  EXPECT_NO_THROW(ScenarioRunner::check_held(999, 20020));
  EXPECT_THROW(ScenarioRunner::check_held(999, 20021), InputError);
  // Run to a precision, the most it may run is held.
  EXPECT_THROW((void)ScenarioRunner::run(s, Precision{"throughput_per_h", 1, 100000}), InputError);
}

TEST(ScenarioRunner, AnyNumberOfThreadsGivesTheSameNumbers) {
  Scenario s = ScenarioLoader::load_file(
      fmt::format("{}/{}", CROPLINE_SCENARIOS_DIR, "kale_pipeline_two_arms.toml"));
  s.run.replications = 5;
  const std::string one = ScenarioRunner::run(s, nullptr, 1).to_json().dump();
  EXPECT_EQ(one, ScenarioRunner::run(s, nullptr, 2).to_json().dump());
  EXPECT_EQ(one, ScenarioRunner::run(s, nullptr, 3).to_json().dump());
}

TEST(ScenarioRunner, SameSeedSameNumbers) {
  Scenario s = example("three_station_line.toml");
  s.run.replications = 3;
  EXPECT_EQ(ScenarioRunner::run(s).to_json().dump(), ScenarioRunner::run(s).to_json().dump());
  Scenario other = s;
  other.run.seed = 8;
  EXPECT_NE(ScenarioRunner::run(s).kpi("throughput_per_h").mean,
            ScenarioRunner::run(other).kpi("throughput_per_h").mean);
}

TEST(ScenarioRunner, OneReplicationHasNoInterval) {
  Scenario s = example("three_station_line.toml");
  s.run.replications = 1;
  const nlohmann::json j = ScenarioRunner::run(s).to_json();
  EXPECT_TRUE(j["kpis"]["wip"]["ci95"].is_null());
}

Scenario reference(const char* name) {
  return ScenarioLoader::load_file(fmt::format("{}/{}", CROPLINE_SCENARIOS_DIR, name));
}

TEST(ScenarioRunner, ReferenceLinesReportCropKpis) {
  for (const char* file : {"kale_pipeline.toml", "kale_pipeline_k2.toml", "kale_pipeline_k4.toml",
                           "broccoli_row.toml", "seedling_transplanter.toml"}) {
    Scenario s = reference(file);
    s.run.replications = 3;
    s.run.horizon = engine::Time::seconds(1800);
    const nlohmann::json j = ScenarioRunner::run(s).to_json();
    for (const char* k : {"attempts_per_h", "good_per_h", "success_rate", "cycle_time_s"}) {
      EXPECT_TRUE(j["kpis"][k]["ci95"].is_array()) << file << " " << k;
    }
    EXPECT_TRUE(j["kpis"]["failures"].is_object()) << file;
    EXPECT_LE(j["kpis"]["good_per_h"]["mean"].get<double>(),
              j["kpis"]["attempts_per_h"]["mean"].get<double>());
  }
  Scenario b = reference("broccoli_row.toml");
  b.run.replications = 3;
  const nlohmann::json j = ScenarioRunner::run(b).to_json();
  EXPECT_TRUE(j["kpis"]["failures"]["not_picked"]["mean"].is_number());
  EXPECT_NEAR(j["kpis"]["cycle_time_s"]["mean"].get<double>(), 11.37, 0.02);
}

TEST(ScenarioRunner, ExtrapolationIsFlaggedInTheResults) {
  std::string text = reference("broccoli_row.toml").text;
  const std::string from = "arm_speed = \"3.4 m/s\"";
  text.replace(text.find(from), from.size(), "arm_speed = \"3.6 m/s\"\nallow_extrapolation = true");
  text.replace(text.find("time_model = \"table\""), 20, "time_model = \"fit\"");
  Scenario s = ScenarioLoader::load_string(text, "fast.toml");
  ASSERT_EQ(s.warnings.size(), 1u);
  EXPECT_EQ(s.warnings[0],
            "broccoli_picker 'picker': arm speed 3.6 m/s is outside the measured 2.2..3.4 m/s "
            "(extrapolated with the a + b/v fit)");
  s.run.replications = 2;
  const nlohmann::json j = ScenarioRunner::run(s).to_json();
  EXPECT_EQ(j["warnings"][0], s.warnings[0]);
}

Scenario uncertain_broccoli(const std::string& extra_run_keys, const std::string& diameter = "") {
  std::string text = reference("broccoli_row.toml").text;
  text.replace(text.find("replications = 10"), 17,
               extra_run_keys + "\nparameter_uncertainty = true");
  if (!diameter.empty()) {
    const std::string from =
        "ball_diameter = { distribution = \"uniform\", min = \"135 mm\", max = "
        "\"185 mm\" }";
    text.replace(text.find(from), from.size(), "ball_diameter = \"" + diameter + "\"");
  }
  return ScenarioLoader::load_string(text, "uncertain.toml");
}

double beta_pdf(double a, double b, double x) {
  return std::pow(x, a - 1) * std::pow(1 - x, b - 1) * engine::Quantiles::tgamma(a + b) /
         (engine::Quantiles::tgamma(a) * engine::Quantiles::tgamma(b));
}

TEST(ScenarioRunner, ParameterUncertaintyRunsEveryReplicationAtEveryDraw) {
  const Scenario s = uncertain_broccoli("replications = 3\nouter_draws = 7");
  EXPECT_EQ(s.run.runs(), 21u);
  EXPECT_EQ(s.run.options(9).parameter_draw, 2u);
  const RunSummary r = ScenarioRunner::run(s);
  EXPECT_EQ(r.replications, 21u);
  EXPECT_EQ(r.outer_draws, 7u);
  // The Monte Carlo interval is over the 7 draw means.
  EXPECT_EQ(r.kpi("success_rate").n, 7u);
  const nlohmann::json j = r.to_json();
  EXPECT_EQ(j["outer_draws"], 7);
  EXPECT_EQ(j["replications_per_draw"], 3);
  const nlohmann::json& u = j["kpis"]["success_rate"]["uncertainty"];
  ASSERT_TRUE(u["interval95"].is_array());
  EXPECT_NEAR(u["parameter_share"].get<double>() + u["noise_share"].get<double>(), 1.0, 1e-12);
  EXPECT_TRUE(u["groups"]["broccoli.diameter"]["share"].is_number());
  // Damage does not change which heads are picked: none of success_rate's uncertainty.
  EXPECT_EQ(u["groups"]["broccoli.damage"]["share"].get<double>(), 0.0);
  EXPECT_GT(j["kpis"]["quality"]["lossless"]["uncertainty"]["groups"]["broccoli.damage"]["share"]
                .get<double>(),
            0.99);
}

TEST(ScenarioRunner, ASingleCalibratedRateGetsItsBetaPosteriorsQuantiles) {
  // Every ball 160 mm: success is the 155..165 mm group's rate, 9 of 10 (Table 3), whose
  // posterior is Beta(9.5, 1.5). About 630 heads a run leave noise of variance 0.00014
  // against the posterior's 0.0098, which the decomposition removes.
  const Scenario s = uncertain_broccoli("replications = 2\nouter_draws = 1000", "160 mm");
  // The full design alone: the groups' own designs would only weigh the one group.
  std::vector<models::LineResult> runs;
  for (std::uint64_t i = 0; i < s.run.runs(); ++i) {
    runs.push_back(ScenarioRunner::run_replication(s, i));
  }
  const RunSummary r = ScenarioRunner::summarize(s, runs);
  const KpiUncertainty& u = *r.kpis[7].uncertainty;
  ASSERT_EQ(r.kpis[7].name, "success_rate");
  const double a = 9.5, b = 1.5, draws = 1000;
  for (const auto& [p, end] : {std::pair{0.025, u.low}, std::pair{0.975, u.high}}) {
    const double q = engine::Quantiles::beta(a, b, p);
    // A sample quantile of 1000 draws: standard error sqrt(p (1 - p) / B) / f(q).
    const double se = std::sqrt(p * (1 - p) / draws) / beta_pdf(a, b, q);
    EXPECT_NEAR(end, q, 3 * se) << p;
  }
  EXPECT_GT(u.parameter_share, 0.95);
}

TEST(ScenarioRunner, TheUncertaintyIntervalDoesNotShrinkWithMoreDraws) {
  // 20 and 80 draws (seeds apart, so the draws are independent): the Monte Carlo interval of
  // the mean narrows by about 2, the uncertainty interval's width agrees within the standard
  // errors of its ends.
  auto run = [](const char* keys, std::uint64_t seed) {
    Scenario s = uncertain_broccoli(keys);
    s.run.seed = seed;
    const RunSummary r = ScenarioRunner::run(s);
    const auto& k = r.kpis[7];
    EXPECT_EQ(k.name, "success_rate");
    return std::pair{k.ci.half_width, *k.uncertainty};
  };
  const auto [mc20, u20] = run("replications = 5\nouter_draws = 20", 11);
  const auto [mc80, u80] = run("replications = 5\nouter_draws = 80", 12);
  EXPECT_LT(mc80, mc20 / 1.4);
  // The ends' standard errors, from the normal density of the long-run spread: with 20 draws
  // sqrt(0.025 * 0.975 / 20) / phi(1.96) * sigma_P = 0.60 sigma_P, half-width / 1.96 = sigma_P.
  const double sigma20 = u20.half_width() / 1.96, sigma80 = u80.half_width() / 1.96;
  const double se = std::sqrt(2 * std::pow(0.599 * sigma20, 2) + 2 * std::pow(0.300 * sigma80, 2));
  EXPECT_NEAR(u20.high - u20.low, u80.high - u80.low, 3 * se);
  // The spread the 50 plants of Table 3 allow: over uniform diameters the long-run success is
  // the mean of the five groups' rates, each Beta(s + 1/2, n - s + 1/2): nearly normal, with
  // the mean and variance of that mean.
  const auto& cal = models::fitted<models::BroccoliCalibration>();
  double mean = 0, var = 0;
  for (const auto& g : cal.groups()) {
    const double a = g.successes + 0.5, b = g.picks - g.successes + 0.5;
    mean += a / (a + b) / 5;
    var += a * b / ((a + b) * (a + b) * (a + b + 1)) / 25;
  }
  EXPECT_NEAR(u80.low, mean - 1.959964 * std::sqrt(var), 3 * u80.low_se);
  EXPECT_NEAR(u80.high, mean + 1.959964 * std::sqrt(var), 3 * u80.high_se);
}

TEST(ScenarioRunner, EveryGroupALineUsesIsWeighed) {
  for (const auto& [file, groups] :
       {std::pair<const char*, std::vector<std::string>>{
            "kale_pipeline.toml", {"kale.position", "kale.inclination", "kale.finger_speed"}},
        {"seedling_transplanter.toml", {"seedling.failure_modes", "seedling.integrity"}}}) {
    Scenario s = reference(file);
    s.run.parameter_uncertainty = true;
    s.run.outer_draws = 10;
    s.run.replications = 2;
    s.run.horizon = engine::Time::seconds(1800);
    const RunSummary r = ScenarioRunner::run(s);
    for (const RunSummary::Kpi& k : r.kpis) {
      ASSERT_TRUE(k.uncertainty) << file << " " << k.name;
      std::vector<std::string> names;
      double sum = 0;
      for (const auto& g : k.uncertainty->groups) {
        names.push_back(g.name);
        sum += g.share;
        EXPECT_LE(g.half_width_if_repeated, k.uncertainty->half_width() + 1e-12);
      }
      EXPECT_EQ(names, groups) << file << " " << k.name;
      if (sum > 0) {
        EXPECT_NEAR(sum, 1.0, 1e-12) << file << " " << k.name;
      }
    }
  }
}

TEST(ScenarioRunner, OuterDrawsNeedParameterUncertainty) {
  std::string text = reference("broccoli_row.toml").text;
  text.replace(text.find("seed = 2024"), 11, "seed = 2024\nouter_draws = 20");
  try {
    (void)ScenarioLoader::load_string(text, "draws.toml");
    FAIL() << "accepted";
  } catch (const ScenarioError& e) {
    EXPECT_EQ(std::string(e.what()),
              "draws.toml:13:15: error: 'outer_draws' counts posterior draws: it needs "
              "parameter_uncertainty = true");
  }
}

TEST(ScenarioRunner, AKpiWithoutAValueInARunIsLeftOut) {
  // Two seconds are too short for a kale to reach the collector: no time in system, yet the
  // run gives its other KPIs, and a longer run gives them all.
  Scenario s =
      ScenarioLoader::load_file(fmt::format("{}/{}", CROPLINE_SCENARIOS_DIR, "kale_pipeline.toml"));
  s.run.replications = 2;
  s.run.warmup = engine::Time::zero();
  s.run.horizon = engine::Time::seconds(2);
  const RunSummary r = ScenarioRunner::run(s);
  EXPECT_THROW((void)r.kpi("time_in_system_s"), std::out_of_range);
  EXPECT_EQ(r.kpi("completed").mean, 0.0);
  s.run.horizon = engine::Time::seconds(600);
  EXPECT_EQ(ScenarioRunner::run(s).kpi("time_in_system_s").n, 2u);
}

TEST(ScenarioRunner, TheDescribedBroccoliPickerForecastsWhatThePickerDoes) {
  // The same machine, written out as a workcell in the scenario: it draws from the streams the
  // broccoli_picker preset's workcell draws from (the cell's name and the crop's), so every
  // KPI is the same number.
  const RunSummary picker = ScenarioRunner::run(
      ScenarioLoader::load_file(fmt::format("{}/broccoli_row.toml", CROPLINE_SCENARIOS_DIR)));
  const RunSummary described = ScenarioRunner::run(ScenarioLoader::load_file(
      fmt::format("{}/broccoli_row_described.toml", CROPLINE_EXAMPLES_DIR)));
  for (const char* k : {"success_rate", "good_per_h", "failures.cut_too_low", "failures.not_picked",
                        "throughput_per_h", "quality.lossless", "cycle_time_s"}) {
    SCOPED_TRACE(k);
    EXPECT_DOUBLE_EQ(described.kpi(k).mean, picker.kpi(k).mean);
    EXPECT_DOUBLE_EQ(described.kpi(k).half_width, picker.kpi(k).half_width);
  }
  EXPECT_NEAR(described.kpi("cycle_time_s").mean, 11.37, 1e-9);
}

}  // namespace
}  // namespace cropline::scenarios

namespace cropline::scenarios {
namespace {

TEST(ScenarioRunner, TheTraceShowsOneTechnicianRepairingOneMachineAtATime) {
  Scenario s = ScenarioLoader::load_file(
      fmt::format("{}/examples/shared_technician.toml", CROPLINE_SCENARIOS_DIR));
  s.run.horizon = engine::Time::seconds(3600);
  s.run.warmup = engine::Time::zero();
  engine::Trace trace;
  (void)ScenarioRunner::run_replication(s, 0, &trace);
  std::vector<const engine::TraceRecord*> repairs;
  std::size_t failures = 0;
  for (const auto& r : trace.records()) {
    if (r.resource == "crew/technician") repairs.push_back(&r);
    if (r.activity == "state failed") ++failures;
  }
  // Failures every 100 s of work on each of three presses: dozens in an hour, each repaired.
  ASSERT_GT(repairs.size(), 30u);
  EXPECT_GE(failures, repairs.size());
  std::sort(repairs.begin(), repairs.end(),
            [](const auto* a, const auto* b) { return a->start < b->start; });
  for (std::size_t i = 0; i < repairs.size(); ++i) {
    EXPECT_TRUE(repairs[i]->activity.starts_with("repair press_")) << repairs[i]->activity;
    EXPECT_GT(repairs[i]->end, repairs[i]->start);
    // One technician: each repair starts once the one before has ended.
    if (i > 0) {
      EXPECT_GE(repairs[i]->start, repairs[i - 1]->end) << i;
    }
  }
}

}  // namespace
}  // namespace cropline::scenarios

namespace cropline::scenarios {
namespace {

Scenario short_run(const std::string& file) {
  Scenario s = ScenarioLoader::load_file(fmt::format("{}/{}", CROPLINE_SCENARIOS_DIR, file));
  s.run.horizon = engine::Time::seconds(3600);
  s.run.warmup = engine::Time::zero();
  return s;
}

std::uint64_t total(const std::map<std::string, std::uint64_t>& failures) {
  std::uint64_t n = 0;
  for (const auto& [kind, count] : failures) n += count;
  return n;
}

TEST(ScenarioRunner, FailedItemsAreScrappedOrGoWhereTheScenarioSendsThem) {
  // Without a destination a failed grab is scrapped where it fails; with a reject bin (a sink
  // that always has room) the line runs draw for draw as before, each failed grab in the bin.
  const auto plain = ScenarioRunner::run_replication(short_run("kale_pipeline.toml"), 0, nullptr);
  const auto bin =
      ScenarioRunner::run_replication(short_run("examples/kale_reject_bin.toml"), 0, nullptr);
  const std::uint64_t failed = total(plain.failures);
  ASSERT_GT(failed, 0u);
  EXPECT_EQ(plain.scrapped, failed);
  EXPECT_EQ(bin.failures, plain.failures);
  EXPECT_EQ(bin.attempts, plain.attempts);
  EXPECT_EQ(bin.completed, plain.completed);
  EXPECT_EQ(bin.scrapped, failed);
  EXPECT_EQ(bin.counts.at("rejects"), failed);
  EXPECT_EQ(bin.failed_to.at("rejects"), failed);
  EXPECT_EQ(bin.reworked, 0u);  // a reject bin reworks nothing
  EXPECT_FALSE(plain.reworked.has_value());
  // Good and scrapped add up to what entered, less what is still on the line at the end (the
  // arm's kale and the belt's 30 places).
  const std::uint64_t made = bin.counts.at("pipeline");
  EXPECT_LE(bin.completed + bin.scrapped, made);
  EXPECT_LE(made - bin.completed - bin.scrapped, 31u);

  // Picked by hand and put back on the belt: nothing is scrapped, and the failed grabs reach
  // the collector too.
  const auto rework =
      ScenarioRunner::run_replication(short_run("examples/kale_rework_by_hand.toml"), 0, nullptr);
  EXPECT_GT(total(rework.failures), 0u);
  EXPECT_EQ(rework.scrapped, 0u);
  const std::uint64_t entered = rework.counts.at("pipeline");
  EXPECT_LE(rework.completed, entered);
  // Still in process at the end: the arm's kale, the tray of 4, the person's, the belt's 30.
  EXPECT_LE(entered - rework.completed, 36u);
  EXPECT_GT(rework.completed, plain.completed);
  // Every reworked kale that reached the collector is one the person picked: at most what the
  // cell sent them, and all but those still on the way.
  const std::uint64_t sent = rework.failed_to.begin()->second;
  EXPECT_EQ(sent, total(rework.failures));
  ASSERT_TRUE(rework.reworked.has_value());
  EXPECT_LE(*rework.reworked, sent);
  EXPECT_GE(*rework.reworked + 36, sent);

  // Left in its hole for a later pass: the same draws as the plain line, nothing scrapped,
  // each failed grab counted where it stays.
  Scenario in_place = short_run("kale_pipeline.toml");
  in_place.line.failed_in_place.insert("harvester");
  const auto stay = ScenarioRunner::run_replication(in_place, 0, nullptr);
  EXPECT_EQ(stay.completed, plain.completed);
  EXPECT_EQ(stay.failures, plain.failures);
  EXPECT_EQ(stay.scrapped, 0u);
  EXPECT_EQ(stay.failed_to.at("in_place"), failed);
}

// The harvester works 6 h to 22 h less an hour of maintenance at 13 h, its belt and its
// packing station the 16 h of the shifts: off them, whatever each waits for, each is idle,
// 9 h and 8 h a day over whole days. A belt stops at once; a cell's or a station's operation
// under way when a window closes finishes first, which takes seconds of the idle time: at
// most 1e-3 of two days (173 s) for the two closings a day.
TEST(ScenarioRunner, OffShiftAndMaintenanceAreIdleForCellsBeltsAndStations) {
  Scenario s = ScenarioLoader::load_file(
      fmt::format("{}/examples/kale_two_shifts.toml", CROPLINE_SCENARIOS_DIR));
  s.run.horizon = engine::Time::hours(48);
  const auto r = ScenarioRunner::run_replication(s, 0, nullptr);
  auto idle = [&](const std::string& name) {
    for (const auto& m : r.machines) {
      if (m.name == name) return m.shares[models::MachineState::idle];
    }
    ADD_FAILURE() << name;
    return -1.0;
  };
  EXPECT_LE(idle("harvester"), 9.0 / 24 + 1e-12);
  EXPECT_GT(idle("harvester"), 9.0 / 24 - 1e-3);
  EXPECT_NEAR(idle("belt"), 8.0 / 24, 1e-12);
  EXPECT_LE(idle("pack"), 8.0 / 24 + 1e-12);
  EXPECT_GT(idle("pack"), 8.0 / 24 - 1e-3);
  EXPECT_GT(r.completed, 0u);
}

// The harvester marks each kale with how its grab went; the sorting point sends stuck stalks
// to be freed by hand and the rest to compost. Every kale reworked is one whose stalk stuck,
// every composted one failed some other way, and each kind counts where it went.
TEST(ScenarioRunner, ACellsOutcomeRoutesItsFailedItemsByHowTheyFailed) {
  Scenario s = short_run("examples/kale_sort_failed_grabs.toml");
  s.run.horizon = engine::Time::hours(10);
  const auto r = ScenarioRunner::run_replication(s, 0, nullptr);
  const std::uint64_t stuck = r.failures.at("stalk_stuck");
  const std::uint64_t other = r.failures.at("only_leaves") + r.failures.at("not_grasped");
  ASSERT_GT(stuck, 0u);
  ASSERT_GT(other, 0u);
  EXPECT_EQ(r.failed_to.at("sorting"), stuck + other);
  ASSERT_TRUE(r.reworked.has_value());
  EXPECT_EQ(r.classes.at("grab.stalk_stuck"), *r.reworked);
  EXPECT_EQ(r.classes.at("grab.only_leaves"), 0u);
  EXPECT_EQ(r.classes.at("grab.good") + *r.reworked, r.completed);
  EXPECT_EQ(r.counts.at("compost"), r.scrapped);
  // What is still on its way at the end: at most the sorting point's, the tray's 4, the
  // person's and the belt's 30.
  EXPECT_LE(r.scrapped, other);
  EXPECT_GE(r.scrapped + 1, other);
  EXPECT_LE(*r.reworked, stuck);
  EXPECT_GE(*r.reworked + 36, stuck);
}

// Run to a precision: the rounds stop once the half-width `run` prints is within the target,
// and the summary is that of a plain run of the final replications, to the bit, since run r
// is the same run however many are run.
TEST(ScenarioRunner, RunToAPrecisionIsAPlainRunOfItsFinalReplications) {
  Scenario s = example("three_station_line.toml");
  s.run.horizon = engine::Time::seconds(2000);
  s.run.replications = 4;
  const RunSummary plain4 = ScenarioRunner::run(s, nullptr, 1);
  const double target = plain4.kpi("throughput_per_h").half_width / 2;
  const RunSummary r = ScenarioRunner::run(s, {"throughput_per_h", target, 1000}, nullptr, 2);
  ASSERT_TRUE(r.target);
  EXPECT_TRUE(r.target->reached);
  EXPECT_EQ(r.target->kpi, "throughput_per_h");
  EXPECT_LE(r.kpi("throughput_per_h").half_width, target);
  // The first round, the scenario's four, was not enough.
  EXPECT_GT(r.replications, 4u);
  s.run.replications = r.replications;
  const RunSummary plain = ScenarioRunner::run(s, nullptr, 2);
  ASSERT_EQ(r.kpis.size(), plain.kpis.size());
  for (std::size_t k = 0; k < r.kpis.size(); ++k) {
    EXPECT_EQ(r.kpis[k].ci.mean, plain.kpis[k].ci.mean) << r.kpis[k].name;
    EXPECT_EQ(r.kpis[k].ci.half_width, plain.kpis[k].ci.half_width) << r.kpis[k].name;
  }
  EXPECT_EQ(r.to_json()["target"]["reached"], true);
  // Every round was measured in the same intervals, so the warm-up is judged from all the runs.
  ASSERT_TRUE(r.warmup);
  EXPECT_EQ(r.warmup->runs, r.replications);
  EXPECT_EQ(r.to_json()["warmup"], plain.to_json()["warmup"]);
  EXPECT_NE(r.to_table().find(fmt::format("\n  run to throughput_per_h +- {:g}: reached with {} "
                                          "replications\n",
                                          target, r.replications)),
            std::string::npos);
}

// `cropline run` judges its warm-up from its own runs, as `cropline warmup` would from the same
// runs, and says so where it is short. An M/M/1 queue at rho 0.9 that starts empty fills for
// a few relaxation times (1 / (mu (1 - sqrt(rho))^2) = 380 s), which 100 runs of 5000 s tell
// from their noise.
TEST(ScenarioRunner, ARunJudgesItsWarmupFromItsOwnRuns) {
  Scenario s = example("mm1.toml");
  s.run.warmup = engine::Time::zero();
  s.run.horizon = engine::Time::seconds(5000);
  s.run.replications = 100;
  const RunSummary r = ScenarioRunner::run(s, nullptr, 2);
  ASSERT_TRUE(r.warmup);
  const WarmupStudy study = WarmupStudy::run(s, 1000, 1);
  EXPECT_EQ(r.warmup->json().dump(), study.json().dump());
  EXPECT_EQ(study.verdict(), "short");
  ASSERT_FALSE(r.warnings.empty());
  EXPECT_EQ(r.warnings.back(), study.warning().value_or(""));
  EXPECT_EQ(r.to_json()["warmup"], study.check_json());
  EXPECT_NE(r.to_table().find("  WARNING: the warm-up of 0 s is short: the runs settle after "),
            std::string::npos);
  // The meter's marks are not the line's events.
  s.run.replications = 2;
  s.run.warmup = engine::Time::seconds(5000);
  std::uint64_t events = 0;
  for (std::uint64_t run = 0; run < 2; ++run)
    events += ScenarioRunner::run_replication(s, run).events;
  EXPECT_EQ(ScenarioRunner::run(s).events, events);

  // Nothing to judge it by: one run, or a run to an item count.
  s.run.replications = 1;
  EXPECT_FALSE(ScenarioRunner::run(s).warmup);
  EXPECT_TRUE(ScenarioRunner::run(s).to_json()["warmup"].is_null());
  s.run.replications = 2;
  s.run.horizon.reset();
  s.run.items = 1000;
  EXPECT_FALSE(ScenarioRunner::run(s).warmup);
}

TEST(ScenarioRunner, APrecisionNotReachedStopsAtTheMaximum) {
  Scenario s = example("three_station_line.toml");
  s.run.horizon = engine::Time::seconds(2000);
  s.run.replications = 2;
  const RunSummary r = ScenarioRunner::run(s, {"throughput_per_h", 1e-6, 5}, nullptr, 1);
  ASSERT_TRUE(r.target);
  EXPECT_FALSE(r.target->reached);
  EXPECT_EQ(r.replications, 5u);
  EXPECT_NE(r.to_table().find("  run to throughput_per_h +- 1e-06: NOT reached within 5 "
                              "replications (--max-replications)\n"),
            std::string::npos);
}

TEST(ScenarioRunner, APrecisionIsRefusedWhereItCannotBeRunTo) {
  Scenario s = example("three_station_line.toml");
  s.run.horizon = engine::Time::seconds(200);
  const auto message = [&](const Scenario& t, const char* kpi) {
    try {
      (void)ScenarioRunner::run(t, {kpi, 1, 10}, nullptr, 1);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_EQ(message(s, "good_per_hour"),
            "unknown KPI 'good_per_hour' to run to a precision; did you mean 'good_per_h'?");
  EXPECT_EQ(message(s, "good_per_h"),
            "'three-station line' does not report 'good_per_h', which it was asked to run to a "
            "precision of");
  Scenario u =
      ScenarioLoader::load_file(fmt::format("{}/broccoli_row.toml", CROPLINE_SCENARIOS_DIR));
  u.run.parameter_uncertainty = true;
  u.run.outer_draws = 5;
  EXPECT_EQ(message(u, "good_per_h"),
            "'broccoli row' runs under parameter uncertainty: its Monte Carlo interval is over "
            "the means of its 5 posterior draws, which more replications at each draw do not "
            "bring together; raise [run] outer_draws instead");
}

}  // namespace
}  // namespace cropline::scenarios
