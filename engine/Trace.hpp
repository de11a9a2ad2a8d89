#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "engine/Time.hpp"

namespace cropline::engine {

// One activity of one resource on one item: a bar of a Gantt chart.
struct TraceRecord {
  Time start;
  Time end;
  std::string resource;
  std::string activity;
  std::uint64_t item;
};

// Opt-in activity log. Models record through Simulation::trace(), which is nullptr unless a
// trace was attached, so a run without tracing pays one predictable branch per activity.
class Trace {
 public:
  void record(Time start, Time end, std::string_view resource, std::string_view activity,
              std::uint64_t item) {
    records_.push_back({start, end, std::string(resource), std::string(activity), item});
  }
  const std::vector<TraceRecord>& records() const { return records_; }
  void clear() { records_.clear(); }

 private:
  std::vector<TraceRecord> records_;
};

}  // namespace cropline::engine
