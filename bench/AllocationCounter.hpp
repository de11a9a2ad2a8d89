#pragma once

#include <cstddef>

namespace cropline::bench {

// Live and peak bytes allocated through operator new in this program, for memory figures
// that do not depend on the allocator's own bookkeeping.
class AllocationCounter {
 public:
  static std::size_t live_bytes();
  static std::size_t peak_bytes();
  // Restarts the peak at the current live size.
  static void reset_peak();
};

}  // namespace cropline::bench
