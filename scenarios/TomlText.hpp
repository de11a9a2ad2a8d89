#pragma once

#include <cstddef>
#include <string>
#include <string_view>

#include <toml++/toml.h>

namespace cropline::scenarios {

// A scenario's or a sweep's text parsed as TOML, with what toml++ would not survive refused
// first, each as a located ScenarioError:
// - a NUL byte (not a text file);
// - a key or table header of more than kMaxKeyParts parts. toml++ limits how deeply values
//   nest, but not how many dotted parts a key has, and it walks the tables a key makes by
//   recursion: 1 MiB of "a.a.a..." overflows the stack.
// A syntax error is toml++'s own, "TOML syntax: ...", at its line and column.
class TomlText {
 public:
  static constexpr std::size_t kMaxKeyParts = 64;

  static toml::table parse(std::string_view text, const std::string& path);
};

}  // namespace cropline::scenarios
