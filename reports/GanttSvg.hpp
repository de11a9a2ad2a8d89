#pragma once

#include <string>
#include <vector>

#include "scheduling/CellSchedule.hpp"

namespace cropline::reports {

// The periodic schedule of one or more cells as a Gantt chart in SVG: one row per resource,
// one cycle of the event graph wide, operations wrapped around the cycle, the critical
// circuit in its own colour, each bar with a tooltip.
class GanttSvg {
 public:
  static std::string render(const std::vector<scheduling::CellSchedule>& cells);
};

}  // namespace cropline::reports
