#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "models/line/LineSpec.hpp"

namespace cropline::models {

// Exact steady state of a serial line of single-server exponential stations as a continuous-
// time Markov chain: the first station is saturated, the last passes parts to a sink, and
// buffers of finite capacity sit between neighbours (capacity 0: direct hand-over). Transfer
// is blocking after service, and a buffer's capacity counts waiting parts only, as in Line.
//
// A state is each station's status (starved, busy, blocked) and each buffer's level; the
// reachable states are enumerated from an empty line and the balance equations pi Q = 0,
// sum(pi) = 1 are solved with Eigen. Meant for small lines: the state count grows as the
// product of (capacity + 3) over the buffers.
class MarkovLine {
 public:
  MarkovLine(std::vector<double> rates, std::vector<std::size_t> buffers);

  // The chain of a line built as: saturated source -> station -> [buffer] -> station ... ->
  // sink, every station single-server, exponential and reliable. Throws std::invalid_argument
  // saying which part of the line does not fit.
  static MarkovLine of_line(const LineSpec& line);

  double throughput() const { return throughput_; }  // parts per time unit of the rates
  // Long-run share of time each station is busy, blocked, starved.
  const std::vector<double>& busy() const { return busy_; }
  const std::vector<double>& blocked() const { return blocked_; }
  const std::vector<double>& starved() const { return starved_; }
  std::size_t state_count() const { return states_; }
  // Station i's name in the line it was made of, or "station i+1" (counted from 1) for a
  // chain made from rates alone.
  std::string station_name(std::size_t i) const;

  // What `cropline analyze` prints for the scenario named `scenario`: the throughput an hour
  // (the rates taken per second) and each station's shares, as text or as one JSON object
  // {"scenario", "states", "throughput_per_h", "stations": [{"name", "busy", "blocked",
  // "starved"}]}, the stations in line order.
  std::string text(const std::string& scenario) const;
  nlohmann::json json(const std::string& scenario) const;

 private:
  std::vector<double> rates_;
  std::vector<std::size_t> buffers_;
  double throughput_ = 0;
  std::vector<double> busy_, blocked_, starved_;
  std::vector<std::string> names_;
  std::size_t states_ = 0;
};

}  // namespace cropline::models
