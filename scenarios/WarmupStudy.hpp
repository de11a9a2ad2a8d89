#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "engine/ConfidenceInterval.hpp"
#include "engine/Mser.hpp"
#include "models/line/LineResult.hpp"
#include "scenarios/Scenario.hpp"

namespace cropline::scenarios {

// Whether a scenario's warm-up is long enough. Every run of the scenario is measured from its
// start, warm-up included, in equal intervals; each interval's WIP (time-average) and
// throughput are averaged over the runs, and MSER-5 (engine::Mser) finds in each series where
// the start-up transient ends. A warm-up shorter than that leaves part of the start-up in
// every forecast: a belt still filling, a queue still growing. Whether that part matters is
// asked of the runs themselves: the mean after MSER's cut less the mean after the warm-up,
// paired in each run, with its Student t interval over the runs, which are independent where
// the intervals of one run are not.
struct WarmupStudy {
  struct Series {
    std::string name;            // "wip", "throughput_per_h"
    std::vector<double> values;  // by interval, the mean over the runs
    engine::Mser mser;
    double settles_s = 0;  // the intervals MSER deletes, as a time from the start
    // The series' mean over the intervals after the scenario's warm-up, and how much later a
    // start at MSER's cut moves it: the cut's mean less the warm-up's, in each run, with its
    // 95 % interval over the runs.
    double mean_after_warmup = 0;
    engine::ConfidenceInterval shift;
    // What the shift must exceed to count: the larger of its interval's half-width over the
    // runs and twice the standard error of the batch means MSER keeps. The runs' spread is
    // the noise where runs differ; the batches' where they do not, as with an output periodic
    // from the start in every run, which the intervals cut at different phases.
    double noise() const;
    // "enough" where the series settles within the warm-up, or later but the shift is within
    // its noise (what the warm-up leaves of the start-up is lost in it); "short" where it is
    // not; "not settled" where MSER finds no end in the first half of the run.
    std::string verdict(double warmup_s) const;
  };

  std::string scenario;
  std::string window;  // the scenario's, as RunSpec::window() gives it
  std::uint64_t runs = 0;
  std::uint32_t intervals = 0;
  double interval_s = 0;
  double warmup_s = 0;
  std::vector<Series> series;

  // At most this many interval values, over every run and both series, are held.
  static constexpr std::uint64_t kMaxValues = 20'000'000;
  // The intervals a study takes unless told otherwise.
  static constexpr std::uint32_t kIntervals = 1000;
  // Throws InputError for a scenario that runs to an item count (the intervals need an end),
  // of one run (the shift needs two), or of more runs than kMaxValues allows.
  static WarmupStudy run(const Scenario& s, std::uint32_t intervals = kIntervals,
                         unsigned jobs = 0);
  // Why `runs` runs of `s` cannot be studied in `intervals` intervals (the message run
  // throws); none where they can.
  static std::optional<std::string> unfit(const Scenario& s, std::uint64_t runs,
                                          std::uint32_t intervals);
  // The study of runs already made, each measured in the same intervals (LineResult::intervals,
  // from ScenarioRunner::run_replication): results[r] is run r of `s`.
  static WarmupStudy of(const Scenario& s, const std::vector<models::LineResult>& results);

  // The check `cropline run` makes of every scenario it can: the study of its own runs in
  // kIntervals intervals, or fewer where there are more than a thousand runs, so that it holds
  // at most kCheckValues interval values; none below kFewestIntervals (past 10,000 runs), where
  // MSER-5's batches would be too coarse to place a cut. 0 where the runs cannot be checked.
  static constexpr std::uint64_t kCheckValues = 1'000'000;
  static constexpr std::uint32_t kFewestIntervals = 100;
  static std::uint32_t check_intervals(const Scenario& s, std::uint64_t runs);
  // What `cropline run` says of a warm-up that is not enough; none where it is.
  std::optional<std::string> warning() const;
  // The verdict and each series' cut, shift and noise, without the series' values.
  nlohmann::json check_json() const;
  // The warm-up the series ask for, the latest of their ends; none where one has not settled.
  std::optional<double> suggested_s() const;
  // "enough" if every series' verdict is, else "not settled" if one's is, else "short".
  std::string verdict() const;
  std::string text() const;
  nlohmann::json json() const;
};

}  // namespace cropline::scenarios
