#pragma once

#include <cstddef>
#include <vector>

#include "models/line/LineSpec.hpp"
#include "scheduling/CellSchedule.hpp"

namespace cropline::scheduling {

// The timed event graph of a whole deterministic line: a chain from a source to a sink of
// stations, buffers, belt conveyors and workcells (or the papers' cells, by their presets'
// descriptions), with the semantics the simulator gives them:
// - every hand-over of an item from one component to the next is one vertex: it fires when
//   the giver offers the item and the taker is ready for it (a capacity-0 hand-over);
// - a source offers its next item an interarrival time after its last was taken;
// - a station of N servers processes item n once it has it, and takes item n + N once it has
//   handed item n on (blocking after service);
// - a buffer of capacity B takes item n once item n - B has left it: B tokens on the
//   backward arc;
// - a belt takes an item a pitch after the last, and one of its C places is free once item
//   n - C has left its end; an item rides length / speed; an accumulating belt lets its items
//   off a pitch apart; a non-accumulating one must never stop (checked on the firing);
// - a workcell's plan, unrolled to the line's period, takes and delivers at its ports.
// A cycle of the graph is the period of L items after which every component's pattern
// repeats: the least common multiple of the cells' items per plan cycle and the stations'
// servers.
class WholeLine {
 public:
  static constexpr std::size_t kMaxItems = 1000;       // items in one period of the line
  static constexpr std::size_t kMaxVertices = 20'000;  // operations of the line's graph

  // `chain`: the line's component indices from its source to its sink, in flow order. Throws
  // SchedulingError, naming the component, for what has no fixed cycle: a random duration, a
  // source with a schedule or a limit, shifts or operators, an indexing conveyor, a
  // non-accumulating belt that would stop, a cell whose resources take or hand on items out of
  // turn, a period or a graph too large.
  static CellSchedule build(const models::LineSpec& line, const std::vector<std::size_t>& chain);
};

}  // namespace cropline::scheduling
