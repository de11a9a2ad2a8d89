#pragma once

#include <algorithm>
#include <vector>

#include "engine/EventList.hpp"

namespace cropline::engine {

// The trivially correct reference: a vector kept sorted by (time, order).
class SortedVectorList final : public EventList {
 public:
  void push(const EventEntry& e) override {
    entries_.insert(std::upper_bound(entries_.begin(), entries_.end(), e), e);
  }
  EventEntry pop() override {
    const EventEntry e = entries_.front();
    entries_.erase(entries_.begin());
    return e;
  }
  const EventEntry& top() const override { return entries_.front(); }
  bool empty() const override { return entries_.empty(); }
  std::size_t size() const override { return entries_.size(); }
  std::string_view name() const override { return "sorted vector"; }

 private:
  std::vector<EventEntry> entries_;
};

}  // namespace cropline::engine
