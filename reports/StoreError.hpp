#pragma once

#include "engine/InputError.hpp"

namespace cropline::reports {

// A results store that cannot be used as asked: not a file name, a folder, not a SQLite
// database, damaged, read-only, of a newer schema, the same file twice. The message names the
// file and what is wrong with it.
class StoreError : public InputError {
 public:
  using InputError::InputError;
};

}  // namespace cropline::reports
