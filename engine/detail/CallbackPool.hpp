#pragma once

#include <cstddef>
#include <memory>
#include <new>
#include <type_traits>
#include <utility>
#include <vector>

#include "engine/detail/Arena.hpp"

namespace cropline::engine::detail {

// Storage for raw callbacks scheduled with Simulation::schedule. Slots are 64 bytes, handed out
// from chunks in the arena (so that an event can name its slot by index) that never move, and
// recycled through a free list, so scheduling a callback that fits the inline buffer allocates
// nothing once the pool has warmed up.
class CallbackPool {
 public:
  static constexpr std::size_t kInlineBytes = 48;

  struct Slot {
    void (*invoke)(Slot&) = nullptr;
    void (*destroy)(Slot&) = nullptr;
    union {
      Slot* next_free;
      alignas(16) std::byte storage[kInlineBytes];
    };
    Slot() : next_free(nullptr) {}
  };
  static_assert(sizeof(Slot) == 64);
  static_assert(sizeof(Slot) == Arena::kGranule, "an event names its slot by granule index");

  CallbackPool() = default;
  ~CallbackPool() {
    for (Slot* chunk : chunks_) Arena::deallocate(chunk, kChunkBytes);
  }
  CallbackPool(const CallbackPool&) = delete;
  CallbackPool& operator=(const CallbackPool&) = delete;

  template <class F>
  Slot* make(F&& fn) {
    using Fn = std::decay_t<F>;
    Slot* slot = take();
    if constexpr (sizeof(Fn) <= kInlineBytes && alignof(Fn) <= 16 &&
                  std::is_nothrow_move_constructible_v<Fn>) {
      ::new (static_cast<void*>(slot->storage)) Fn(std::forward<F>(fn));
      slot->invoke = [](Slot& s) { (*std::launder(reinterpret_cast<Fn*>(s.storage)))(); };
      // Nothing to call for a callable with nothing to destroy (most are a few pointers).
      if constexpr (std::is_trivially_destructible_v<Fn>) {
        slot->destroy = nullptr;
      } else {
        slot->destroy = [](Slot& s) { std::launder(reinterpret_cast<Fn*>(s.storage))->~Fn(); };
      }
    } else {
      Fn* heap = new Fn(std::forward<F>(fn));
      ::new (static_cast<void*>(slot->storage)) Fn*(heap);
      slot->invoke = [](Slot& s) { (**std::launder(reinterpret_cast<Fn**>(s.storage)))(); };
      slot->destroy = [](Slot& s) { delete *std::launder(reinterpret_cast<Fn**>(s.storage)); };
    }
    return slot;
  }

  // Destroys the callable and returns the slot to the free list.
  void release(Slot* slot) {
    if (slot->destroy) slot->destroy(*slot);
    slot->next_free = free_;
    free_ = slot;
  }

  std::size_t slots_allocated() const { return chunks_.size() * kChunkSlots; }

 private:
  static constexpr std::size_t kChunkSlots = 256;
  static constexpr std::size_t kChunkBytes = kChunkSlots * sizeof(Slot);

  Slot* take() {
    if (free_ == nullptr) grow();
    Slot* slot = free_;
    free_ = slot->next_free;
    return slot;
  }

  void grow() {
    chunks_.reserve(chunks_.size() + 1);
    auto* chunk = static_cast<Slot*>(Arena::allocate(kChunkBytes));
    chunks_.push_back(chunk);
    for (std::size_t i = kChunkSlots; i-- > 0;) {
      ::new (static_cast<void*>(chunk + i)) Slot();
      chunk[i].next_free = free_;
      free_ = &chunk[i];
    }
  }

  std::vector<Slot*> chunks_;  // each of kChunkSlots, from the arena
  Slot* free_ = nullptr;
};

}  // namespace cropline::engine::detail
