#pragma once

#include <cstdint>
#include <string>
#include <string_view>

#include <fmt/format.h>

namespace cropline::scenarios {

// One problem in a scenario file, where it is, and what was expected.
struct Diagnostic {
  std::string file;
  std::uint32_t line = 1;
  std::uint32_t column = 1;
  std::string message;

  // "file:line:column: error: message", on one line whatever the file's text holds: control
  // characters (a newline, a terminal escape in a name) are written as escapes.
  std::string to_string() const {
    return fmt::format("{}:{}:{}: error: {}", printable(file), line, column, printable(message));
  }

  static std::string printable(std::string_view text) {
    std::string out;
    out.reserve(text.size());
    for (const char c : text) {
      const auto u = static_cast<unsigned char>(c);
      if (c == '\n') {
        out += "\\n";
      } else if (c == '\t') {
        out += "\\t";
      } else if (u < 0x20 || u == 0x7f) {
        out += fmt::format("\\x{:02x}", u);
      } else {
        out += c;
      }
    }
    return out;
  }
};

}  // namespace cropline::scenarios
