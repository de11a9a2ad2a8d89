#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

#include "engine/Lease.hpp"
#include "engine/Process.hpp"
#include "engine/TimeWeighted.hpp"
#include "engine/detail/IntrusiveList.hpp"
#include "engine/detail/WaitBase.hpp"

namespace cropline::engine {

class Simulation;

// A resource with a number of identical units (an arm, a gantry, a pair of hands).
// `auto lease = co_await r.acquire();` waits for a unit. Waiters are served first come,
// first served, or by priority (lower value first, then first come) under Discipline::priority.
class Resource {
 public:
  enum class Discipline { fifo, priority };

  Resource(Simulation& sim, std::string name, std::size_t capacity = 1,
           Discipline discipline = Discipline::fifo);
  Resource(const Resource&) = delete;
  Resource& operator=(const Resource&) = delete;

  class AcquireAwaiter;
  AcquireAwaiter acquire(int priority = 0);

  const std::string& name() const { return name_; }
  std::size_t capacity() const { return capacity_; }
  std::size_t in_use() const { return in_use_; }
  std::size_t queue_length() const { return queue_.size(); }
  Simulation& sim() const { return sim_; }

  // Returns one unit; the longest-waiting (or most urgent) waiter gets it. Called by Lease.
  void release();
  // Follows the number of units in use over time, for a component that reports it; nullptr
  // (the default) follows nothing.
  void observe(TimeWeighted* in_use);

 private:
  void grant();
  void changed();

  Simulation& sim_;
  std::string name_;
  std::size_t capacity_;
  Discipline discipline_;
  std::size_t in_use_ = 0;
  TimeWeighted* observed_ = nullptr;
  detail::IntrusiveList<AcquireAwaiter> queue_;
};

class Resource::AcquireAwaiter : public detail::IntrusiveListNode, detail::WaitBase {
 public:
  AcquireAwaiter(Resource& r, int priority) : resource_(r), priority_(priority) {}
  AcquireAwaiter(const AcquireAwaiter&) = delete;
  AcquireAwaiter& operator=(const AcquireAwaiter&) = delete;
  ~AcquireAwaiter();

  bool await_ready() noexcept;
  bool await_suspend(detail::ProcessPromise::Handle h);
  Lease await_resume();

 private:
  friend class Resource;
  friend class detail::WaitBase;
  void leave() { resource_.queue_.remove(*this); }

  Resource& resource_;
  int priority_;
};

inline Resource::AcquireAwaiter Resource::acquire(int priority) {
  return AcquireAwaiter(*this, priority);
}

}  // namespace cropline::engine
