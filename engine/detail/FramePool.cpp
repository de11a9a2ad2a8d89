#include "engine/detail/FramePool.hpp"

#include <array>
#include <new>

namespace cropline::engine::detail {
namespace {

#if defined(__SANITIZE_ADDRESS__)
constexpr bool kPooling = false;
#else
constexpr bool kPooling = true;
#endif

constexpr std::size_t kGranule = 64;
constexpr std::size_t kClasses = 32;  // up to 2 KiB

struct FreeFrame {
  FreeFrame* next;
};

// Frames freed on a thread are reused on that thread; the lists release their memory when the
// thread ends.
struct Lists {
  std::array<FreeFrame*, kClasses> heads{};
  ~Lists() {
    for (FreeFrame*& head : heads) {
      while (head != nullptr) {
        FreeFrame* next = head->next;
        ::operator delete(static_cast<void*>(head));
        head = next;
      }
    }
  }
};

Lists& lists() {
  thread_local Lists instance;
  return instance;
}

std::size_t size_class(std::size_t bytes) {
  return (bytes + kGranule - 1) / kGranule - 1;
}

}  // namespace

void* FramePool::allocate(std::size_t bytes) {
  const std::size_t cls = size_class(bytes);
  if (!kPooling || cls >= kClasses) return ::operator new(bytes);
  FreeFrame*& head = lists().heads[cls];
  if (head != nullptr) {
    FreeFrame* frame = head;
    head = frame->next;
    return frame;
  }
  return ::operator new((cls + 1) * kGranule);
}

void FramePool::deallocate(void* frame, std::size_t bytes) noexcept {
  const std::size_t cls = size_class(bytes);
  if (!kPooling || cls >= kClasses) {
    ::operator delete(frame);
    return;
  }
  FreeFrame*& head = lists().heads[cls];
  head = ::new (frame) FreeFrame{head};
}

}  // namespace cropline::engine::detail
