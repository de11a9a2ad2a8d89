#pragma once

#include <algorithm>
#include <vector>

#include "engine/detail/EventEntry.hpp"

namespace cropline::engine {

// The trivially correct reference: a vector kept sorted by (time, order).
class SortedVectorList {
 public:
  using EventEntry = detail::EventEntry;
  void push(const EventEntry& e) {
    entries_.insert(std::upper_bound(entries_.begin(), entries_.end(), e), e);
  }
  EventEntry pop() {
    const EventEntry e = entries_.front();
    entries_.erase(entries_.begin());
    return e;
  }
  const EventEntry& top() const { return entries_.front(); }
  bool empty() const { return entries_.empty(); }
  std::size_t size() const { return entries_.size(); }
  static constexpr std::string_view name() { return "sorted vector"; }

 private:
  std::vector<EventEntry> entries_;
};

}  // namespace cropline::engine
