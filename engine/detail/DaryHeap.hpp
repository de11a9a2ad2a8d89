#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string_view>

#include "engine/detail/Assert.hpp"
#include "engine/detail/EventEntry.hpp"

namespace cropline::engine::detail {

// The least of four entries h[first .. first + 3], ordered by (time, order), without a
// branch: two independent pairs, then their winners. Times within a heap's level are in close
// to random order, so a branch on them is mispredicted about half the time; here each
// (time, order) is one 128-bit number, compared by a subtraction with borrow and chosen by
// conditional moves, and the four loads are independent. Shared with the benchmarks' bare
// loop (bench/BenchModels.cpp), so that the limit they measure against sorts as the kernel
// does.
template <class Entry>
[[gnu::always_inline]] inline std::size_t least_of_four(const Entry* h, std::size_t first) {
  const Entry* c = h + first;
  __extension__ using Key = unsigned __int128;
  // (time, order) as one unsigned number: the sign bit flipped so that signed times order.
  const auto key = [](const Entry& e) {
    return (Key(std::uint64_t(e.time) ^ (std::uint64_t(1) << 63)) << 64) | e.order;
  };
  const Key k0 = key(c[0]), k1 = key(c[1]), k2 = key(c[2]), k3 = key(c[3]);
  const bool b01 = k1 < k0, b23 = k3 < k2;
  const Key k01 = b01 ? k1 : k0, k23 = b23 ? k3 : k2;
  const std::size_t i01 = b01, i23 = 2 + std::size_t(b23);
  // By a mask: as a conditional expression, GCC 12 branches on this last comparison.
  const std::size_t later = std::size_t(0) - std::size_t(k23 < k01);
  return first + (i01 ^ ((i01 ^ i23) & later));
}

// The least of h[first, end), by the textbook scan, whose branches follow the data: for a
// node with fewer than four children, and for other arities.
template <class Entry>
std::size_t least_by_scan(const Entry* h, std::size_t first, std::size_t end) {
  std::size_t best = first;
  for (std::size_t c = first + 1; c < end; ++c) {
    if (h[c] < h[best]) best = c;
  }
  return best;
}

// The pending-event set: an implicit D-ary min-heap in one contiguous vector of 16-byte
// entries, ordered by (time, order) and nothing else, so that the order in which events run
// never depends on the heap's layout. Cancellation is lazy (the simulation recognises stale
// entries when they surface), so there is no remove.
//
// push and pop are O(log_D n); memory is one entry per pending event plus the buffer's slack
// (it doubles when full and never shrinks, so a steady state allocates nothing).
// D = 4 keeps a node's children in one or two cache lines and halves the depth of a
// binary heap; sifting moves a hole instead of swapping, one store per level, and a full set
// of children gives up its least by least_of_four. The simulation holds the heap by value,
// not behind a virtual interface, so that push and pop inline into the event loop;
// tests/engine/EventListTest.cpp checks every arity against a sorted vector.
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
      std::size_t best;
      if constexpr (D == 4) {
        best = first + 4 <= n ? least_of_four(h, first) : least_by_scan(h, first, n);
      } else {
        best = least_by_scan(h, first, first + D < n ? first + D : n);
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
