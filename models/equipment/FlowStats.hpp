#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "engine/Counter.hpp"
#include "engine/OnlineRegression.hpp"
#include "engine/Tally.hpp"
#include "engine/Time.hpp"
#include "engine/TimeWeighted.hpp"
#include "models/equipment/IntervalMeter.hpp"

namespace cropline::models {

// Line-wide flow statistics that sources and sinks update: items in the line (WIP), time in
// system, items out and items scrapped. Reset at the end of the warm-up.
struct FlowStats {
  std::uint64_t next_id = 0;
  // Changed only through add_wip, so that a meter hears each change.
  engine::TimeWeighted wip;
  // Where the run is read in intervals (Line::RunControl::intervals); else none.
  IntervalMeter* meter = nullptr;
  void add_wip(engine::Time now, double delta) {
    if (meter != nullptr) [[unlikely]]
      meter->before_change(now);
    wip.add(now, delta);
  }
  engine::Tally time_in_system;
  engine::Counter completed;
  engine::Counter scrapped;
  // Units inside the items completed (a tray of 128 seedlings is 128), for a line that packs
  // or unpacks (`batches`); equal to `completed` otherwise.
  engine::Counter units_completed;
  bool batches = false;
  // Completed items that had failed and were reworked; failed items sent to each destination
  // (a failed_to's name, or "in_place"), by name.
  engine::Counter reworked;
  std::map<std::string, engine::Counter> failed_to;
  // Items completed by value of each declared attribute: classes[attribute][value].
  std::vector<std::vector<engine::Counter>> classes;
  // Cells that handle crops: attempts, good items, failures by kind, quality outcomes.
  engine::Counter attempts;
  engine::Counter good;
  // The time each attempt of the window ended against its index: the fit's slope is the time
  // per attempt, exact for evenly spaced attempts and within O(1/n^2) of a periodic pattern's
  // (see engine::OnlineRegression). Times from the window's first attempt, for precision.
  engine::OnlineRegression attempt_times;
  engine::Time first_attempt;

  void attempt(engine::Time now) {
    if (attempts.value() == 0) first_attempt = now;
    attempt_times.add(double(attempts.value()), (now - first_attempt).to_seconds());
    attempts.add();
  }
  std::map<std::string, engine::Counter> failures;
  std::map<std::string, engine::Tally> quality;

  void reset(engine::Time now) {
    if (meter != nullptr) meter->before_reset(now);
    wip.reset(now);
    time_in_system.reset();
    completed.reset();
    scrapped.reset();
    units_completed.reset();
    reworked.reset();
    for (auto& [k, c] : failed_to) c.reset();
    for (auto& values : classes) {
      for (auto& c : values) c.reset();
    }
    attempts.reset();
    good.reset();
    attempt_times.reset();
    for (auto& [k, c] : failures) c.reset();
    for (auto& [k, t] : quality) t.reset();
  }
};

}  // namespace cropline::models
