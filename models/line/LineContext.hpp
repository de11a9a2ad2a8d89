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
#include "models/line/RunOptions.hpp"

namespace cropline::models {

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
};

}  // namespace cropline::models
