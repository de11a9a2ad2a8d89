#pragma once

#include <stdexcept>

namespace cropline::scheduling {

// A line or graph that has no cyclic schedule: a shape the scheduler does not model, or an
// event graph that deadlocks. The message names the components or operations at fault.
class SchedulingError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace cropline::scheduling
