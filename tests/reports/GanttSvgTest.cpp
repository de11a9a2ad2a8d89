// The Gantt chart: one bar per operation with a duration, critical ones in their colour.

#include <gtest/gtest.h>

#include "reports/GanttSvg.hpp"
#include "scheduling/ScheduleBuilder.hpp"

namespace cropline::reports {
using scheduling::CellSchedule;
using scheduling::ScheduleBuilder;
namespace {

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (auto at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

TEST(GanttSvg, OneBarPerTimedOperationCriticalInRed) {
  models::KaleHarvester::Spec spec;
  spec.name = "harvester";
  spec.crop = models::KaleCrop::mature_greenhouse();
  spec.crop.finger_speed = engine::units::deg_per_s(40);
  spec.pipeline_index = engine::Time::seconds(0.5);
  const ScheduleBuilder::Belt belt{"belt", 0.2, 30, 6.0};
  const CellSchedule c("harvester", "kale_harvester", "kale", ScheduleBuilder::kale(spec, belt), 1);
  const std::string svg = GanttSvg::render({c});
  EXPECT_EQ(svg.rfind("<svg xmlns=\"http://www.w3.org/2000/svg\"", 0), 0u);
  EXPECT_EQ(svg.substr(svg.size() - 7), "</svg>\n");
  // Six arm operations (all critical), the index and the belt's headway. The return ends
  // exactly where the next cycle begins, so it needs no second bar.
  EXPECT_EQ(count(svg, "<title>"), 8u);
  EXPECT_EQ(count(svg, "fill=\"#b2182b\" stroke"), 6u);
  EXPECT_EQ(count(svg, ", critical</title>"), 6u);
  EXPECT_NE(svg.find(">harvester/pipeline</text>"), std::string::npos);
  EXPECT_NE(svg.find(">belt</text>"), std::string::npos);
}

}  // namespace
}  // namespace cropline::reports
