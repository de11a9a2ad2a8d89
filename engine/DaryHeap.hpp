#pragma once

#include <cstddef>
#include <string_view>
#include <vector>

#include "engine/EventList.hpp"

namespace cropline::engine {

// Implicit D-ary min-heap in one contiguous vector of 24-byte entries.
// push and pop are O(log_D n); memory is one entry per pending event plus the vector's slack.
// D = 4 keeps a node's children in about one and a half cache lines and halves the depth of a
// binary heap; sifting moves a hole instead of swapping, one store per level.
template <std::size_t D>
class DaryHeap final : public EventList {
  static_assert(D >= 2);

 public:
  DaryHeap() = default;
  explicit DaryHeap(std::size_t reserve) { heap_.reserve(reserve); }

  void push(const EventEntry& entry) override {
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

  EventEntry pop() override {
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
    return result;
  }

  const EventEntry& top() const override { return heap_.front(); }
  bool empty() const override { return heap_.empty(); }
  std::size_t size() const override { return heap_.size(); }
  std::string_view name() const override { return kName; }
  std::size_t capacity() const { return heap_.capacity(); }

 private:
  static constexpr std::string_view kName = D == 2   ? "binary heap"
                                            : D == 4 ? "4-ary heap"
                                                     : "d-ary heap";
  std::vector<EventEntry> heap_;
};

}  // namespace cropline::engine
