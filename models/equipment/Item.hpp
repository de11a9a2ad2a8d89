#pragma once

#include <cstdint>

#include "engine/Time.hpp"

namespace cropline::models {

// A work item moving through a line: a part, a kale plant, a seedling.
struct Item {
  std::uint64_t id = 0;
  engine::Time created;
};

}  // namespace cropline::models
