#include <filesystem>
#include <fstream>
#include <sstream>

#include "experiments/Sweep.hpp"
#include <fmt/format.h>
#include <gtest/gtest.h>

#include "models/line/Components.hpp"
#include "scenarios/ScenarioError.hpp"

namespace cropline::experiments {
namespace {

namespace fs = std::filesystem;

const std::string kDir = CROPLINE_SWEEPS_DIR;

TEST(Sweep, ExpandsEachStudyToItsCartesianProduct) {
  const Sweep s = Sweep::load_file(kDir + "/examples.toml");
  ASSERT_EQ(s.points.size(), 6u);  // 3 buffer sizes x 1 horizon, 3 repair times x 1 horizon
  EXPECT_EQ(s.points[0].values.at("component.b1.capacity"), "1");
  EXPECT_EQ(s.points[2].values.at("component.b1.capacity"), "4");
  EXPECT_EQ(
      models::LineSpec::get<models::Buffer>(s.points[2].scenario.line.components[2])->capacity, 4u);
  // The range 10 s .. 50 s by 20 s.
  EXPECT_EQ(s.points[3].values.at("component.press.breakdowns.time_to_repair.mean"), "10 s");
  EXPECT_EQ(s.points[5].values.at("component.press.breakdowns.time_to_repair.mean"), "50 s");
  const auto& press =
      *models::LineSpec::get<models::Station>(s.points[5].scenario.line.components[1]);
  EXPECT_DOUBLE_EQ(press.breakdowns->time_to_repair.canonical().mean(), 50.0);
  // Every point: the sweep's seed and replications (common random numbers), its own hash of
  // its study and text, which does not hold the replication count.
  for (const auto& p : s.points) {
    EXPECT_EQ(p.scenario.run.seed, 11u);
    EXPECT_EQ(p.scenario.run.replications, 4u);
    EXPECT_EQ(p.hash.size(), 16u);
    EXPECT_EQ(p.hash, Sweep::hash_text(p.study_name + "\n" + p.resolved_text));
    EXPECT_EQ(p.resolved_text.find("replications = 4"), std::string::npos);
  }
  EXPECT_NE(s.points[0].hash, s.points[1].hash);
}

// The messages a sweep fails with; "accepted" if it loads.
std::string load_error(const std::string& text) {
  try {
    (void)Sweep::load_string(text, "bad.toml", kDir);
  } catch (const scenarios::ScenarioError& e) {
    return e.what();
  }
  return "accepted";
}

TEST(Sweep, BadPathsAreNamedWithTheirPlace) {
  const std::string text = R"(
[sweep]
name = "bad"

[[study]]
base = "../../scenarios/examples/three_station_line.toml"
[[study.parameter]]
path = "component.b3.capacity"
values = [1]
)";
  EXPECT_EQ(load_error(text),
            "bad.toml:7:1: error: parameter 'component.b3.capacity': the base scenario has no "
            "component 'b3'; did you mean 'b1'?");
}

// A scenario where a sweep belongs gets one error that says what it is, not one for every
// sweep table it lacks and every scenario table it has.
TEST(Sweep, AScenarioGivenAsASweepIsToldWhatItIs) {
  EXPECT_EQ(load_error("# a line\n[scenario]\nname = \"x\"\n[[component]]\nname = \"s\"\n"),
            "bad.toml:2:2: error: this file is a scenario (it has [scenario]), not a sweep: run "
            "it with 'cropline run', or name it as the base of a sweep's [[study]]");
  EXPECT_EQ(load_error("[run]\nhorizon = \"1 h\"\n[[component]]\nname = \"s\"\n"),
            "bad.toml:3:3: error: this file is a scenario (it has [[component]]), not a sweep: "
            "run it with 'cropline run', or name it as the base of a sweep's [[study]]");
  // A sweep that lacks its [sweep] table is still told so.
  EXPECT_EQ(load_error("[[study]]\nbase = \"a.toml\"\n"),
            "bad.toml:1:1: error: the sweep is missing 'sweep' (a table)");
}

TEST(Sweep, ABaseThatCannotBeReadIsToldAtItsKey) {
  const std::string text =
      "[sweep]\nname = \"bad\"\n[[study]]\nbase = \"../../scenarios/examples/no_such_line.toml\"\n";
  EXPECT_EQ(load_error(text), fmt::format("bad.toml:4:8: error: 'base' of study 1: cannot read "
                                          "'{}/../../scenarios/examples/no_such_line.toml': "
                                          "cannot open the file",
                                          kDir));
}

TEST(Sweep, AValueTheScenarioRefusesIsReportedForItsPoint) {
  const std::string text = R"(
[sweep]
name = "bad"

[[study]]
base = "../../scenarios/examples/three_station_line.toml"
[[study.parameter]]
path = "component.b1.capacity"
values = [0]
)";
  const std::string error = load_error(text);
  EXPECT_NE(error.find("'capacity' of buffer 'b1' must be at least 1, found 0"), std::string::npos)
      << error;
}

// A study of the three-station line varying one parameter as `values` or `range` say.
std::string study(const std::string& parameter, const std::string& extra = "") {
  return R"(
[sweep]
name = "bad"
)" + extra +
         R"(
[[study]]
base = "../../scenarios/examples/three_station_line.toml"
[[study.parameter]]
)" + parameter +
         "\n";
}

TEST(Sweep, APathNamingATableIsRefused) {
  EXPECT_EQ(load_error(study("path = \"run\"\nvalues = [1, 2]")),
            "bad.toml:7:1: error: parameter 'run': 'run' names a table of the base scenario, not "
            "a value");
  EXPECT_EQ(load_error(study("path = \"component\"\nvalues = [1]")),
            "bad.toml:7:1: error: parameter 'component': 'component' names a list of tables of "
            "the base scenario, not a value");
}

TEST(Sweep, RangesMustBeFiniteAndAdvance) {
  const std::string quantities =
      "error: 'range' needs finite numbers with from <= to and a positive step, all in the "
      "unit of 'from' ('s')";
  for (const char* range : {R"({ from = "nan s", to = "10 s", step = "1 s" })",
                            R"({ from = "1 s", to = "inf s", step = "1 s" })",
                            R"({ from = "0x1p3 s", to = "10 s", step = "1 s" })"}) {
    const std::string e =
        load_error(study(fmt::format("path = \"run.horizon\"\nrange = {}", range)));
    EXPECT_NE(e.find(quantities), std::string::npos) << range << ": " << e;
  }
  EXPECT_NE(load_error(study("path = \"run.horizon\"\nrange = { from = \"1 s\", to = \"10 s\", "
                             "step = \"1e-20 s\" }"))
                .find("'range' would give endless values; a parameter takes at most 10000"),
            std::string::npos);
  EXPECT_NE(load_error(study("path = \"component.b1.capacity\"\nrange = { from = 1, to = "
                             "1000000000, step = 1 }"))
                .find("'range' would give 1e+09 values; a parameter takes at most 10000"),
            std::string::npos);
}

TEST(Sweep, ABaselineIsOneOfTheValues) {
  const Sweep s = Sweep::load_string(
      study("path = \"component.b1.capacity\"\nvalues = [1, 2, 4]\nbaseline = 2"), "ok.toml", kDir);
  EXPECT_EQ(s.baselines.at("../../scenarios/examples/three_station_line.toml")
                .at("component.b1.capacity"),
            "2");
  EXPECT_EQ(load_error(study("path = \"component.b1.capacity\"\nvalues = [1, 2, 4]\nbaseline = 3")),
            "bad.toml:10:12: error: 'baseline' 3 is not one of the parameter's values (1, 2, 4)");
}

TEST(Sweep, NestedPointsCountEveryDrawTowardsTheRunLimit) {
  // 100 posterior draws of 100,000 replications are 10^7 runs a point: two points are too many.
  const std::string e = load_error(
      study("path = \"run.parameter_uncertainty\"\nvalues = [true]\n[[study.parameter]]\npath = "
            "\"run.outer_draws\"\nvalues = [100]\n[[study.parameter]]\npath = "
            "\"component.b1.capacity\"\nvalues = [1, 2]",
            "replications = 100000\n"));
  EXPECT_NE(e.find("counting each replication at every posterior draw; a sweep takes at most "
                   "10000000"),
            std::string::npos)
      << e;
}

TEST(Sweep, PointsThatWouldHoldTooMuchTextAreRefusedBeforeTheyAreMade) {
  // A base of 100 KB (a long description) swept over 3000 capacities would hold 300 MB of
  // scenario text, and its parsed scenarios besides: a 1 MB base at 10,000 points ran out of
  // memory.
  const fs::path dir = fs::temp_directory_path() / "cropline_sweep_text";
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ifstream in(kDir + "/../../scenarios/examples/three_station_line.toml");
  std::stringstream base;
  base << in.rdbuf();
  std::string text = base.str();
  const std::string key = "description = \"";
  text.insert(text.find(key) + key.size(), std::string(100'000, 'x'));
  std::ofstream(dir / "base.toml") << text;
  const auto sweep = [&](const std::string& values) {
    return "[sweep]\nname = \"text\"\n[[study]]\nbase = \"base.toml\"\n[[study.parameter]]\n"
           "path = \"component.b1.capacity\"\nvalues = [" +
           values + "]\n";
  };
  const Sweep one = Sweep::load_string(sweep("1"), "text.toml", dir.string());
  const double size = static_cast<double>(one.points.at(0).resolved_text.size());
  std::string values = "1";
  for (int i = 2; i <= 3000; ++i) values += fmt::format(", {}", i);
  try {
    (void)Sweep::load_string(sweep(values), "text.toml", dir.string());
    FAIL();
  } catch (const scenarios::ScenarioError& e) {
    EXPECT_EQ(std::string(e.what()),
              fmt::format("text.toml:3:1: error: the sweep's points would hold {:.0f} MiB of "
                          "scenario text, {:.1f} KiB a point; a sweep holds at most 256 MiB: "
                          "fewer points, or a smaller base scenario",
                          3000 * size / (1 << 20), size / 1024));
  }
  EXPECT_EQ(Sweep::load_string(sweep("1, 2, 3"), "text.toml", dir.string()).points.size(), 3u);
  fs::remove_all(dir);
}

TEST(Sweep, TooManyPointsAreRefusedBeforeAnyIsMade) {
  std::string params;
  for (const char* p : {"b1", "b2"}) {
    params += fmt::format(
        "path = \"component.{}.capacity\"\nrange = {{ from = 1, to = 1000, step = 1 }}\n"
        "[[study.parameter]]\n",
        p);
  }
  params += "path = \"run.seed\"\nvalues = [1]";
  const std::string e = load_error(study(params));
  EXPECT_NE(e.find("the sweep has 1000000 points and up to 10000000 runs so far; a sweep takes "
                   "at most 100000 points and 10000000 runs"),
            std::string::npos)
      << e;
}

TEST(Sweep, AMisspeltStoppingKpiIsRefused) {
  const std::string e =
      load_error(study("path = \"component.b1.capacity\"\nvalues = [1]",
                       "stop = { kpi = \"throughput\", half_width = 5, max_replications = 40 }"));
  EXPECT_NE(e.find("unknown KPI 'throughput' in 'stop' of [sweep]; did you mean "
                   "'throughput_per_h'?"),
            std::string::npos)
      << e;
}

TEST(Sweep, TwoStudiesOfTheSameScenarioKeepTheirOwnPoints) {
  const std::string text = R"(
[sweep]
name = "twice"
[[study]]
name = "first"
base = "../../scenarios/examples/three_station_line.toml"
[[study]]
name = "second"
base = "../../scenarios/examples/three_station_line.toml"
)";
  const Sweep s = Sweep::load_string(text, "twice.toml", kDir);
  ASSERT_EQ(s.points.size(), 2u);
  EXPECT_EQ(s.points[0].resolved_text, s.points[1].resolved_text);
  EXPECT_NE(s.points[0].hash, s.points[1].hash);
}

}  // namespace
}  // namespace cropline::experiments
