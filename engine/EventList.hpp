#pragma once

#include <cstddef>
#include <string_view>

#include "engine/EventEntry.hpp"

namespace cropline::engine {

// The pending-event set. Implementations order entries by (time, order) and nothing else, so
// that the order in which events run never depends on an implementation's internal layout.
// Cancellation is lazy (the simulation recognises stale entries when they surface), so the
// interface needs no remove.
class EventList {
 public:
  virtual ~EventList() = default;

  virtual void push(const EventEntry& entry) = 0;
  // Removes and returns the earliest entry. Precondition: !empty().
  virtual EventEntry pop() = 0;
  // The earliest entry. Precondition: !empty().
  virtual const EventEntry& top() const = 0;
  virtual bool empty() const = 0;
  virtual std::size_t size() const = 0;
  virtual std::string_view name() const = 0;
};

}  // namespace cropline::engine
