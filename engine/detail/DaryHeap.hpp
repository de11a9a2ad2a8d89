#pragma once

#include <cstddef>
#include <string_view>
#include <vector>

#include "engine/detail/Assert.hpp"
#include "engine/detail/EventEntry.hpp"

namespace cropline::engine::detail {

// The pending-event set: an implicit D-ary min-heap in one contiguous vector of 24-byte
// entries, ordered by (time, order) and nothing else, so that the order in which events run
// never depends on the heap's layout. Cancellation is lazy (the simulation recognises stale
// entries when they surface), so there is no remove.
//
// push and pop are O(log_D n); memory is one entry per pending event plus the vector's slack.
// D = 4 keeps a node's children in about one and a half cache lines and halves the depth of a
// binary heap; sifting moves a hole instead of swapping, one store per level. The simulation
// holds the heap by value, not behind a virtual interface, so that push and pop inline into
// the event loop; tests/engine/EventListTest.cpp checks every arity against a sorted vector.
template <std::size_t D>
class DaryHeap {
  static_assert(D >= 2);

 public:
  DaryHeap() = default;
  explicit DaryHeap(std::size_t reserve) { heap_.reserve(reserve); }

  void push(const EventEntry& entry) {
    std::size_t hole = heap_.size();
    heap_.push_back(entry);
    while (hole > 0) {
      const std::size_t parent = (hole - 1) / D;
      if (!(entry < heap_[parent])) break;
      heap_[hole] = heap_[parent];
      hole = parent;
    }
    heap_[hole] = entry;
  }

  // Removes and returns the earliest entry. Precondition: !empty().
  EventEntry pop() {
    CROPLINE_ASSERT(!heap_.empty(), "pop from an empty event list");
    const EventEntry result = heap_.front();
    const EventEntry last = heap_.back();
    heap_.pop_back();
    const std::size_t n = heap_.size();
    if (n == 0) return result;
    std::size_t hole = 0;
    for (;;) {
      const std::size_t first = hole * D + 1;
      if (first >= n) break;
      const std::size_t end = first + D < n ? first + D : n;
      std::size_t best = first;
      for (std::size_t c = first + 1; c < end; ++c) {
        if (heap_[c] < heap_[best]) best = c;
      }
      if (!(heap_[best] < last)) break;
      heap_[hole] = heap_[best];
      hole = best;
    }
    heap_[hole] = last;
    CROPLINE_ASSERT(!(heap_.front() < result), "event list out of order");
    return result;
  }

  // The earliest entry. Precondition: !empty().
  const EventEntry& top() const { return heap_.front(); }
  bool empty() const { return heap_.empty(); }
  std::size_t size() const { return heap_.size(); }
  std::size_t capacity() const { return heap_.capacity(); }
  static constexpr std::string_view name() { return kName; }

 private:
  static constexpr std::string_view kName = D == 2   ? "binary heap"
                                            : D == 4 ? "4-ary heap"
                                                     : "d-ary heap";
  std::vector<EventEntry> heap_;
};

}  // namespace cropline::engine::detail
