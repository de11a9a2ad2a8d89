#pragma once

#include <string>
#include <vector>

#include "scheduling/CellSchedule.hpp"

namespace cropline::reports {

// The periodic schedule of one or more cells as a Gantt chart in SVG: one row per resource
// (in the order the cycle reaches them), one cycle of the event graph wide, operations in
// cycle order and wrapped around the cycle, the critical circuit in its own colour (a legend
// says which), each bar labelled with its operation where it is wide enough, and a tooltip.
class GanttSvg {
 public:
  static std::string render(const std::vector<scheduling::CellSchedule>& cells);
};

}  // namespace cropline::reports
