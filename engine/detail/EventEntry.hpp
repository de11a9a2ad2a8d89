#pragma once

#include <cstdint>

namespace cropline::engine::detail {

// One pending event: 16 bytes, trivially copyable, so that the event list moves plain words
// (a third word for the target cost the heap's sifts a tenth of their time). `order` packs,
// from its high bits:
// - the priority, 8 bits, biased so that lower priorities sort first;
// - the insertion sequence, 26 bits (Simulation renumbers the pending entries when it runs
//   out, keeping their order);
// - what the event runs: a 2-bit kind and the target's 28-bit index in the Arena.
// Comparing (time, order) is comparing (time, priority, sequence): no two pending entries
// share a sequence, so the target never decides.
struct EventEntry {
  static constexpr unsigned kIndexBits = 28;
  static constexpr unsigned kKindBits = 2;
  static constexpr unsigned kTargetBits = kIndexBits + kKindBits;
  static constexpr unsigned kSequenceBits = 26;
  static_assert(8 + kSequenceBits + kTargetBits == 64, "priority, sequence, target: one word");
  static constexpr std::uint64_t kSequenceMask = ((std::uint64_t(1) << kSequenceBits) - 1)
                                                 << kTargetBits;
  static constexpr std::uint64_t kTargetMask = (std::uint64_t(1) << kTargetBits) - 1;
  static constexpr unsigned kPriorityShift = kSequenceBits + kTargetBits;

  // A priority (-128 to 127) as the order's top eight bits hold it.
  static constexpr std::uint64_t priority_bits(int prio) {
    return static_cast<std::uint64_t>(prio + 128);
  }

  std::int64_t time;
  std::uint64_t order;

  // The kind and arena index of what the event runs, together and apart.
  std::uint32_t target() const { return static_cast<std::uint32_t>(order & kTargetMask); }
  std::uint32_t kind() const { return target() >> kIndexBits; }
  std::uint32_t index() const { return target() & ((std::uint32_t(1) << kIndexBits) - 1); }
  std::uint64_t priority() const { return order >> kPriorityShift; }  // as priority_bits

  friend constexpr bool operator<(const EventEntry& a, const EventEntry& b) {
    return a.time < b.time || (a.time == b.time && a.order < b.order);
  }
};

static_assert(sizeof(EventEntry) == 16);

}  // namespace cropline::engine::detail
