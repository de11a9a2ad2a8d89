#include <string>
#include <vector>

#include "experiments/Optimizer.hpp"
#include "experiments/Selection.hpp"
#include "experiments/Sweep.hpp"
#include <fmt/format.h>
#include <gtest/gtest.h>

#include "engine/InputError.hpp"
#include "engine/KimNelson.hpp"
#include "scenarios/ScenarioLoader.hpp"
#include "scenarios/ScenarioRunner.hpp"
#include "scenarios/WarmupStudy.hpp"

namespace cropline::experiments {
namespace {

scenarios::Scenario scenario_file(const char* name) {
  return scenarios::ScenarioLoader::load_file(fmt::format("{}/{}", CROPLINE_SCENARIOS_DIR, name));
}

// The broccoli row with its arm at `speed` m/s, observed for five minutes: short runs, whose
// differences common random numbers leave noisy enough for the screening to take its time.
scenarios::Scenario broccoli_at(const char* speed) {
  scenarios::Scenario s = scenario_file("broccoli_row.toml");
  s.text.replace(s.text.find("arm_speed = \"3.4 m/s\""), 21,
                 fmt::format("arm_speed = \"{} m/s\"", speed));
  s.text.replace(s.text.find("horizon = \"2 h\""), 15, "horizon = \"5 min\"");
  s.text.replace(s.text.find("name = \"broccoli row\""), 21,
                 fmt::format("name = \"broccoli, arm at {} m/s\"", speed));
  return scenarios::ScenarioLoader::load_string(s.text, fmt::format("arm_{}.toml", speed));
}

double good_per_h_in(const scenarios::Scenario& s, std::uint64_t r) {
  for (const auto& [name, v] :
       scenarios::ScenarioRunner::kpi_values(s, scenarios::ScenarioRunner::run_replication(s, r))) {
    if (name == "good_per_h") return v;
  }
  throw std::out_of_range("good_per_h");
}

// One, two and four grippers: each doubling nearly doubles the good kale an hour, hundreds
// of items/h against a zone of 50 and a noise of about 1, so the first stage (A's 10
// replications) settles it. Each line's level is `cropline run`'s with those runs.
TEST(Selection, FourGrippersLeadFromTheFirstStage) {
  Selection::Request q;
  q.delta = 50;
  const std::vector<scenarios::Scenario> lines = {scenario_file("kale_pipeline.toml"),
                                                  scenario_file("kale_pipeline_k2.toml"),
                                                  scenario_file("kale_pipeline_k4.toml")};
  const Selection s = Selection::run(lines, q, 2);
  EXPECT_EQ(s.selected, 'C');
  EXPECT_TRUE(s.reached);
  EXPECT_FALSE(s.tied);
  EXPECT_EQ(s.request.first_stage, 10u);
  EXPECT_DOUBLE_EQ(s.h2, engine::KimNelson(3, 10, 50).h2());
  EXPECT_EQ(s.runs, 30u);
  EXPECT_EQ(s.runs_made, 30u);
  EXPECT_TRUE(s.notes.empty());
  EXPECT_EQ(s.lines[0].by, 'B');
  EXPECT_EQ(s.lines[1].by, 'C');
  EXPECT_FALSE(s.lines[2].out);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(s.lines[i].runs, 10u);
    const auto alone = scenarios::ScenarioRunner::run(lines[i], nullptr, 1).kpi("good_per_h");
    EXPECT_EQ(s.lines[i].level.mean, alone.mean) << i;
    EXPECT_EQ(s.lines[i].level.half_width, alone.half_width) << i;
  }
  EXPECT_NE(s.text().find("selected: C ('kale pipeline, K = 4'), after 30 runs in all.\nIf one "
                          "line is better than every other by 50 items/h or more, this is it "
                          "with probability at least 95 %.\n"),
            std::string::npos);
  EXPECT_EQ(s.json()["selected"], "C");
  EXPECT_EQ(s.json()["lines"][0]["out_by"], "B");
}

// Arms at 2.9, 2.92 and 2.94 m/s over five minutes. The rounds after the first stage make
// four runs of each line still in, and the screening reads them one run at a time: the fates
// are those of the procedure fed run by run, which this test works out from the lines' runs
// themselves, and the same on one thread as on two.
TEST(Selection, ScreensRunByRunWhateverTheRoundsAndThreads) {
  const std::vector<scenarios::Scenario> lines = {broccoli_at("2.9"), broccoli_at("2.92"),
                                                  broccoli_at("2.94")};
  Selection::Request q;
  q.delta = 0.5;
  // The progress heard: every run made once, in order, each round's total announced with it.
  std::uint64_t heard = 0, last_total = 0;
  const Selection s = Selection::run(lines, q, 1, [&](std::uint64_t done, std::uint64_t total) {
    EXPECT_EQ(done, ++heard);
    EXPECT_LE(done, total);
    EXPECT_GE(total, last_total);
    last_total = total;
  });
  EXPECT_EQ(heard, s.runs_made);
  EXPECT_EQ(last_total, s.runs_made);
  EXPECT_EQ(Selection::run(lines, q, 2).json(), s.json());
  ASSERT_TRUE(s.reached);

  engine::KimNelson kn(3, 10, 0.5);
  std::vector<std::vector<double>> values(3);
  while (!kn.done()) {
    std::vector<double> x(3);
    for (std::size_t i = 0; i < 3; ++i) {
      if (!kn.in(i)) continue;
      x[i] = good_per_h_in(lines[i], kn.observations());
      values[i].push_back(x[i]);
    }
    kn.add(x);
  }
  EXPECT_EQ(s.selected, 'A' + static_cast<char>(kn.leader()));
  std::uint64_t runs = 0;
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(s.lines[i].runs, kn.fate(i).observations) << i;
    EXPECT_EQ(s.lines[i].out, kn.fate(i).out) << i;
    EXPECT_DOUBLE_EQ(s.lines[i].level.mean, kn.mean(i)) << i;
    runs += kn.fate(i).observations;
  }
  EXPECT_EQ(s.runs, runs);
  // What the rounds made: 10, then 4 at a time (an eighth of 14, 18 and 22 is under 4) to
  // the round in which the last line left.
  const std::uint64_t last = std::max({s.lines[0].runs, s.lines[1].runs, s.lines[2].runs});
  EXPECT_GT(last, 10u) << "the screening must take more than the first stage here";
  std::uint64_t made = 30;
  for (std::uint64_t r = 10; r < last; r += 4) {
    for (const auto& l : s.lines) made += l.runs > r ? 4 : 0;
  }
  EXPECT_EQ(s.runs_made, made);
}

// A line against itself: every paired difference is 0, so every allowance is 0 at once and
// the procedure ends at its first stage, the two tied; A, the first named, is chosen.
TEST(Selection, ALineAgainstItselfIsTied) {
  const scenarios::Scenario a = scenario_file("seedling_transplanter.toml");
  Selection::Request q;
  q.delta = 1;
  q.first_stage = 3;
  const Selection s = Selection::run({a, a}, q, 2);
  EXPECT_TRUE(s.tied);
  EXPECT_TRUE(s.reached);
  EXPECT_EQ(s.selected, 'A');
  EXPECT_EQ(s.bound, 0.0);
  EXPECT_EQ(s.runs, 6u);
  EXPECT_NE(s.text().find("A, B give the same mean of good_per_h: A ('"), std::string::npos)
      << s.text();
}

// The lowest cycle: the fastest arm's, 11.94 s at 3.0 m/s against 12.40 s and 12.90 s.
TEST(Selection, TheLowestIsChosenWhereLowerIsBetter) {
  Selection::Request q;
  q.kpi = "cycle_time_s";
  q.lowest = true;
  q.delta = 0.05;
  scenarios::Scenario a = broccoli_at("2.8"), b = broccoli_at("3.0"), c = broccoli_at("2.9");
  const Selection s = Selection::run({a, b, c}, q, 2);
  EXPECT_EQ(s.selected, 'B');
  EXPECT_EQ(s.lines[0].by, 'B');  // 2.8 m/s behind both: the first named
  EXPECT_LT(s.lines[1].level.mean, s.lines[2].level.mean);
  EXPECT_NE(s.text().find("select the line with the lowest cycle_time_s"), std::string::npos);
  EXPECT_EQ(s.json()["goal"], "lowest");
}

// A zone far inside the noise would need about a million runs of each; at a cap of 12 the
// lines still in are named and the leader is chosen without the guarantee.
TEST(Selection, StopsAtItsCapNotSeparated) {
  Selection::Request q;
  q.delta = 0.01;
  q.max_replications = 12;
  const Selection s =
      Selection::run({broccoli_at("2.9"), broccoli_at("2.92"), broccoli_at("2.94")}, q, 2);
  EXPECT_FALSE(s.reached);
  EXPECT_GT(s.bound, 1e6);
  std::size_t still_in = 0;
  for (const auto& l : s.lines) still_in += l.out ? 0 : 1;
  EXPECT_GE(still_in, 2u);
  for (const auto& l : s.lines) {
    if (!l.out) {
      EXPECT_EQ(l.runs, 12u);
    }
  }
  EXPECT_NE(s.text().find("not separated within 12 runs of each line: "), std::string::npos);
  EXPECT_NE(s.text().find(", past --max-replications 12\n"), std::string::npos);
}

// A line whose warm-up is short carries part of its start-up into its level: the first stage's
// runs judge it as `cropline run` would. M/M/1 at rho 0.9 from empty against the same after a
// warm-up of 5000 s, 100 runs of 5000 s each, choosing the lower WIP; at a cap of the first
// stage the leader is named as the lowest, without the guarantee.
TEST(Selection, AShortWarmupIsNotedAndTheLeaderIsTheLowestWhereLowerIsBetter) {
  scenarios::Scenario empty = scenario_file("examples/mm1.toml");
  empty.run.warmup = engine::Time::zero();
  empty.run.horizon = engine::Time::seconds(5000);
  empty.run.replications = 100;
  scenarios::Scenario warm = empty;
  warm.run.warmup = engine::Time::seconds(5000);
  Selection::Request q;
  q.kpi = "wip";
  q.lowest = true;
  q.delta = 0.5;
  q.max_replications = 100;
  const Selection s = Selection::run({empty, warm}, q, 2);
  const auto warning = scenarios::WarmupStudy::run(empty, 1000, 1).warning();
  ASSERT_TRUE(warning);
  ASSERT_EQ(s.notes.size(), 2u);  // the windows' note, then A's warm-up
  EXPECT_EQ(s.notes[1], "A: " + *warning);
  EXPECT_FALSE(s.reached);
  EXPECT_EQ(s.selected, 'B');
  EXPECT_NE(s.text().find("  B        100  8.6864 +- 0.471   lowest mean, not separated\n"),
            std::string::npos)
      << s.text();
}

// That `points_of(sweep, study)` is refused with `message`.
void expect_points_refused(const Sweep& sweep, const std::optional<std::string>& study,
                           const std::string& message) {
  try {
    Selection::points_of(sweep, study);
    ADD_FAILURE() << "not refused: " << message;
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), message);
  }
}

// The nightly sweep's kale study, five finger speeds by three gripper counts: fifteen lines,
// each named by the two values that vary (the horizon, the same in all, is left out), on the
// sweep's seed and replications.
TEST(Selection, ASweepsStudyGivesTheLines) {
  const Sweep sweep = Sweep::load_file(fmt::format("{}/nightly.toml", CROPLINE_SWEEPS_DIR));
  const std::vector<scenarios::Scenario> lines = Selection::points_of(sweep, "kale");
  ASSERT_EQ(lines.size(), 15u);
  EXPECT_EQ(lines.front().name,
            "kale pipeline, K = 1 (harvester.finger_speed=20 deg/s, harvester.grippers=1)");
  EXPECT_EQ(lines.back().name,
            "kale pipeline, K = 1 (harvester.finger_speed=100 deg/s, harvester.grippers=4)");
  for (const auto& s : lines) {
    EXPECT_EQ(s.run.seed, 20261214u);
    EXPECT_EQ(s.run.replications, 20u);
    EXPECT_EQ(s.path, sweep.path);
  }
  expect_points_refused(sweep, std::nullopt,
                        "sweep 'nightly' has 3 studies (kale, broccoli, seedlings): name the one "
                        "to select from with --study");
  expect_points_refused(sweep, "kael",
                        "sweep 'nightly' has no study 'kael' (did you mean 'kale'?); its "
                        "studies: kale, broccoli, seedlings");
  // One study needs no name.
  const Sweep buffers = Sweep::load_file(fmt::format("{}/buffer_size.toml", CROPLINE_SWEEPS_DIR));
  EXPECT_EQ(Selection::points_of(buffers, std::nullopt).size(), 12u);
}

// One scenario over --vary values, as optimize makes its candidates: the lines are named by
// the values, and the point with four grippers is the K = 4 file's line, run for run.
TEST(Selection, AScenarioOverVaryValuesGivesTheLines) {
  const std::string kale = fmt::format("{}/kale_pipeline.toml", CROPLINE_SCENARIOS_DIR);
  const std::vector<scenarios::Scenario> lines = Selection::points_of(
      Optimizer::candidates(kale, {Optimizer::parse_variable("component.harvester.grippers=1,2,4")},
                            10),
      std::nullopt);
  ASSERT_EQ(lines.size(), 3u);
  EXPECT_EQ(lines[2].name, "kale pipeline, K = 1 (harvester.grippers=4)");
  Selection::Request q;
  q.delta = 50;
  const Selection s = Selection::run(lines, q, 2);
  EXPECT_EQ(s.selected, 'C');
  const auto k4 = scenarios::ScenarioRunner::run(scenario_file("kale_pipeline_k4.toml"), nullptr, 2)
                      .kpi("good_per_h");
  EXPECT_EQ(s.lines[2].level.mean, k4.mean);
  EXPECT_EQ(s.lines[2].level.half_width, k4.half_width);
}

TEST(Selection, AStudyOfMoreThanTwentySixPointsIsRefused) {
  const std::string text = fmt::format(R"([sweep]
name = "many"
[[study]]
name = "heads"
base = "{}/kale_pipeline.toml"
[[study.parameter]]
path = "component.harvester.grippers"
range = {{ from = 1, to = 27, step = 1 }}
)",
                                       CROPLINE_SCENARIOS_DIR);
  const Sweep sweep = Sweep::load_string(text, "many.toml", ".");
  ASSERT_EQ(sweep.points.size(), 27u);
  expect_points_refused(sweep, "heads",
                        "study 'heads' of sweep 'many' has 27 points; select chooses among at "
                        "most 26 (A to Z)");
}

void expect_selection_refused(const std::vector<scenarios::Scenario>& lines,
                              const Selection::Request& q, const std::string& message) {
  try {
    Selection::run(lines, q, 1);
    ADD_FAILURE() << "not refused: " << message;
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), message);
  }
}

TEST(Selection, RefusesWhatItCannotTake) {
  const scenarios::Scenario kale = scenario_file("kale_pipeline.toml");
  Selection::Request q;
  q.delta = 1;
  expect_selection_refused({kale}, q, "select chooses among 2 to 26 lines (A to Z), got 1");
  expect_selection_refused(std::vector<scenarios::Scenario>(27, kale), q,
                           "select chooses among 2 to 26 lines (A to Z), got 27");
  Selection::Request typo = q;
  typo.kpi = "good_per_hr";
  expect_selection_refused({kale, kale}, typo,
                           "unknown KPI 'good_per_hr' to select by; did you mean 'good_per_h'?");
  Selection::Request flat = q;
  flat.delta = 0;
  expect_selection_refused(
      {kale, kale}, flat,
      "--delta, the smallest difference in 'good_per_h' worth telling apart, must be "
      "a positive number");
  Selection::Request long_first = q;
  long_first.first_stage = 50;
  long_first.max_replications = 20;
  expect_selection_refused(
      {kale, kale}, long_first,
      "the first stage must be 2 to 20 runs of each line (--max-replications), not 50");
  scenarios::Scenario one = kale;
  one.run.replications = 1;
  expect_selection_refused(
      {one, kale}, q,
      "the first stage must be 2 to 1000 runs of each line (--max-replications), not "
      "1 (A's [run] replications; give --first-stage)");
  scenarios::Scenario drawn = kale;
  drawn.run.parameter_uncertainty = true;
  expect_selection_refused(
      {kale, drawn}, q,
      "select compares the lines' means over replications at their calibrated "
      "estimates; B ('kale pipeline, K = 1') draws its parameters from their "
      "posterior, whose uncertainty more replications do not narrow: set its [run] "
      "parameter_uncertainty = false");
  Selection::Request rate = q;
  rate.kpi = "success_rate";
  rate.first_stage = 2;
  expect_selection_refused(
      {kale, scenario_file("examples/mm1.toml")}, rate,
      "B ('M/M/1, rho 0.9') does not report 'success_rate' in run 0: select needs it "
      "from every line in every run (is it among the line's KPIs, and in its [output] "
      "kpis?)");
}

}  // namespace
}  // namespace cropline::experiments
