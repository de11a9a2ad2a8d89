#pragma once

#include <cstddef>
#include <memory>
#include <type_traits>
#include <vector>

#include "engine/Event.hpp"

namespace cropline::engine {

class Simulation;

// An event that triggers when any (or all) of its children have been processed, as SimPy's
// `a | b` and `a & b`. A child that fails makes the condition fail with the child's error.
// Children already processed when the condition is made count at once.
class Condition final : public EventState {
 public:
  enum class Mode { any, all };

  Condition(Simulation& sim, Mode mode, std::vector<Event> children);
  ~Condition() override;

  // Index of the child whose processing triggered an any_of (the first, in processing order).
  std::size_t first_index() const { return first_; }

 private:
  struct Link : EventWaiter {
    Link() : EventWaiter(&on_child) {}
    Condition* owner = nullptr;
    std::size_t index = 0;
  };
  static void on_child(EventWaiter& w, EventState& child);
  void evaluate(std::size_t index, EventState& child);
  void detach();

  Mode mode_;
  std::vector<Event> children_;
  std::unique_ptr<Link[]> links_;
  std::size_t done_ = 0;
  std::size_t first_ = static_cast<std::size_t>(-1);
};

// `co_await any_of(a, b)` resumes when the first of a, b is processed; all_of when the last is.
Event any_of(std::vector<Event> events);
Event all_of(std::vector<Event> events);

template <class... Events>
requires(sizeof...(Events) > 0 && (std::is_convertible_v<Events, Event> && ...)) Event
    any_of(const Events&... events) {
  return any_of(std::vector<Event>{Event(events)...});
}
template <class... Events>
requires(sizeof...(Events) > 0 && (std::is_convertible_v<Events, Event> && ...)) Event
    all_of(const Events&... events) {
  return all_of(std::vector<Event>{Event(events)...});
}

}  // namespace cropline::engine
