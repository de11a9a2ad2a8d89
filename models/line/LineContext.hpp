#pragma once

#include <map>
#include <memory>
#include <optional>
#include <string>

#include "engine/Resource.hpp"
#include "engine/Simulation.hpp"
#include "models/calibration/ReplicationParameters.hpp"
#include "models/equipment/FlowStats.hpp"
#include "models/equipment/ShiftCalendar.hpp"
#include "models/line/ItemAttributes.hpp"
#include "models/line/LineSpec.hpp"
#include "models/line/RunOptions.hpp"

namespace cropline::models {

class WorkcellStepTables;

// What a component is built with inside a line: the simulation, the line's flow statistics,
// how the run is made (deterministic, with parameter uncertainty), the replication's drawn
// calibrations, and the working hours of stations that have none of their own.
struct LineContext {
  engine::Simulation& sim;
  FlowStats& flow;
  const RunOptions& options;
  ReplicationParameters& parameters;
  const std::optional<ShiftCalendar>& shifts;
  // The line's crews by name (empty when it has none).
  const std::map<std::string, std::unique_ptr<engine::Resource>>& crews;
  // The attributes the line's items carry (nullptr: none).
  const ItemAttributes* attributes;
  // The line, for what components look up in it (their calendar); nullptr in tests of a cell
  // alone.
  const LineSpec* line;
  // Where the line's workcells share their steps (nullptr: each keeps its own).
  WorkcellStepTables* step_tables = nullptr;

  std::optional<ShiftCalendar> calendar_of(
      const std::string& component, const std::optional<ShiftCalendar>& fallback = {}) const {
    return line ? line->calendar_of(component, fallback) : fallback;
  }

  // Where each of a component's attributes sits in an item.
  std::vector<std::size_t> attributes_of(const std::vector<AttributeDraw>& given) const {
    std::vector<std::size_t> at;
    for (const AttributeDraw& a : given) at.push_back(*attributes->index_of(a.name));
    return at;
  }
};

}  // namespace cropline::models
