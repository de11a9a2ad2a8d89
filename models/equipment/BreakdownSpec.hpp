#pragma once

#include <optional>
#include <string>
#include <vector>

#include "engine/QuantityDistribution.hpp"

namespace cropline::models {

class ParameterReader;

// Failures of one machine. Time to failure counts working time (operation-dependent: the
// failure clock runs only while the machine is busy) or calendar time (time-dependent: it runs
// always, and a failure interrupts whatever the machine is doing). The next time to failure
// counts from the end of the repair. A part interrupted by a failure resumes where it was,
// restarts from the beginning, or is scrapped.
struct BreakdownSpec {
  enum class Clock { working, calendar };
  enum class AfterRepair { resume, restart, scrap };

  engine::TimeDistribution time_to_failure;
  engine::TimeDistribution time_to_repair;
  Clock clock = Clock::working;
  AfterRepair after_repair = AfterRepair::resume;
  // The crew whose people repair it: a repair starts when one of them is free. Empty: the
  // repair starts at once.
  std::string repair_crew = {};
  // Its name among a component's failure modes (a jammed feeder, a worn blade), for the trace.
  std::string mode = {};

  // Reads a `breakdowns` table; nullopt when it has a problem (reported through the reader).
  static std::optional<BreakdownSpec> read(ParameterReader& r);
  // The failure modes of a part of a cell (an arm, a gantry): its `breakdowns` table, then its
  // `failure_mode` tables, each with a `name`, all on one clock. An operation a failure
  // interrupts resumes after the repair. `owner` names the part in the messages.
  static std::vector<BreakdownSpec> read_modes(ParameterReader& r, const std::string& owner);
};

}  // namespace cropline::models
