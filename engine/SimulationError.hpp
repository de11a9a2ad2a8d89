#pragma once

#include <stdexcept>
#include <string>

namespace cropline::engine {

// A misuse of the kernel detected at run time (scheduling into the past, interrupting a
// finished process, triggering an event twice). Always on, in release builds too.
class SimulationError : public std::logic_error {
 public:
  explicit SimulationError(const std::string& what) : std::logic_error(what) {}
};

}  // namespace cropline::engine
