#pragma once

#include <cstddef>
#include <cstdint>

#include "engine/detail/Assert.hpp"

namespace cropline::engine::detail {

// Where everything an event can run lives: coroutine frames, callback slots and event states.
// They come from one range of address space, reserved once per process, in blocks of whole
// 64-byte granules, so that a pending event names its target by a 28-bit granule index rather
// than a 64-bit pointer and the event list moves 16-byte entries (EventEntry). Blocks are
// recycled by size class on each thread (multiples of 64 bytes up to 2 KiB, then powers of
// two), so a model that starts a short process per part pays for no general-purpose
// allocation; the lists of a thread that ends pass to the next thread that runs short.
//
// The reservation is of address space only, made writable a megabyte at a time as blocks are
// carved, so it commits no memory under any overcommit policy. It is 16 GiB where the system
// allows (less under a limit on address space, down to 256 MiB), and running out of it throws
// std::bad_alloc. Under AddressSanitizer a freed block is poisoned and reused only after 256
// more of its class have been freed, so a use after free is still caught, and with the
// kernel's debug checks on a block not returned by the end of the process is reported as a
// leak (the leak checker does not see inside the arena).
class Arena {
 public:
  static constexpr std::size_t kGranule = 64;
  static constexpr unsigned kIndexBits = 28;

  static void* allocate(std::size_t bytes);
  static void deallocate(void* block, std::size_t bytes) noexcept;

  // The granule index of a block from allocate (or of an address inside one, rounded down).
  static std::uint32_t index_of(const void* p) {
    const auto offset = static_cast<std::size_t>(static_cast<const std::byte*>(p) - base_);
    CROPLINE_ASSERT(static_cast<const std::byte*>(p) >= base_ && offset < reserved_,
                    "an event target outside the arena");
    return static_cast<std::uint32_t>(offset / kGranule);
  }
  // Bytes taken from the reservation so far, across all threads; blocks are recycled, never
  // given back, so this is the arena's high-water mark.
  static std::size_t carved_bytes();

  // The address of granule `index`. Valid once anything has been allocated.
  static std::byte* at(std::uint32_t index) { return base_ + std::size_t(index) * kGranule; }

 private:
  friend struct ArenaReservation;
  static inline std::byte* base_ = nullptr;
  static inline std::size_t reserved_ = 0;
};

}  // namespace cropline::engine::detail
