// The Gantt chart: one bar per operation with a duration, critical ones in their colour.

#include <algorithm>
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "models/presets/KaleHarvester.hpp"
#include "reports/GanttSvg.hpp"
#include "scheduling/ScheduleBuilder.hpp"
#include "tests/reports/Occurrences.hpp"

namespace cropline::reports {
using scheduling::CellSchedule;
using scheduling::ScheduleBuilder;
namespace {

using testing::occurrences;

TEST(GanttSvg, OneBarPerTimedOperationCriticalInRed) {
  models::KaleHarvester::Spec spec;
  spec.name = "harvester";
  spec.crop = models::KaleCrop::mature_greenhouse();
  spec.crop.finger_speed = engine::units::deg_per_s(40);
  spec.pipeline_index = engine::Time::seconds(0.5);
  const ScheduleBuilder::Belt belt{"belt", 0.2, 30, 6.0};
  const CellSchedule c("harvester", "kale_harvester", "kale",
                       ScheduleBuilder::workcell(models::KaleHarvester::describe(spec), belt), 1);
  const std::string svg = GanttSvg::render({c});
  EXPECT_EQ(svg.rfind("<svg xmlns=\"http://www.w3.org/2000/svg\"", 0), 0u);
  EXPECT_EQ(svg.substr(svg.size() - 7), "</svg>\n");
  // Six arm operations (all critical), the index and the belt's headway. The return ends
  // exactly where the next cycle begins, so it needs no second bar.
  EXPECT_EQ(occurrences(svg, "<title>"), 8u);
  EXPECT_EQ(occurrences(svg, "fill=\"#b2182b\" stroke"), 6u);
  EXPECT_EQ(occurrences(svg, ", critical</title>"), 6u);
  EXPECT_NE(svg.find(">harvester/pipeline</text>"), std::string::npos);
  EXPECT_NE(svg.find(">belt</text>"), std::string::npos);
  // A legend names the colours.
  EXPECT_NE(svg.find(">critical operation (on the bottleneck circuit)</text>"), std::string::npos);
  EXPECT_NE(svg.find(">other operation</text>"), std::string::npos);
  // Bars wide enough carry their operation's name.
  EXPECT_GE(occurrences(svg, "fill=\"#ffffff\" font-size=\"11\""), 3u);
  // Bars come in cycle order: their start times (wrapped into the cycle) never decrease.
  std::vector<double> starts;
  for (std::size_t at = svg.find(" s from "); at != std::string::npos;
       at = svg.find(" s from ", at + 1)) {
    starts.push_back(std::fmod(std::stod(svg.substr(at + 8)), c.cycle_time()));
  }
  ASSERT_EQ(starts.size(), 8u);
  EXPECT_TRUE(std::is_sorted(starts.begin(), starts.end()));
}

}  // namespace
}  // namespace cropline::reports
