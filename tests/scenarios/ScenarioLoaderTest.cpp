#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "engine/InputError.hpp"
#include "models/calibration/CalibrationSet.hpp"
#include "models/equipment/JointArm.hpp"
#include "models/line/Components.hpp"
#include "scenarios/ScenarioError.hpp"
#include "scenarios/ScenarioLoader.hpp"
#include "tests/scenarios/HostileInput.hpp"

namespace cropline::scenarios {
namespace {

namespace fs = std::filesystem;

std::string read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// Every file in the corpus is malformed in one way; its .expected file holds the exact
// messages (file, line, column, what was expected, what was found).
TEST(ScenarioLoader, EveryMalformedFileGivesItsExactError) {
  int files = 0;
  for (const auto& entry : fs::directory_iterator(CROPLINE_MALFORMED_DIR)) {
    if (entry.path().extension() != ".toml") continue;
    ++files;
    const std::string name = entry.path().filename().string();
    fs::path expected_path = entry.path();
    expected_path.replace_extension(".expected");
    const std::string expected = read(expected_path);
    try {
      (void)ScenarioLoader::load_string(read(entry.path()), name);
      ADD_FAILURE() << name << " was accepted";
    } catch (const ScenarioError& e) {
      EXPECT_EQ(std::string(e.what()) + "\n", expected) << name;
      for (const Diagnostic& d : e.diagnostics()) {
        EXPECT_EQ(d.file, name);
        EXPECT_GE(d.line, 1u);
        EXPECT_GE(d.column, 1u);
      }
    }
  }
  EXPECT_GE(files, 30);
}

// Every quoted quantity of every shipped scenario ("3.5 m/s", "20 s"), its number made
// extreme and its unit kept, one at a time: each alone may be in range while what follows
// from it (a belt's ride, a gantry's move, a time plus a duration) is not. Each must be
// refused as bad input, or load and run a simulated minute; anything else thrown would end
// `cropline run` as an internal error.
TEST(ScenarioLoader, EveryQuantityAtAnExtremeIsRefusedOrRuns) {
  std::vector<fs::path> files;
  for (const char* dir : {CROPLINE_SCENARIOS_DIR, CROPLINE_EXAMPLES_DIR}) {
    for (const auto& entry : fs::directory_iterator(dir)) {
      if (entry.path().extension() == ".toml") files.push_back(entry.path());
    }
  }
  std::sort(files.begin(), files.end());
  int tried = 0, ran = 0;
  for (const fs::path& file : files) {
    const std::string text = read(file);
    for (auto q = testing::quantity_at(text, 0); q; q = testing::quantity_at(text, q->at)) {
      for (const std::string& x : testing::kExtremeNumbers) {
        std::string changed = text;
        changed.replace(q->at, q->length, x);
        ++tried;
        try {
          testing::run_briefly(ScenarioLoader::load_string(changed, "extreme.toml"));
          ++ran;
        } catch (const InputError&) {
          // Refused, with its place, or stopped as a runaway: what must happen.
        } catch (const std::exception& e) {
          ADD_FAILURE() << file.filename().string() << " at byte " << q->at << ": " << x << ": "
                        << e.what();
        }
      }
    }
  }
  // The shipped scenarios have a few hundred quantities; most extremes are refused.
  EXPECT_GT(tried, 1000);
  EXPECT_GT(ran, 100);
}

TEST(ScenarioLoader, ExamplesLoad) {
  int files = 0;
  for (const auto& entry : fs::directory_iterator(CROPLINE_EXAMPLES_DIR)) {
    if (entry.path().extension() != ".toml") continue;
    ++files;
    EXPECT_NO_THROW((void)ScenarioLoader::load_file(entry.path().string())) << entry.path();
  }
  EXPECT_GE(files, 3);
}

TEST(ScenarioLoader, ReadsEveryPartOfALine) {
  const Scenario s =
      ScenarioLoader::load_file(fmt::format("{}/unreliable_machine.toml", CROPLINE_EXAMPLES_DIR));
  EXPECT_EQ(s.name, "unreliable machine");
  EXPECT_EQ(s.run.horizon, engine::Time::seconds(50000));
  EXPECT_EQ(s.run.warmup, engine::Time::seconds(1000));
  EXPECT_EQ(s.run.replications, 10u);
  EXPECT_EQ(s.run.seed, 3u);
  ASSERT_EQ(s.line.components.size(), 3u);
  const auto& press = *models::LineSpec::get<models::Station>(s.line.components[1]);
  EXPECT_DOUBLE_EQ(press.process_time.canonical().mean(), 2.0);
  ASSERT_TRUE(press.breakdowns.has_value());
  EXPECT_DOUBLE_EQ(press.breakdowns->time_to_failure.canonical().mean(), 300.0);
  EXPECT_EQ(press.breakdowns->clock, models::BreakdownSpec::Clock::working);
  EXPECT_EQ(s.line.transfers.size(), 2u);
  EXPECT_NE(s.text.find("[[component]]"), std::string::npos);
}

TEST(ScenarioLoader, MissingFileIsReported) {
  try {
    (void)ScenarioLoader::load_file("/nonexistent/line.toml");
    FAIL();
  } catch (const ScenarioError& e) {
    EXPECT_STREQ(e.what(), "/nonexistent/line.toml:1:1: error: cannot open the file");
  }
}

// A scenario with [calibration] naming `csv` (written beside it as trials.csv), in a folder
// of its own; returns the scenario's path.
std::string scenario_with_trials(const std::string& folder, const std::string& key,
                                 const std::string& csv) {
  const fs::path dir = fs::temp_directory_path() / folder;
  fs::create_directories(dir);
  std::ofstream(dir / "trials.csv") << csv;
  std::string text = read(fs::path(CROPLINE_SCENARIOS_DIR) / "kale_pipeline.toml");
  text += fmt::format("\n[calibration]\n{} = \"trials.csv\"\n", key);
  std::ofstream(dir / "line.toml") << text;
  return (dir / "line.toml").string();
}

TEST(ScenarioLoader, TrialDataAreReadBesideTheScenario) {
  const std::string path = scenario_with_trials(
      "cropline_trials_ok", "kale_grab_success_by_finger_speed",
      "finger_speed_deg_s,success_rate_pct,trials,successes\n20,93.75,96,90\n40,93.75,96,90\n"
      "60,93.75,96,90\n80,93.75,96,90\n100,93.75,96,90\n");
  const Scenario s = ScenarioLoader::load_file(path);
  ASSERT_TRUE(s.run.calibrations);
  const auto& replaced = s.run.calibrations->data().replaced();
  ASSERT_EQ(replaced.size(), 1u);
  EXPECT_EQ(replaced[0].source, (fs::path(path).parent_path() / "trials.csv").string());
  EXPECT_EQ(s.run.options().calibrations, s.run.calibrations);
  const auto& k = s.run.calibrations->kale();
  EXPECT_NEAR(k.success(0, 0, 20), k.success(0, 0, 100), 1e-9);
}

TEST(ScenarioLoader, MalformedTrialDataAreReportedInTheirFile) {
  const std::string path = scenario_with_trials(
      "cropline_trials_bad", "kale_grab_success_by_finger_speed",
      "finger_speed_deg_s,success_rate_pct,trials,successes\n20,93.75,96,90\n40,93.75,96,90\n"
      "60,93.75,96,90\n80,93.75,96,90\n100,93.75,ninety-six,90\n");
  try {
    (void)ScenarioLoader::load_file(path);
    FAIL();
  } catch (const ScenarioError& e) {
    const std::string csv = (fs::path(path).parent_path() / "trials.csv").string();
    EXPECT_EQ(std::string(e.what()),
              csv +
                  ":6:11: error: trials for kale_grab_success_by_finger_speed: column 'trials' "
                  "holds 'ninety-six', not a number");
  }
}

TEST(ScenarioLoader, CalibrationKeysAreCheckedAtTheScenario) {
  const std::string path =
      scenario_with_trials("cropline_trials_keys", "kale_grab_success_by_finger_sped", "x\n");
  try {
    (void)ScenarioLoader::load_file(path);
    FAIL();
  } catch (const ScenarioError& e) {
    EXPECT_EQ(std::string(e.what()),
              path +
                  ":58:1: error: unknown key 'kale_grab_success_by_finger_sped' in "
                  "[calibration]; did you mean 'kale_grab_success_by_finger_speed'?");
  }
  const std::string missing = fs::path(path).parent_path() / "nowhere.csv";
  std::string text = read(path);
  text.replace(text.find("trials.csv"), 10, "nowhere.csv");
  text.replace(text.find("finger_sped"), 11, "finger_speed");
  try {
    (void)ScenarioLoader::load_string(text, path);
    FAIL();
  } catch (const ScenarioError& e) {
    EXPECT_EQ(std::string(e.what()),
              path +
                  ":58:37: error: [calibration] kale_grab_success_by_finger_speed: cannot "
                  "read '" +
                  missing + "': cannot open the file");
  }
}

TEST(ScenarioLoader, AWorkcellsArmMovesTakeTheArmsTimes) {
  // robot_a as the kale paper's kind of arm (two 0.5 m links, joints at 180 deg/s and
  // 900 deg/s^2, the vertical axis at 0.5 m/s and 2 m/s^2); its reach from the belt to the hole
  // takes what the arm model says, and robot_b's straight-line move 0.5 / 1 + 1 / 4 s.
  std::string text =
      read(fs::path(CROPLINE_MALFORMED_DIR) / "89_workcell_place_out_of_an_arms_reach.toml");
  for (const char* l : {"link1 = \"0.2 m\"", "link2 = \"0.2 m\""}) {
    text.replace(text.find(l), std::string(l).size(), std::string(l, 8) + "\"0.5 m\"");
  }
  const Scenario s = ScenarioLoader::load_string(text, "arms.toml");
  const auto& w = *s.line.first<models::Workcell>();
  constexpr double rad = 3.141592653589793 / 180;
  const models::JointArm arm(
      0.5, 0.5,
      {models::AxisLimits{180 * rad, 900 * rad}, models::AxisLimits{180 * rad, 900 * rad},
       models::AxisLimits{0.5, 2.0}});
  EXPECT_DOUBLE_EQ(w.operations[0].duration.canonical().mean(),
                   arm.move_time({0.4, 0.5, 0}, {0.4, 0, 0}));
  EXPECT_DOUBLE_EQ(w.operations[4].duration.canonical().mean(), 0.75);
  EXPECT_EQ(w.places.size(), 4u);
  ASSERT_TRUE(w.operations[0].move.has_value());
  EXPECT_EQ(w.places[(*w.operations[0].move)[1]].name, "hole_a");
}

}  // namespace
}  // namespace cropline::scenarios
