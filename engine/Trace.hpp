#pragma once

#include <cstdint>
#include <functional>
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
// Records are kept, or, given a sink, handed to it as they come (a replay's trace written to
// disk as the run goes).
//
// Besides activities, models record instants (start == end): a machine entering a state
// ("state busy"), a buffer's new level (the level as the item), an item leaving the line
// ("out") and a failed item ("failed: KIND").
class Trace {
 public:
  using Sink = std::function<void(const TraceRecord&)>;
  Trace() = default;
  explicit Trace(Sink sink) : sink_(std::move(sink)) {}

  void record(Time start, Time end, std::string_view resource, std::string_view activity,
              std::uint64_t item) {
    if (sink_) {
      sink_({start, end, std::string(resource), std::string(activity), item});
      return;
    }
    records_.push_back({start, end, std::string(resource), std::string(activity), item});
  }
  const std::vector<TraceRecord>& records() const { return records_; }
  void clear() { records_.clear(); }

 private:
  Sink sink_;
  std::vector<TraceRecord> records_;
};

}  // namespace cropline::engine
