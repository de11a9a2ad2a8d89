// What a cell's schedule says, as text and JSON, for the broccoli picker of Table 4.

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "models/presets/BroccoliPicker.hpp"
#include "models/presets/KaleHarvester.hpp"
#include "scheduling/CellSchedule.hpp"
#include "scheduling/ScheduleBuilder.hpp"

namespace cropline::scheduling {
namespace {

CellSchedule broccoli(double speed) {
  models::BroccoliPicker::Spec spec;
  spec.name = "picker";
  spec.arm_speed = engine::units::m_per_s(speed);
  return {"picker", "broccoli_picker", "head",
          ScheduleBuilder::workcell(models::BroccoliPicker::describe(spec), std::nullopt), 1};
}

TEST(CellSchedule, BroccoliCycleIsTable4sTimePerHead) {
  const CellSchedule c = broccoli(3.4);
  EXPECT_NEAR(c.cycle_time(), 11.37, 1e-12);
  EXPECT_NEAR(c.items_per_hour(), 3600 / 11.37, 1e-9);
  EXPECT_EQ(c.bottleneck(), (std::vector<std::string>{"picker/arm"}));
  EXPECT_EQ(c.regime().transient, 0u);
  EXPECT_EQ(c.regime().cyclicity, 1u);
  // Reach at 0, clamp and cut after the reach, release after the cut.
  EXPECT_DOUBLE_EQ(c.offsets()[0], 0.0);
  EXPECT_NEAR(c.offsets()[1], 2.27, 1e-12);
  EXPECT_NEAR(c.offsets()[2], 2.27 + 2.02, 1e-12);
}

TEST(CellSchedule, TextAndJson) {
  const CellSchedule c = broccoli(2.8);
  const nlohmann::json j = c.json();
  EXPECT_EQ(j["cell"], "picker");
  EXPECT_NEAR(j["cycle_time_s"].get<double>(), c.cycle_time(), 0);
  EXPECT_EQ(j["critical_circuit"].size(), 4u);
  EXPECT_EQ(j["operations"].size(), 4u);
  EXPECT_EQ(j["arcs"].size(), 5u);
  const std::string text = c.text();
  EXPECT_NE(text.find(fmt::format("  cycle time      {:.9f} s", c.cycle_time())),
            std::string::npos);
  EXPECT_NE(text.find("  bottleneck      picker/arm\n"), std::string::npos);
  EXPECT_NE(text.find("periodic from cycle 0, repeating every 1 cycle"), std::string::npos);
}

// Names longer than the resource column (a cell named at length) widen it for every
// operation, so that the operations' names stay in one column.
TEST(CellSchedule, ALongResourceNameWidensItsColumn) {
  models::KaleHarvester::Spec spec;
  spec.name = "harvester_over_pipeline_7";
  const CellSchedule c{
      spec.name, "kale_harvester", "kale",
      ScheduleBuilder::workcell(models::KaleHarvester::describe(spec), std::nullopt), 1};
  const std::string text = c.text();
  // "harvester_over_pipeline_7/pipeline" is the longest name, 34 characters.
  EXPECT_NE(text.find("  harvester_over_pipeline_7/pipeline index"), std::string::npos) << text;
  EXPECT_NE(text.find("  harvester_over_pipeline_7/arm      reach in"), std::string::npos) << text;
}

}  // namespace
}  // namespace cropline::scheduling
