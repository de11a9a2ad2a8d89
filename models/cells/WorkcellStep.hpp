#pragma once

#include <cstdint>
#include <vector>

#include "engine/Time.hpp"

namespace cropline::models {

// One resource's run of one instance of a workcell's plan, with everything its loop reads, so
// that the resources' loops walk these instead of the plan, the spec and the waits' tables.
// Nothing in a step is the cell's own: it names the operation and the waits by their index in
// the cell's tables, so that cells whose steps are the same share one copy of them
// (WorkcellStepTables). A farm's identical cells then read one table that stays in the cache,
// not one each that the others push out of it.
struct alignas(64) WorkcellStep {
  engine::Time fixed;  // the duration, when it is a constant
  // The operation's failure policy (WorkcellSpec::Operation), read at every decision: here,
  // not in the cell's spec, whose operations (in an unrolled plan as many as its steps) are
  // nearly five times larger.
  engine::Time retry_time;
  engine::Time clearing_time;  // when `clears`
  std::uint32_t operation;     // in the spec's operations, and their streams and names
  std::uint32_t cycle;         // of the cell within the plan cycle
  std::uint32_t items;         // taken, decided or delivered at once
  // Into the cell's waits as steps read them: those it takes, [waits_begin, waits_end), then
  // those it raises, [waits_end, raises_end).
  std::uint32_t waits_begin, waits_end, raises_end;
  std::uint32_t retries;  // more rounds for the failed items
  bool shift;             // a shift between repetitions: it moves the resource and handles no item
  // What the operation does besides taking its time.
  bool takes, outcome, delivers;
  bool constant;  // whether its duration is `fixed`
  bool clears;    // whether it stops for `clearing_time` when an item has failed

  friend bool operator==(const WorkcellStep&, const WorkcellStep&) = default;
};

// A cell's steps: each resource's, in its order.
using WorkcellSteps = std::vector<std::vector<WorkcellStep>>;

// A cache line each: a resource reads its next step's every field at once.
static_assert(sizeof(WorkcellStep) == 64);

}  // namespace cropline::models
