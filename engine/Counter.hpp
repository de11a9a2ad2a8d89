#pragma once

#include <cstdint>

namespace cropline::engine {

// A count of occurrences (parts out, grabs failed), cleared at the end of a warm-up.
class Counter {
 public:
  void add(std::uint64_t n = 1) { value_ += n; }
  std::uint64_t value() const { return value_; }
  void reset() { value_ = 0; }

 private:
  std::uint64_t value_ = 0;
};

}  // namespace cropline::engine
