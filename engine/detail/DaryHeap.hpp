#pragma once

#include <algorithm>
#include <cstddef>
#include <memory>
#include <string_view>

#include "engine/detail/Assert.hpp"
#include "engine/detail/EventEntry.hpp"

namespace cropline::engine::detail {

// The pending-event set: an implicit D-ary min-heap in one contiguous vector of 24-byte
// entries, ordered by (time, order) and nothing else, so that the order in which events run
// never depends on the heap's layout. Cancellation is lazy (the simulation recognises stale
// entries when they surface), so there is no remove.
//
// push and pop are O(log_D n); memory is one entry per pending event plus the buffer's slack
// (it doubles when full and never shrinks, so a steady state allocates nothing).
// D = 4 keeps a node's children in about one and a half cache lines and halves the depth of a
// binary heap; sifting moves a hole instead of swapping, one store per level. The simulation
// holds the heap by value, not behind a virtual interface, so that push and pop inline into
// the event loop; tests/engine/EventListTest.cpp checks every arity against a sorted vector.
template <std::size_t D>
class DaryHeap {
  static_assert(D >= 2);

 public:
  DaryHeap() = default;
  explicit DaryHeap(std::size_t reserve) { grow(reserve); }
  DaryHeap(const DaryHeap&) = delete;
  DaryHeap& operator=(const DaryHeap&) = delete;

  void push(const EventEntry& entry) {
    if (size_ == capacity_) [[unlikely]]
      grow(std::max(capacity_ + 1, std::min(capacity_ ? 2 * capacity_ : 64, growth_limit_)));
    std::size_t hole = size_++;
    EventEntry* h = heap_.get();
    while (hole > 0) {
      const std::size_t parent = (hole - 1) / D;
      if (!(entry < h[parent])) break;
      h[hole] = h[parent];
      hole = parent;
    }
    h[hole] = entry;
  }

  // Removes and returns the earliest entry. Precondition: !empty().
  EventEntry pop() {
    CROPLINE_ASSERT(size_ > 0, "pop from an empty event list");
    EventEntry* h = heap_.get();
    const EventEntry result = h[0];
    const std::size_t n = --size_;
    if (n == 0) return result;
    const EventEntry last = h[n];
    std::size_t hole = 0;
    for (;;) {
      const std::size_t first = hole * D + 1;
      if (first >= n) break;
      const std::size_t end = first + D < n ? first + D : n;
      std::size_t best = first;
      for (std::size_t c = first + 1; c < end; ++c) {
        if (h[c] < h[best]) best = c;
      }
      if (!(h[best] < last)) break;
      h[hole] = h[best];
      hole = best;
    }
    h[hole] = last;
    CROPLINE_ASSERT(!(h[0] < result), "event list out of order");
    return result;
  }

  // The earliest entry. Precondition: !empty().
  const EventEntry& top() const { return heap_[0]; }
  bool empty() const { return size_ == 0; }
  std::size_t size() const { return size_; }
  std::size_t capacity() const { return capacity_; }
  // Whether the next push makes the heap grow.
  bool at_capacity() const { return size_ == capacity_; }
  // Growth stops at `limit` entries (one at a time past it), so that the owner's check at
  // capacity sees the limit itself.
  void limit_growth(std::size_t limit) { growth_limit_ = limit; }
  static constexpr std::string_view name() { return kName; }

 private:
  static constexpr std::string_view kName = D == 2   ? "binary heap"
                                            : D == 4 ? "4-ary heap"
                                                     : "d-ary heap";
  // The entries in a buffer of the heap's own: its size and capacity are plain counters, so
  // that a push or a pop does no vector bookkeeping.
  void grow(std::size_t capacity) {
    auto bigger = std::make_unique_for_overwrite<EventEntry[]>(capacity);
    std::copy(heap_.get(), heap_.get() + size_, bigger.get());
    heap_ = std::move(bigger);
    capacity_ = capacity;
  }

  std::unique_ptr<EventEntry[]> heap_;
  std::size_t size_ = 0;
  std::size_t capacity_ = 0;
  std::size_t growth_limit_ = static_cast<std::size_t>(-1);
};

}  // namespace cropline::engine::detail
