#pragma once

#include <cstdint>
#include <map>
#include <string>

#include "engine/Counter.hpp"
#include "engine/Tally.hpp"
#include "engine/Time.hpp"
#include "engine/TimeWeighted.hpp"

namespace cropline::models {

// Line-wide flow statistics that sources and sinks update: items in the line (WIP), time in
// system, items out and items scrapped. Reset at the end of the warm-up.
struct FlowStats {
  std::uint64_t next_id = 0;
  engine::TimeWeighted wip;
  engine::Tally time_in_system;
  engine::Counter completed;
  engine::Counter scrapped;
  // Cells that handle crops: attempts, good items, failures by kind, quality outcomes.
  engine::Counter attempts;
  engine::Counter good;
  std::map<std::string, engine::Counter> failures;
  std::map<std::string, engine::Tally> quality;

  void reset(engine::Time now) {
    wip.reset(now);
    time_in_system.reset();
    completed.reset();
    scrapped.reset();
    attempts.reset();
    good.reset();
    for (auto& [k, c] : failures) c.reset();
    for (auto& [k, t] : quality) t.reset();
  }
};

}  // namespace cropline::models
