#pragma once

#include "engine/InputError.hpp"

namespace cropline::scheduling {

// A line or graph that has no cyclic schedule: a shape the scheduler does not model, or an
// event graph that deadlocks. The message names the components or operations at fault.
class SchedulingError : public InputError {
 public:
  using InputError::InputError;
};

}  // namespace cropline::scheduling
