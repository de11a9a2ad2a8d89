#pragma once

#include <stdexcept>
#include <string>

namespace cropline {

// The machine failed cropline, not its input: a disk full, an output that cannot be written.
// The command says what and where, and exits with status 1.
class IoError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace cropline
