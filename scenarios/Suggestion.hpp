#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace cropline::scenarios {

// "Did you mean": the known word closest to a misspelt one by edit distance, if it is close
// enough to be a plausible typo (at most a third of the word's length, and at least 2), or
// the one known word that it begins.
class Suggestion {
 public:
  // Longer words get no suggestion: the edit distance is quadratic in their length.
  static constexpr std::size_t kMaxWord = 100;
  static std::optional<std::string> closest(std::string_view word,
                                            const std::vector<std::string>& known);
  static std::size_t edit_distance(std::string_view a, std::string_view b);
};

}  // namespace cropline::scenarios
