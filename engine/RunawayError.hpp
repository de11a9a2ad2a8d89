#pragma once

#include "engine/InputError.hpp"

namespace cropline::engine {

// A run that cannot end well: its events pile up without bound, or its clock stands still.
// What the run was given is at fault (a source far faster than the line, a duration that
// rounds to nothing), so it is bad input; the message says where the run was.
class RunawayError : public InputError {
 public:
  using InputError::InputError;
};

}  // namespace cropline::engine
