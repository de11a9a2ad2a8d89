#pragma once

#include <array>
#include <cstdint>

#include "engine/Time.hpp"

namespace cropline::models {

// A work item moving through a line: a part, a kale plant, a seedling, or a container of them
// (a plug tray of 128 seedlings, a crate of 12 kale) that a station packs or unpacks.
struct Item {
  // The attributes an item can carry (grade, size class, ...: LineSpec::attributes).
  static constexpr std::size_t kAttributes = 3;

  std::uint64_t id = 0;
  engine::Time created;
  // The units it holds: 1 for one plant, N for a container of N.
  std::uint32_t units = 1;
  // Each attribute's value, as its index among the attribute's declared values.
  std::array<std::uint8_t, kAttributes> attributes{};
  // Whether it failed once and went on to be reworked (LineSpec::failed_to).
  std::uint8_t reworked = 0;
};

}  // namespace cropline::models
