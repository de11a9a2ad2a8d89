#pragma once

#include <array>
#include <cstddef>
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "models/cells/WorkcellSpec.hpp"

namespace cropline::models {

// Loops over patterns of places, the part of the workcell language that a description writes
// once for a whole tray or pipeline section: a loop names the pattern it goes over, the order
// it visits the points in, and the operations (written one after another) performed at each
// point. Expanding it writes those operations out once per point, "grasp 1" .. "grasp N", each
// move to the pattern timed to that point, as the papers' presets write their picking plans.
//
// Inside a loop:
// - a move to or from the pattern's name goes to the point of the iteration; "name+1" to the
//   next one (the last iteration's next is the first point of the next pass); another pattern
//   named in a loop's move advances one point an iteration in its own order of points;
// - `every = N` runs the operation in iterations N, 2N, ... of each pass (a tray index after
//   each row);
// - `after = ["op@k"]` on an operation of the same loop is k iterations back, and
//   `holds = ["op"]` holds the next iteration's op.
// From outside a loop, an operation in it is its last run of the pass (after = ["grasp"]
// waits for the last grasp) and one held is its first run of the next pass.
class WorkcellLoops {
 public:
  static constexpr std::size_t kMaxPoints = 1000;      // of a pattern
  static constexpr std::size_t kMaxExpanded = 20'000;  // operations once written out
  static constexpr const char* kOrders[] = {"row_major", "column_major", "serpentine"};

  struct Pattern {
    std::string name;
    std::size_t first_place = 0;  // its points are places first_place .. first_place + count - 1
    std::size_t rows = 1, columns = 1;
  };
  // One end of a move in a loop: a place, or a pattern's point of this iteration or the next.
  struct End {
    std::size_t index = 0;  // a place, or a pattern
    bool pattern = false;
    bool next = false;
  };
  struct Loop {
    std::size_t pattern = 0;
    std::vector<std::size_t> order;       // the pattern's points (from 0) in visiting order
    std::vector<std::size_t> operations;  // one after another, as written
  };
  // A loop operation's move whose ends are known only per iteration.
  struct Move {
    std::size_t operation = 0;
    std::array<End, 2> ends{};
  };
  // What expand() throws: the reason, the loop, and the operation where it is one's move.
  struct Error : std::invalid_argument {
    Error(std::size_t in_loop, std::optional<std::size_t> of_operation, const std::string& what)
        : std::invalid_argument(what), loop(in_loop), operation(of_operation) {}
    std::size_t loop;
    std::optional<std::size_t> operation;
  };
  // A move's duration for a resource between two places (throws std::invalid_argument with
  // the reason it cannot be made).
  using Mover = std::function<double(std::size_t resource, std::size_t from, std::size_t to)>;

  // A grid's points in a named order (row_major: row by row, each from its first column;
  // column_major; serpentine: rows alternately forwards and back), from 0.
  static std::vector<std::size_t> order_of(const std::string& order, std::size_t rows,
                                           std::size_t columns);

  std::vector<Pattern> patterns;
  std::vector<Loop> loops;
  std::vector<Move> moves;

  std::size_t count(std::size_t pattern) const {
    return patterns[pattern].rows * patterns[pattern].columns;
  }
  // The loop an operation is in.
  std::optional<std::size_t> loop_of(std::size_t operation) const;

  // `written` with every loop written out; `holds[i]` are the operations operation i holds.
  // Throws Error, naming the operation and iteration, for a move that cannot be made, a name
  // that the written-out operations would use twice, or too many operations.
  WorkcellSpec expand(const WorkcellSpec& written,
                      const std::vector<std::vector<std::size_t>>& holds, const Mover& mover) const;
};

}  // namespace cropline::models
