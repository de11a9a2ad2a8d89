#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "models/equipment/IntervalMeter.hpp"

namespace cropline::models {

// What one run of a line measured over its observation window (after the warm-up).
struct LineResult {
  struct Machine {
    std::string name;
    std::vector<double> shares;  // by MachineState
  };
  double window_s = 0;
  double throughput_per_h = 0;
  double wip = 0;
  double time_in_system_s = 0;
  std::uint64_t completed = 0;
  std::uint64_t scrapped = 0;
  // For a line that packs or unpacks: the units inside the items completed, per hour.
  std::optional<double> units_per_h;
  std::uint64_t events = 0;
  std::vector<Machine> machines;
  // What a buffer held over the window: its time-average and largest content, and the share
  // of the time it was full.
  struct Content {
    double mean = 0, max = 0, full_share = 0, empty_share = 0;
  };
  std::map<std::string, Content> buffers;
  // Items each source made and each sink received over the window.
  std::map<std::string, std::uint64_t> counts;
  // For a line that sends failed items somewhere: the completed items that had been reworked,
  // and the failed items sent to each destination ("in_place" for those left where they are).
  std::optional<std::uint64_t> reworked;
  std::map<std::string, std::uint64_t> failed_to;
  // Items completed of each value of each attribute, as "attribute.value".
  std::map<std::string, std::uint64_t> classes;
  // Each crew's utilisation: the time-average share of its people at work.
  std::map<std::string, double> crews;
  // Crop cells only (attempts == 0 elsewhere).
  std::uint64_t attempts = 0;
  std::uint64_t good = 0;
  // The time per attempt, fitted to the attempts' times (0 with fewer than two instants), and
  // the fit's standard error: how finely the window resolves it.
  double time_per_attempt_s = 0;
  double time_per_attempt_se_s = 0;
  std::map<std::string, std::uint64_t> failures;
  std::map<std::string, double> quality;  // mean of each quality outcome
  // The calibrated parameter groups the line's crops use (a ParameterGroups set).
  std::uint32_t parameter_groups = 0;
  // When asked for (Line::RunControl::intervals): the run from its start, warm-up included,
  // in equal intervals of `interval_s`, with the time-average WIP and the items completed in
  // each.
  using Interval = IntervalMeter::Interval;
  double interval_s = 0;
  std::vector<Interval> intervals;
};

}  // namespace cropline::models
