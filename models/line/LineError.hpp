#pragma once

#include <cstddef>
#include <optional>
#include <string>

#include "engine/InputError.hpp"

namespace cropline::models {

// A line that cannot run. Names the component or transfer at fault by its index in the
// LineSpec, so that a scenario loader can point at the line of the file that declared it.
class LineError : public InputError {
 public:
  LineError(const std::string& what, std::optional<std::size_t> component,
            std::optional<std::size_t> transfer)
      : InputError(what), component_(component), transfer_(transfer) {}

  std::optional<std::size_t> component() const { return component_; }
  std::optional<std::size_t> transfer() const { return transfer_; }

 private:
  std::optional<std::size_t> component_;
  std::optional<std::size_t> transfer_;
};

}  // namespace cropline::models
