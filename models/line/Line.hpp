#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "engine/Resource.hpp"
#include "engine/Simulation.hpp"
#include "engine/TimeWeighted.hpp"
#include "models/calibration/ReplicationParameters.hpp"
#include "models/cells/WorkcellStepTables.hpp"
#include "models/equipment/FlowStats.hpp"
#include "models/line/CrewCalendar.hpp"
#include "models/line/LineComponent.hpp"
#include "models/line/LineGraph.hpp"
#include "models/line/LineResult.hpp"
#include "models/line/LineSpec.hpp"
#include "models/line/RunOptions.hpp"

namespace cropline::models {

// A line built from its spec inside one simulation: components created by their kinds,
// wired along the transfers and started. A buffer is a store; machines connected without a
// buffer between them hand parts over directly (blocking after service, no room to wait).
class Line {
 public:
  struct RunControl {
    engine::Time warmup;
    std::optional<engine::Time> horizon;  // length of the window after the warm-up
    std::optional<std::uint64_t> items;   // or: items out after the warm-up
    // With a horizon: the whole run, warm-up included, in this many equal intervals, each
    // measured (LineResult::intervals) to see where the line settles. Reading the line
    // changes nothing in it, not even its events (IntervalMeter).
    std::uint32_t intervals = 0;
  };

  Line(engine::Simulation& sim, const LineSpec& spec, RunOptions options = {});
  ~Line();

  LineResult run(const RunControl& control);
  // The calibrated parameter groups the line's crop cells rest on (known once it is built).
  ParameterGroups parameter_groups() const { return parameters_.used(); }
  // The tables of steps its workcells share.
  const WorkcellStepTables& step_tables() const { return step_tables_; }

 private:
  engine::Simulation& sim_;
  LineGraph graph_;
  RunOptions options_;
  FlowStats flow_;
  ReplicationParameters parameters_;
  // Crews before components: stations hold leases on them.
  std::map<std::string, std::unique_ptr<engine::Resource>> crews_;
  std::map<std::string, engine::TimeWeighted> crew_in_use_;
  std::map<std::string, std::unique_ptr<CrewCalendar>> crew_calendars_;
  WorkcellStepTables step_tables_;  // its workcells' steps, one table for equal ones
  std::vector<std::unique_ptr<LineComponent>> components_;  // in the spec's order
  std::vector<std::unique_ptr<engine::Store<Item>>> handovers_;
  std::vector<std::unique_ptr<Outlet>> outlets_;
  bool routes_failures_ = false;  // whether failed items go anywhere but the scrap
};

}  // namespace cropline::models
