#pragma once

#include <stdexcept>
#include <string>

namespace cropline {

// Bad input: a scenario or sweep file, a command-line option, a store, a line that a command
// cannot take. Each layer has its own (ScenarioError with file:line:column, LineError naming
// the component, SchedulingError, StoreError, ...); the command maps every InputError to exit
// status 2, and anything else that escapes to 1, an internal failure.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace cropline
