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
  // When the window's first and last attempts ended, and the attempts after the first
  // instant: attempts over that span is a rate without the window's part-cycles at its ends,
  // exact for a fixed cycle (one attempt, or K at one instant, a cycle).
  engine::Time first_attempt, last_attempt;
  std::uint64_t attempts_after_first = 0;

  void attempt(engine::Time now) {
    if (attempts.value() == 0) {
      first_attempt = now;
    } else if (now > first_attempt) {
      ++attempts_after_first;
    }
    last_attempt = now;
    attempts.add();
  }
  std::map<std::string, engine::Counter> failures;
  std::map<std::string, engine::Tally> quality;

  void reset(engine::Time now) {
    wip.reset(now);
    time_in_system.reset();
    completed.reset();
    scrapped.reset();
    attempts.reset();
    good.reset();
    attempts_after_first = 0;
    for (auto& [k, c] : failures) c.reset();
    for (auto& [k, t] : quality) t.reset();
  }
};

}  // namespace cropline::models
