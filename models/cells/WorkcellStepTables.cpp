#include "models/cells/WorkcellStepTables.hpp"

#include <cstdint>
#include <utility>

namespace cropline::models {

namespace {

// FNV-1a's mixing, a field at a time (not over the steps' bytes: their padding is not theirs).
std::size_t hash_of(const WorkcellSteps& steps) {
  std::uint64_t h = 14695981039346656037ull;
  const auto mix = [&h](std::uint64_t v) {
    h ^= v;
    h *= 1099511628211ull;
  };
  for (const std::vector<WorkcellStep>& resource : steps) {
    mix(resource.size());
    for (const WorkcellStep& s : resource) {
      mix(static_cast<std::uint64_t>(s.fixed.ticks()));
      mix(static_cast<std::uint64_t>(s.retry_time.ticks()));
      mix(static_cast<std::uint64_t>(s.clearing_time.ticks()));
      mix(s.operation);
      mix(s.cycle);
      mix(s.items);
      mix(s.waits_begin);
      mix(s.waits_end);
      mix(s.raises_end);
      mix(s.retries);
      mix((std::uint64_t(s.clears) << 5) | (std::uint64_t(s.shift) << 4) |
          (std::uint64_t(s.takes) << 3) | (std::uint64_t(s.outcome) << 2) |
          (std::uint64_t(s.delivers) << 1) | std::uint64_t(s.constant));
    }
  }
  return static_cast<std::size_t>(h);
}

}  // namespace

std::shared_ptr<const WorkcellSteps> WorkcellStepTables::share(WorkcellSteps steps) {
  std::vector<std::shared_ptr<const WorkcellSteps>>& same_hash = by_hash_[hash_of(steps)];
  for (const std::shared_ptr<const WorkcellSteps>& table : same_hash) {
    if (*table == steps) return table;
  }
  return same_hash.emplace_back(std::make_shared<const WorkcellSteps>(std::move(steps)));
}

std::size_t WorkcellStepTables::size() const {
  std::size_t n = 0;
  for (const auto& [hash, tables] : by_hash_) n += tables.size();
  return n;
}

}  // namespace cropline::models
