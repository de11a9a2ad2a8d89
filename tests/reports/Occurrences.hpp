#pragma once

#include <cstddef>
#include <string>

namespace cropline::reports::testing {

// How many times `what` occurs in `text`, overlaps included.
inline std::size_t occurrences(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (auto at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

}  // namespace cropline::reports::testing
