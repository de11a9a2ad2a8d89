#pragma once

#include <cstdint>

namespace cropline::engine::detail {

// One pending event: 24 bytes, trivially copyable, so that the event list moves plain words.
// `order` packs the priority (high 8 bits, biased so that lower priorities sort first) above
// a 56-bit insertion sequence: comparing (time, order) is comparing (time, priority, sequence).
// `target` is a tagged pointer the simulation decodes (a process, a callback, an event).
struct EventEntry {
  std::int64_t time;
  std::uint64_t order;
  std::uintptr_t target;

  friend constexpr bool operator<(const EventEntry& a, const EventEntry& b) {
    return a.time < b.time || (a.time == b.time && a.order < b.order);
  }
};

static_assert(sizeof(EventEntry) == 24);

}  // namespace cropline::engine::detail
