#include "engine/detail/Arena.hpp"

#include <algorithm>
#include <array>
#include <atomic>
#include <bit>
#include <mutex>
#include <new>
#include <utility>

#include <sys/mman.h>

#if defined(__SANITIZE_ADDRESS__)
#include <deque>

#include <sanitizer/asan_interface.h>
#endif

#if defined(CROPLINE_DEBUG_CHECKS)
#include <cstdio>
#include <cstdlib>
#endif

namespace cropline::engine::detail {

// Reserves the range on first use, from whichever thread allocates first. The range is
// reserved inaccessible, which commits no memory under any overcommit policy, and made
// writable a megabyte at a time as blocks are carved from it.
struct ArenaReservation {
  static constexpr std::size_t kCommitStep = std::size_t(1) << 20;

  std::mutex mutex;
  std::size_t used = 0;      // carved into blocks
  std::size_t writable = 0;  // made readable and writable

  ArenaReservation() {
    // 16 GiB is all that 28-bit indices of 64-byte granules reach.
    for (std::size_t bytes = (std::size_t(1) << Arena::kIndexBits) * Arena::kGranule;
         bytes >= (std::size_t(256) << 20); bytes /= 2) {
      void* p =
          ::mmap(nullptr, bytes, PROT_NONE, MAP_PRIVATE | MAP_ANONYMOUS | MAP_NORESERVE, -1, 0);
      if (p != MAP_FAILED) {
        Arena::base_ = static_cast<std::byte*>(p);
        Arena::reserved_ = bytes;
        return;
      }
    }
  }

  // A fresh block of `bytes` (a multiple of the granule) at the end of what is in use. Rare:
  // only when no freed block of the class is at hand.
  void* carve(std::size_t bytes) {
    const std::lock_guard lock(mutex);
    if (Arena::base_ == nullptr || bytes > Arena::reserved_ - used) throw std::bad_alloc();
    if (used + bytes > writable) {
      const std::size_t step = used + bytes - writable;
      const std::size_t grow = std::min((step + kCommitStep - 1) / kCommitStep * kCommitStep,
                                        Arena::reserved_ - writable);
      if (::mprotect(Arena::base_ + writable, grow, PROT_READ | PROT_WRITE) != 0) {
        throw std::bad_alloc();
      }
      writable += grow;
    }
    void* block = Arena::base_ + used;
    used += bytes;
    return block;
  }
};

namespace {

constexpr std::size_t kSmallClasses = 32;             // 64 bytes .. 2 KiB, by the granule
constexpr std::size_t kClasses = kSmallClasses + 24;  // then 4 KiB .. 32 GiB, by powers of two

std::size_t size_class(std::size_t bytes) {
  if (bytes <= kSmallClasses * Arena::kGranule) {
    return bytes == 0 ? 0 : (bytes + Arena::kGranule - 1) / Arena::kGranule - 1;
  }
  return kSmallClasses + (std::bit_width(bytes - 1) - 12);
}

std::size_t block_bytes(std::size_t cls) {
  return cls < kSmallClasses ? (cls + 1) * Arena::kGranule : std::size_t(1) << (cls - 20);
}

ArenaReservation& reservation() {
  static ArenaReservation instance;
  return instance;
}

#if defined(CROPLINE_DEBUG_CHECKS)
std::atomic<std::size_t> g_in_use{0};

// The leak check the sanitizer cannot do for the arena: registered at the first allocation, so
// it runs after every static object constructed later has been destroyed.
void report_leaks() {
  const std::size_t n = g_in_use.load();
  if (n != 0) {
    std::fprintf(stderr, "cropline: %zu arena blocks (frames, callbacks, events) leaked\n", n);
    std::abort();
  }
}
#endif

#if defined(__SANITIZE_ADDRESS__)
constexpr std::size_t kQuarantine = 256;

struct Lists {
  std::array<std::deque<void*>, kClasses> freed;
};
#else
struct FreeBlock {
  FreeBlock* next;
};

// The lists of threads that have ended, for threads that run short.
struct Orphans {
  std::mutex mutex;
  std::array<FreeBlock*, kClasses> heads{};
  std::atomic<bool> any{false};
};

Orphans& orphans() {
  static Orphans instance;
  return instance;
}

// Blocks freed on a thread are reused on that thread; when it ends they pass to the orphans.
struct Lists {
  std::array<FreeBlock*, kClasses> heads{};

  ~Lists() {
    Orphans& o = orphans();
    const std::lock_guard lock(o.mutex);
    for (std::size_t c = 0; c < kClasses; ++c) {
      while (FreeBlock* b = heads[c]) {
        heads[c] = b->next;
        b->next = o.heads[c];
        o.heads[c] = b;
        o.any.store(true, std::memory_order_relaxed);
      }
    }
  }

  // Takes the orphans' list of class `cls`, if there is one.
  bool adopt(std::size_t cls) {
    Orphans& o = orphans();
    if (!o.any.load(std::memory_order_relaxed)) return false;
    const std::lock_guard lock(o.mutex);
    heads[cls] = std::exchange(o.heads[cls], nullptr);
    return heads[cls] != nullptr;
  }
};
#endif

Lists& lists() {
  thread_local Lists instance;
  return instance;
}

}  // namespace

void* Arena::allocate(std::size_t bytes) {
  const std::size_t cls = size_class(bytes);
  if (cls >= kClasses) throw std::bad_alloc();
#if defined(CROPLINE_DEBUG_CHECKS)
  static const bool registered = std::atexit(report_leaks) == 0;
  (void)registered;
  ++g_in_use;
#endif
#if defined(__SANITIZE_ADDRESS__)
  std::deque<void*>& freed = lists().freed[cls];
  if (freed.size() > kQuarantine) {
    void* block = freed.front();
    freed.pop_front();
    ASAN_UNPOISON_MEMORY_REGION(block, block_bytes(cls));
    return block;
  }
  return reservation().carve(block_bytes(cls));
#else
  Lists& l = lists();
  FreeBlock*& head = l.heads[cls];
  if (head != nullptr || l.adopt(cls)) {
    FreeBlock* block = head;
    head = block->next;
    return block;
  }
  return reservation().carve(block_bytes(cls));
#endif
}

std::size_t Arena::carved_bytes() {
  ArenaReservation& r = reservation();
  const std::lock_guard lock(r.mutex);
  return r.used;
}

void Arena::deallocate(void* block, std::size_t bytes) noexcept {
  const std::size_t cls = size_class(bytes);
#if defined(CROPLINE_DEBUG_CHECKS)
  --g_in_use;
#endif
#if defined(__SANITIZE_ADDRESS__)
  ASAN_POISON_MEMORY_REGION(block, block_bytes(cls));
  // A thread's quarantine is freed memory too: a block it cannot hold is simply not reused.
  try {
    lists().freed[cls].push_back(block);
  } catch (...) {
  }
#else
  FreeBlock*& head = lists().heads[cls];
  head = ::new (block) FreeBlock{head};
#endif
}

}  // namespace cropline::engine::detail
