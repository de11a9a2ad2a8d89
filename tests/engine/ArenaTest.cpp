#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "engine/detail/Arena.hpp"

namespace cropline::engine {
namespace {

using detail::Arena;

#if defined(__SANITIZE_ADDRESS__)
constexpr bool kReusesAtOnce = false;  // freed blocks wait in a quarantine first
#else
constexpr bool kReusesAtOnce = true;
#endif

// Every block starts on a granule, so that its index names it exactly, small or large.
TEST(Arena, BlocksStartOnAGranuleAndTheirIndexNamesThem) {
  for (const std::size_t bytes : {1, 64, 65, 200, 2048, 2049, 5000, 70000}) {
    void* block = Arena::allocate(bytes);
    EXPECT_EQ(reinterpret_cast<std::uintptr_t>(block) % Arena::kGranule, 0u) << bytes;
    EXPECT_EQ(Arena::at(Arena::index_of(block)), block) << bytes;
    // An address inside a block names the block's granule.
    EXPECT_EQ(Arena::index_of(static_cast<std::byte*>(block) + 63), Arena::index_of(block));
    Arena::deallocate(block, bytes);
  }
}

// Each check runs on a thread of its own, whose lists start empty whatever ran before.
TEST(Arena, AFreedBlockIsReusedForItsSizeClass) {
  if (!kReusesAtOnce) GTEST_SKIP() << "under AddressSanitizer freed blocks are quarantined";
  std::thread([] {
    void* a = Arena::allocate(300);  // the class of 257 .. 320 bytes
    Arena::deallocate(a, 300);
    const std::size_t carved = Arena::carved_bytes();
    void* b = Arena::allocate(310);
    EXPECT_EQ(b, a);
    EXPECT_EQ(Arena::carved_bytes(), carved);  // nothing new taken from the reservation
    Arena::deallocate(b, 310);
  }).join();
}

// What a thread freed is not lost when it ends: the next thread to run short takes it.
TEST(Arena, AnEndedThreadsBlocksPassToAnother) {
  if (!kReusesAtOnce) GTEST_SKIP() << "under AddressSanitizer freed blocks are quarantined";
  constexpr std::size_t kBytes = 1900;
  std::vector<void*> freed;
  std::thread([&] {
    for (int i = 0; i < 3; ++i) freed.push_back(Arena::allocate(kBytes));
    for (void* b : freed) Arena::deallocate(b, kBytes);
  }).join();
  std::thread([&] {
    const std::size_t carved = Arena::carved_bytes();
    std::vector<void*> got;
    for (int i = 0; i < 3; ++i) got.push_back(Arena::allocate(kBytes));
    EXPECT_EQ(Arena::carved_bytes(), carved);
    for (void* b : got) {
      EXPECT_NE(std::find(freed.begin(), freed.end(), b), freed.end());
      Arena::deallocate(b, kBytes);
    }
  }).join();
}

#if defined(__SANITIZE_ADDRESS__)
// A frame's memory touched after it was freed is caught as it would be from operator new.
TEST(ArenaDeathTest, UseAfterFreeIsCaught) {
  EXPECT_DEATH(
      {
        auto* block = static_cast<volatile char*>(Arena::allocate(128));
        Arena::deallocate(const_cast<char*>(block), 128);
        block[70] = 1;
      },
      "use-after-poison");
}
#endif

#if defined(CROPLINE_DEBUG_CHECKS)
// The leak checker cannot see inside the arena, so the arena reports its own leaks at exit.
TEST(ArenaDeathTest, ABlockNotReturnedByTheEndIsReported) {
  EXPECT_DEATH(
      {
        (void)Arena::allocate(64);
        std::exit(0);
      },
      "cropline: [0-9]+ arena blocks \\(frames, callbacks, events\\) leaked");
}
#endif

}  // namespace
}  // namespace cropline::engine
