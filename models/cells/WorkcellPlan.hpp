#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "engine/Time.hpp"
#include "models/cells/WorkcellSpec.hpp"

namespace cropline::models {

// A workcell's cycle unrolled over the least number of the cell's cycles after which every
// operation's pattern repeats (the lcm of their `every`): each run of an operation in it is
// an instance, and the waits between instances are arcs with the number of plan cycles they
// reach back (tokens). Each resource performs its instances in order, the last followed by the
// first of the next plan cycle. The simulation and the event graph are both built from this
// one plan, so that a deterministic run follows the graph's earliest firing exactly.
class WorkcellPlan {
 public:
  static constexpr std::uint32_t kMaxCycles = 1000;      // the lcm of the operations' every
  static constexpr std::size_t kMaxInstances = 100'000;  // operation runs in a plan cycle

  struct Instance {
    std::size_t operation;
    std::uint32_t cycle;           // of the cell, within the plan cycle
    std::uint32_t repetition = 0;  // of an operation performed several times in a row
    bool shift = false;            // the shift after that repetition, not the operation
  };
  struct Arc {
    std::size_t from, to;  // instances
    int tokens;            // plan cycles back
    engine::Time lag{};    // the least time from the end of `from` to the start of `to`
    std::string lag_by{};  // who keeps it
  };

  // Throws std::invalid_argument with the reason for a description that cannot run: a
  // pattern longer than kMaxCycles, a resource without operations, takes and deliveries that
  // do not balance, or waits in a circle (the circle named).
  explicit WorkcellPlan(const WorkcellSpec& spec);

  std::uint32_t cycles() const { return cycles_; }
  // Whether an instance begins or ends its operation's run (its first or last repetition).
  bool begins_run(std::size_t instance) const {
    return instances_[instance].repetition == 0 && !instances_[instance].shift;
  }
  bool ends_run(const WorkcellSpec& spec, std::size_t instance) const {
    const Instance& in = instances_[instance];
    return !in.shift && in.repetition + 1 == spec.operations[in.operation].repeat;
  }
  const std::vector<Instance>& instances() const { return instances_; }
  // Per resource, its instances in the order it performs them.
  const std::vector<std::vector<std::size_t>>& sequence() const { return sequence_; }
  // The waits the description names (the resources' own sequences are not among them).
  const std::vector<Arc>& waits() const { return waits_; }
  // Every precedence: the waits and each resource's sequence (last to first with one token).
  std::vector<Arc> arcs() const;
  // For each wait, the counter that may stand for it in a simulation, numbered from 0: waits
  // between the same two resources, with the same tokens and lag, that the one raises in the
  // order the other takes them share one. A counter of n such waits starts with n times their
  // tokens, and its k-th take then meets the same raise as the wait it stands for would, so
  // a run is the same event for event. An unrolled pattern's waits (one per cell of a tray)
  // become a few counters that stay in the cache.
  std::vector<std::size_t> counters() const;
  // An instance for people: "grasp", "grasp shift (slot 2, cycle 3)".
  std::string describe(const WorkcellSpec& spec, std::size_t instance) const;
  // Items delivered in a plan cycle.
  std::size_t items() const { return items_; }

  static bool runs(const WorkcellSpec::Operation& op, std::uint32_t cycle) {
    return (cycle + 1) % op.every == 0;
  }

 private:
  void add_zones(const WorkcellSpec& spec);
  void check_circles(const WorkcellSpec& spec) const;

  std::uint32_t cycles_ = 1;
  std::vector<Instance> instances_;
  std::vector<std::vector<std::size_t>> sequence_;
  std::vector<Arc> waits_;
  std::size_t items_ = 0;
};

}  // namespace cropline::models
