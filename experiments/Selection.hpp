#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "experiments/Sweep.hpp"
#include <nlohmann/json.hpp>

#include "engine/ConfidenceInterval.hpp"
#include "scenarios/Scenario.hpp"

namespace cropline::experiments {

// Which of several lines is best in one KPI, with a guarantee: "if the best is better than
// every other by at least delta, this is it, with probability at least 95 %". Kim and Nelson's
// procedure KN (engine::KimNelson) runs every line with common random numbers (A's seed, run r
// of each on the streams of (seed, r)): a first stage of n0 runs of each, then one run at a
// time of each line still in, until one is left. A line leaves once its mean falls behind
// another's by more than an allowance that shrinks with the runs; the allowance rests on the
// variance of the pair's paired differences, so lines that share their randomness need fewer
// runs. A line that is clearly behind leaves early and costs no more runs.
//
// Runs are made in rounds of several runs of each line still in, and the screening reads them
// one run at a time, as the procedure is written: what a round makes past a line's leaving is
// not read. So the choice and every line's runs are the same on any number of threads.
struct Selection {
  struct Request {
    std::string kpi = "good_per_h";
    double delta = 0;     // the indifference zone, in the KPI's unit
    bool lowest = false;  // choose the lowest (a cycle time, scrap) instead of the highest
    std::uint64_t first_stage = 0;          // n0; 0: A's [run] replications
    std::uint64_t max_replications = 1000;  // of one line; the procedure stops there if not done
  };

  struct Line {
    char letter = 'A';
    std::string scenario, file;
    std::uint64_t runs = 0;            // the procedure read: until it left, or to the end
    engine::ConfidenceInterval level;  // the KPI's mean over those runs, 95 %, on its own
    bool out = false;
    char by = 0;  // the line it fell behind, when out
  };

  // The most lines: A to Z.
  static constexpr std::size_t kMaxLines = 26;

  Request request;
  std::string unit;  // the KPI's
  double confidence = 0.95;
  double h2 = 0;     // the procedure's constant for these lines and n0
  double bound = 0;  // runs of each line after which it must end, from the first stage
  std::uint64_t seed = 0;
  std::vector<Line> lines;
  std::vector<std::string> notes;
  char selected = 'A';
  bool reached = true;     // ended by the procedure, not by max_replications
  bool tied = false;       // the lines left gave the same mean (the same line, as the KPI sees it)
  std::uint64_t runs = 0;  // read, all lines together
  std::uint64_t runs_made = 0;  // made, with those of a round past a line's leaving

  using Progress = std::function<void(std::uint64_t, std::uint64_t)>;
  // Throws InputError for fewer than 2 or more than kMaxLines lines, an unknown KPI, a delta
  // that is not positive, a first stage outside 2 .. max_replications, a line under parameter
  // uncertainty, and a line that does not report the KPI in a run. `progress` hears (runs
  // made, runs planned so far) after each run.
  static Selection run(std::vector<scenarios::Scenario> lines, const Request& request,
                       unsigned jobs = 0, const Progress& progress = {});

  // The points of one study of a sweep as the lines to choose among, in the sweep's order,
  // each named by its scenario and the values that vary within the study
  // ("kale pipeline, K = 1 (harvester.finger_speed=60 deg/s)"). `study` may be left out when
  // the sweep has one. Throws InputError for a study it does not have (or none named among
  // several), and for more than kMaxLines points.
  static std::vector<scenarios::Scenario> points_of(const Sweep& sweep,
                                                    const std::optional<std::string>& study);

  nlohmann::json json() const;
  std::string text() const;
};

}  // namespace cropline::experiments
