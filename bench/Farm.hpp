#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

namespace cropline::bench {

// A generated farm for the scale benchmark: `cells` crop cells (kale harvesters with two
// grabbing mechanisms, broccoli pickers and seedling transplanters in turn), each fed by its
// own saturated source; every two cells unload into a shared buffer of 8 places before a
// packing station (exponential, mean 1 s, with exponential breakdowns and repairs), and every
// station delivers to one dispatch sink. The run stops after `items` items have left.
// Returned as scenario text, so that the benchmark times what `cropline run` would run.
class Farm {
 public:
  static constexpr std::size_t kCells = 100;
  static std::string scenario(std::size_t cells, std::uint64_t items);
};

}  // namespace cropline::bench
