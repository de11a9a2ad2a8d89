#pragma once

#include <cstdint>
#include <string>

#include <fmt/format.h>

namespace cropline::scenarios {

// One problem in a scenario file, where it is, and what was expected.
struct Diagnostic {
  std::string file;
  std::uint32_t line = 1;
  std::uint32_t column = 1;
  std::string message;

  std::string to_string() const {
    return fmt::format("{}:{}:{}: error: {}", file, line, column, message);
  }
};

}  // namespace cropline::scenarios
