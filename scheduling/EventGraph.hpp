#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "engine/Time.hpp"

namespace cropline::scheduling {

// A timed event graph: operations that repeat every cycle, and arcs u -> v with a number of
// tokens m saying that v's k-th start waits for the end of u's (k - m)-th run. Every arc waits
// for its source operation's duration, so the graph is fully given by the operations, their
// durations and the arcs' tokens.
//
// In max-plus terms x_v(k) = max over arcs (u, v, m) of x_u(k - m) + d_u. The steady-state
// cycle time is the graph's maximum cycle ratio: the largest, over its circuits, of total
// duration over total tokens. The circuit that attains it is the bottleneck.
class EventGraph {
 public:
  struct Operation {
    std::string name;      // the activity, as the simulator traces it
    std::string resource;  // who performs it: an arm, a conveyor, a controller
    double duration = 0;   // seconds
    bool traced = true;    // whether the simulator records it in its trace
    std::string detail;    // which item or position, for people: "seedling 3, column 2"
  };
  struct Arc {
    std::size_t from = 0, to = 0;
    int tokens = 0;
  };
  struct Cycle {
    double cycle_time = 0;                // seconds per cycle of the graph
    std::vector<std::size_t> operations;  // the critical circuit, in order
    double duration = 0;                  // its total duration
    int tokens = 0;                       // its total tokens
  };
  // How the earliest firing settles: from cycle `transient` on, every start repeats after
  // `cyclicity` cycles, shifted by cyclicity x cycle time.
  struct Regime {
    std::size_t transient = 0;
    std::size_t cyclicity = 1;
  };

  std::size_t add(Operation op);
  void arc(std::size_t from, std::size_t to, int tokens = 0);

  const std::vector<Operation>& operations() const { return ops_; }
  const std::vector<Arc>& arcs() const { return arcs_; }

  // The maximum cycle ratio by Howard's policy iteration (Boost.Graph), with the circuit that
  // attains it. Throws SchedulingError for a circuit without tokens (a deadlock) or a graph
  // without circuits.
  Cycle critical_cycle() const;

  // Start times of every operation in cycles 0 .. cycles-1 when everything is free at time 0
  // and each operation starts as soon as its inputs allow: [cycle][operation]. Summed in
  // whole nanoseconds, as the simulator does, so that long runs stay exact.
  std::vector<std::vector<engine::Time>> earliest_starts(std::size_t cycles) const;

  // Where the earliest firing becomes periodic, looking at `cycles` cycles (to 1e-9 s).
  Regime regime(double cycle_time, std::size_t cycles) const {
    return regime_of(earliest_starts(cycles), cycle_time);
  }
  // The same, of a firing already computed.
  static Regime regime_of(const std::vector<std::vector<engine::Time>>& firing, double cycle_time);

  // The earliest periodic schedule at `cycle_time`: offsets t_v >= 0, the smallest of them 0,
  // with t_v >= t_u + d_u - cycle_time x m for every arc.
  std::vector<double> periodic_offsets(double cycle_time) const;

 private:
  // Operations in an order that respects every arc without tokens.
  std::vector<std::size_t> order_within_cycle() const;

  std::vector<Operation> ops_;
  std::vector<Arc> arcs_;
};

}  // namespace cropline::scheduling
