#pragma once

#include <optional>
#include <string>
#include <vector>

#include "models/cells/Workcell.hpp"
#include "models/line/LineSpec.hpp"
#include "scheduling/CellSchedule.hpp"
#include "scheduling/EventGraph.hpp"

namespace cropline::scheduling {

// Builds the timed event graphs of a line from its specification, with the same durations the
// simulator uses (rounded to its nanosecond tick), so that a deterministic run of the line
// follows the graphs' earliest firing exactly.
//
// A crop cell fed by a saturated source and delivering to a sink, directly or over one belt
// conveyor that it alone feeds and that never fills, is scheduled alone (the belt spacing the
// items it takes by pitch / speed). Every other part of a line is scheduled whole
// (WholeLine). Shapes without a fixed cycle (splits, merges, random durations) are refused
// with a SchedulingError that names the component.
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

  // Where a workcell's graph meets the rest of a line: per item of its plan cycle, in the
  // order taken, the vertex at which it is taken (the take completes as the item is handed
  // in); in the order delivered, the vertex at which it is handed on.
  struct Ports {
    std::vector<std::size_t> takes, gives;
  };

  // One schedule per connected part of the line: a crop cell between a saturated source and a
  // sink (over a belt or not) is scheduled as the cell alone; any other deterministic chain of
  // sources, stations, buffers, belts and workcells as a whole line (WholeLine).
  static std::vector<CellSchedule> build(const models::LineSpec& line);

  // A duration as the simulator waits it: rounded to whole nanoseconds.
  static double tick(double seconds) { return engine::Time::seconds(seconds).to_seconds(); }

  // A described workcell (the papers' three machines are their presets' descriptions): its
  // plan's operation runs as vertices, each resource's sequence and the described waits as
  // arcs (models::WorkcellPlan), a hand-over after each delivery. Throws SchedulingError for an
  // operation with a random duration. With `ports` (a cell inside a line), each taken item
  // has a take vertex of its own before its operation, and `ports` says where they are.
  static EventGraph workcell(const models::WorkcellSpec& spec, const std::optional<Belt>& belt,
                             Ports* ports = nullptr);

  // Whether, on the graph's earliest firing, a belt ever holds more items than it can.
  static bool would_fill(const CellSchedule& schedule, const Belt& belt);
};

}  // namespace cropline::scheduling
