#pragma once

#include <algorithm>
#include <cstddef>
#include <memory>
#include <vector>

#include "engine/detail/Arena.hpp"
#include "engine/detail/Assert.hpp"
#include "engine/detail/DaryHeap.hpp"
#include "engine/detail/EventEntry.hpp"

namespace cropline::engine::detail {

// The pending events: a 4-ary heap for the future, and beside it a first-in, first-out queue
// for entries due at the current instant. On the reference lines three events in four are
// due now (a store's put waking its getter, a grant, a process starting), and those need no
// heap: entries pushed at the clock's time in non-decreasing order are already sorted, so the
// queue takes them and the next event is the lesser of the queue's front and the heap's top.
// The order in which events run is exactly that of the heap alone (tests/engine/
// EventListTest.cpp checks it against a sorted vector); an entry that would break the queue's
// order (a more urgent priority than its last) goes to the heap.
//
// Every entry in the queue is due at one instant, the clock's: the queue drains before the
// clock can advance, because its front is less than anything later.
class EventList {
 public:
  EventList() = default;
  EventList(const EventList&) = delete;
  EventList& operator=(const EventList&) = delete;

  // Adds `entry` (due at or after `now`). Returns false, adding nothing, when the list would
  // have to grow while it holds `limit_growth`'s limit or more.
  bool push(const EventEntry& entry, std::int64_t now) {
    if (entry.time == now && (count_ == 0 || back_order_ < entry.order)) {
      if (count_ == capacity_) [[unlikely]] {
        if (size() >= limit_) return false;
        grow();
      }
      std::size_t tail = head_ + count_;
      if (tail >= capacity_) tail -= capacity_;
      ring_[tail] = entry;
      back_order_ = entry.order;
      ++count_;
      return true;
    }
    if (later_.at_capacity() && size() >= limit_) [[unlikely]]
      return false;
    later_.push(entry);
    return true;
  }

  // The earliest entry. Precondition: !empty().
  const EventEntry& top() const { return from_ring() ? ring_[head_] : later_.top(); }

  // Whether an entry at `at`, later than the clock, with priority `prio` and a sequence after
  // every pending one, would be the earliest.
  bool all_after(std::int64_t at, int prio) const {
    if (count_ != 0) return false;  // due now, so before `at`
    if (later_.empty()) return true;
    const EventEntry& t = later_.top();
    return at < t.time || (at == t.time && EventEntry::priority_bits(prio) < t.priority());
  }

  // Removes and returns the earliest entry. Precondition: !empty().
  EventEntry pop() {
    if (!from_ring()) return later_.pop();
    const EventEntry e = ring_[head_];
    if (++head_ == capacity_) head_ = 0;
    --count_;
    return e;
  }

  // With more than `above` entries in the heap, fetches what its earliest entry runs into the
  // cache (a hint).
  void prefetch_next(std::size_t above) const {
    if (later_.size() > above) __builtin_prefetch(Arena::at(later_.top().index()));
  }

  // Hands every entry, in the order they would run, to `relabel`, which may rewrite their
  // orders as long as it keeps that order, and takes them back. O(n log n).
  template <class Relabel>
  void renumber(Relabel&& relabel) {
    std::vector<EventEntry> all;
    all.reserve(size());
    while (!empty()) all.push_back(pop());
    relabel(all);
    // In order, each push stops at once: an entry is never less than its parent.
    for (const EventEntry& e : all) later_.push(e);
  }
  bool empty() const { return count_ == 0 && later_.empty(); }
  std::size_t size() const { return count_ + later_.size(); }
  // Growth of either part stops at `limit` entries, so that push sees the limit itself.
  void limit_growth(std::size_t limit) {
    limit_ = limit;
    later_.limit_growth(limit);
  }

 private:
  bool from_ring() const {
    CROPLINE_ASSERT(!empty(), "top of an empty event list");
    return count_ > 0 && (later_.empty() || ring_[head_] < later_.top());
  }

  void grow() {
    const std::size_t capacity =
        std::max(capacity_ + 1, std::min(capacity_ ? 2 * capacity_ : 64, limit_));
    auto bigger = std::make_unique_for_overwrite<EventEntry[]>(capacity);
    for (std::size_t i = 0, j = head_; i < count_; ++i) {
      bigger[i] = ring_[j];
      if (++j == capacity_) j = 0;
    }
    ring_ = std::move(bigger);
    capacity_ = capacity;
    head_ = 0;
  }

  DaryHeap<4> later_;
  std::unique_ptr<EventEntry[]> ring_;
  std::size_t capacity_ = 0, head_ = 0, count_ = 0;
  std::uint64_t back_order_ = 0;
  std::size_t limit_ = static_cast<std::size_t>(-1);
};

}  // namespace cropline::engine::detail
