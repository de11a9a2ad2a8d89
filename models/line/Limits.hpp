#pragma once

#include <cstddef>
#include <cstdint>

namespace cropline::models {

// The sizes and counts a scenario may ask for, checked where each is read (docs/limits.md
// lists them with what happens past each). They keep a typing slip (servers = 1e12) from
// exhausting the machine instead of being refused with its location.
struct Limits {
  static constexpr std::int64_t kComponents = 1000;       // components in a line
  static constexpr std::int64_t kServers = 1000;          // servers of a station
  static constexpr std::int64_t kGrippers = 64;           // grippers of a head
  static constexpr std::int64_t kArms = 16;               // arms of a kale harvester
  static constexpr std::int64_t kRoutePriority = 1000;    // |priority| of a routed transfer
  static constexpr std::int64_t kRetries = 100;           // retries of a failed grasp
  static constexpr std::size_t kConveyorItems = 100'000;  // items a conveyor holds
  static constexpr std::int64_t kBufferCapacity = 10'000'000;
  static constexpr std::int64_t kDestinationsPerRow = 1000;
  // Units an item holds (a source's `units`) and items a station packs into one (`pack`).
  static constexpr std::int64_t kUnits = 100'000;
  static constexpr std::int64_t kReplications = 100'000;
  // Posterior draws of a nested uncertainty design (outer_draws x replications is a
  // scenario's runs, within kReplications).
  static constexpr std::int64_t kOuterDraws = 10'000;
  static constexpr std::int64_t kItems = 1'000'000'000;  // [run] items
  // Items in the line before a run stops as a flood (the kernel's own limits on pending events
  // and on events at one instant are engine::Simulation::kMaxPending and kMaxAtOneInstant).
  static constexpr std::uint64_t kWorkInProcess = 1'000'000;
  // Runs' results held at once until they are summarised (`run`, `compare`), counted as
  // components x runs: a result takes about 140 bytes a component (measured on a line of 999),
  // so this is about 3 GB, where 1000 components at the replication limit would be 14 GB.
  static constexpr std::uint64_t kComponentRunsHeld = 20'000'000;
};

}  // namespace cropline::models
