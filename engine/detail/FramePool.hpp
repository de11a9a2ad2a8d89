#pragma once

#include <cstddef>

namespace cropline::engine::detail {

// Recycles coroutine frames by size class (multiples of 64 bytes up to 2 KiB) on each thread,
// so that a model which starts a short process per part (a customer, a kale) does not pay for
// a general-purpose allocation each time. Larger frames go to operator new. Under
// AddressSanitizer the pool is bypassed, so that use-after-free of a frame is still caught.
class FramePool {
 public:
  static void* allocate(std::size_t bytes);
  static void deallocate(void* frame, std::size_t bytes) noexcept;
};

}  // namespace cropline::engine::detail
