#pragma once

#include <string>

#include "engine/Process.hpp"
#include "engine/detail/IntrusiveList.hpp"
#include "engine/detail/WaitBase.hpp"

namespace cropline::engine {

class Simulation;

// A level between 0 and a capacity (seedlings in a hopper, litres in a tank).
// `co_await c.put(x)` waits until x fits, `co_await c.get(x)` until x is there. Each queue is
// served strictly in arrival order: a large request at the head holds back smaller ones.
class Container {
 public:
  Container(Simulation& sim, std::string name, double capacity, double initial = 0.0);
  Container(const Container&) = delete;
  Container& operator=(const Container&) = delete;

  class Awaiter;
  Awaiter put(double amount);
  Awaiter get(double amount);

  const std::string& name() const { return name_; }
  double level() const { return level_; }
  double capacity() const { return capacity_; }

 private:
  void settle();

  Simulation& sim_;
  std::string name_;
  double capacity_;
  double level_;
  detail::IntrusiveList<Awaiter> putters_;
  detail::IntrusiveList<Awaiter> getters_;
};

class Container::Awaiter : public detail::IntrusiveListNode, detail::WaitBase {
 public:
  Awaiter(Container& c, double amount, bool is_put) : c_(c), amount_(amount), put_(is_put) {}
  Awaiter(const Awaiter&) = delete;
  Awaiter& operator=(const Awaiter&) = delete;
  ~Awaiter();

  bool await_ready();
  bool await_suspend(detail::ProcessPromise::Handle h);
  void await_resume();

 private:
  friend class Container;
  friend class detail::WaitBase;
  bool try_now();
  detail::IntrusiveList<Awaiter>& queue() { return put_ ? c_.putters_ : c_.getters_; }
  void leave();

  Container& c_;
  double amount_;
  bool put_;
};

}  // namespace cropline::engine
