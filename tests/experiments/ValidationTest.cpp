#include <string>
#include <vector>

#include "experiments/Validation.hpp"
#include <fmt/format.h>
#include <gtest/gtest.h>

namespace cropline::experiments {
namespace {

TEST(Validation, AValidScenarioIsCounted) {
  const std::string file = fmt::format("{}/kale_pipeline.toml", CROPLINE_SCENARIOS_DIR);
  const Validation v = Validation::of_file(file);
  ASSERT_TRUE(v.valid());
  EXPECT_EQ(v.kind, "scenario");
  EXPECT_EQ(v.text(),
            file + ": valid: scenario 'kale pipeline, K = 1', 4 components, 3 transfers\n");
  const nlohmann::json j = v.json();
  EXPECT_EQ(j["valid"], true);
  EXPECT_EQ(j["components"], 4);
  EXPECT_EQ(j["transfers"], 3);
  EXPECT_FALSE(j.contains("diagnostics"));
}

TEST(Validation, AValidSweepCountsItsPoints) {
  const Validation v = Validation::of_file(fmt::format("{}/nightly.toml", CROPLINE_SWEEPS_DIR));
  ASSERT_TRUE(v.valid());
  EXPECT_EQ(v.kind, "sweep");
  EXPECT_EQ(v.json()["points"], 38);
  EXPECT_EQ(v.json()["studies"], 3);
}

// Every problem, located, as the text's lines and as JSON's objects.
TEST(Validation, EveryProblemIsLocated) {
  const std::string file =
      fmt::format("{}/scenarios/malformed/31_duplicate_component.toml", CROPLINE_TESTS_DIR);
  const Validation v = Validation::of_file(file);
  ASSERT_EQ(v.diagnostics.size(), 3u);
  EXPECT_EQ(v.kind, "scenario");
  const nlohmann::json j = v.json();
  EXPECT_EQ(j["valid"], false);
  ASSERT_EQ(j["diagnostics"].size(), v.diagnostics.size());
  std::string lines;
  for (std::size_t i = 0; i < v.diagnostics.size(); ++i) {
    const auto& d = j["diagnostics"][i];
    EXPECT_EQ(d["file"], file);
    EXPECT_EQ(d["line"], v.diagnostics[i].line);
    EXPECT_EQ(d["column"], v.diagnostics[i].column);
    EXPECT_EQ(d["message"], v.diagnostics[i].message);
    lines += v.diagnostics[i].to_string() + "\n";
  }
  EXPECT_EQ(v.text(), lines);
  EXPECT_EQ(j["diagnostics"][0]["line"], 35);
  EXPECT_EQ(j["diagnostics"][0]["column"], 8);
  EXPECT_EQ(j["diagnostics"][0]["message"], "component 'm1' is declared twice (first at line 15)");
  EXPECT_FALSE(j.contains("name"));
}

// Several files: one object that is valid only if every file is, with each file's own.
TEST(Validation, SeveralFilesAreOneObject) {
  const std::vector<Validation> all = {
      Validation::of_file(fmt::format("{}/kale_pipeline.toml", CROPLINE_SCENARIOS_DIR)),
      Validation::of_file("no/such/file.toml")};
  const nlohmann::json j = Validation::json(all);
  EXPECT_EQ(j["valid"], false);
  ASSERT_EQ(j["files"].size(), 2u);
  EXPECT_EQ(j["files"][0], all[0].json());
  EXPECT_EQ(j["files"][1]["diagnostics"][0]["message"], "cannot open the file");
  EXPECT_EQ(Validation::json({all[0], all[0]})["valid"], true);
  // One file is its own object, as before.
  EXPECT_EQ(Validation::json({all[1]}), all[1].json());
}

TEST(Validation, AMissingFileIsADiagnosticToo) {
  const Validation v = Validation::of_file("no/such/file.toml");
  ASSERT_EQ(v.diagnostics.size(), 1u);
  EXPECT_EQ(v.diagnostics[0].to_string(), "no/such/file.toml:1:1: error: cannot open the file");
}

}  // namespace
}  // namespace cropline::experiments
