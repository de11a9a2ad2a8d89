#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <new>
#include <stdexcept>
#include <utility>

namespace cropline::engine::detail {

// A first-in, first-out queue in one circular buffer that doubles when full and never shrinks,
// so that a store cycling items in a steady state allocates nothing (a std::deque frees and
// allocates a block every few hundred items). Its counters are 32-bit, so that a ring is 24
// bytes and a workcell's wait (its tokens, its ring and its lag) fills one cache line.
template <class T>
class Ring {
 public:
  Ring() = default;
  Ring(const Ring&) = delete;
  Ring& operator=(const Ring&) = delete;
  ~Ring() {
    while (size_ > 0) pop_front();
  }

  bool empty() const { return size_ == 0; }
  std::size_t size() const { return size_; }
  T& front() { return *slot(head_); }
  const T& front() const { return *slot(head_); }
  // The i-th item from the front.
  const T& operator[](std::size_t i) const {
    return *slot((head_ + static_cast<std::uint32_t>(i)) & (capacity_ - 1));
  }

  // Returns the item where it now lies.
  T& push_back(T item) {
    if (size_ == capacity_) grow();
    T* placed =
        ::new (static_cast<void*>(slot((head_ + size_) & (capacity_ - 1)))) T(std::move(item));
    ++size_;
    return *placed;
  }
  void pop_front() {
    std::destroy_at(slot(head_));
    head_ = (head_ + 1) & (capacity_ - 1);
    --size_;
  }

 private:
  struct alignas(T) Cell {
    std::byte bytes[sizeof(T)];
  };
  T* slot(std::uint32_t i) const { return std::launder(reinterpret_cast<T*>(&cells_[i])); }

  [[gnu::noinline]] void grow() {
    if (capacity_ >= kMaxCapacity) throw std::length_error("a ring of more than 2^31 items");
    const std::uint32_t capacity = capacity_ ? 2 * capacity_ : 8;  // a power of two
    auto cells = std::make_unique<Cell[]>(capacity);
    for (std::uint32_t i = 0; i < size_; ++i) {
      T* from = slot((head_ + i) & (capacity_ - 1));
      ::new (static_cast<void*>(&cells[i])) T(std::move(*from));
      std::destroy_at(from);
    }
    cells_ = std::move(cells);
    capacity_ = capacity;
    head_ = 0;
  }

  static constexpr std::uint32_t kMaxCapacity = std::uint32_t(1) << 31;
  std::unique_ptr<Cell[]> cells_;
  std::uint32_t capacity_ = 0, head_ = 0, size_ = 0;
};

}  // namespace cropline::engine::detail
