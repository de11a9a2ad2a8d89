#include <gtest/gtest.h>

#include "scenarios/ScenarioLoader.hpp"
#include "scenarios/ScenarioRunner.hpp"

namespace cropline::scenarios {
namespace {

Scenario example(const char* name) {
  return ScenarioLoader::load_file(std::string(CROPLINE_EXAMPLES_DIR) + "/" + name);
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

}  // namespace
}  // namespace cropline::scenarios
