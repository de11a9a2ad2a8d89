#pragma once

#include <optional>
#include <string>
#include <vector>

#include "models/cells/Workcell.hpp"
#include "models/line/LineSpec.hpp"
#include "scheduling/CellSchedule.hpp"
#include "scheduling/EventGraph.hpp"

namespace cropline::scheduling {

// Builds the timed event graph of every crop cell of a line from its specification, with the
// same durations the simulator uses (rounded to its nanosecond tick), so that a deterministic
// run of the line follows the graph's earliest firing exactly.
//
// Each cell must be fed by a saturated source and deliver to a sink, directly or over one
// belt conveyor that it alone feeds; the belt then spaces the items it takes by pitch / speed.
// Other shapes (stations, buffers, shared belts whose order is not fixed) have no fixed cycle
// and are refused with a SchedulingError that names the component.
class ScheduleBuilder {
 public:
  // A belt after the cell: the least time between two items it takes, how many it holds,
  // how long one rides on it.
  struct Belt {
    std::string name;
    double headway_s;
    std::size_t capacity;
    double transit_s;
  };

  static std::vector<CellSchedule> build(const models::LineSpec& line);

  // A described workcell (the papers' three machines are their presets' descriptions): its
  // plan's operation runs as vertices, each resource's sequence and the described waits as
  // arcs (models::WorkcellPlan), a hand-over after each delivery. Throws SchedulingError for an
  // operation with a random duration.
  static EventGraph workcell(const models::WorkcellSpec& spec, const std::optional<Belt>& belt);

  // Whether, on the graph's earliest firing, a belt ever holds more items than it can.
  static void check_belt(const CellSchedule& schedule, const Belt& belt);
};

}  // namespace cropline::scheduling
