#include "scenarios/Suggestion.hpp"

#include <algorithm>
#include <numeric>

namespace cropline::scenarios {

std::size_t Suggestion::edit_distance(std::string_view a, std::string_view b) {
  // Optimal string alignment (Levenshtein plus adjacent transposition), one row at a time.
  std::vector<std::size_t> prev2(b.size() + 1), prev(b.size() + 1), cur(b.size() + 1);
  std::iota(prev.begin(), prev.end(), std::size_t{0});
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t cost = a[i - 1] == b[j - 1] ? 0 : 1;
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + cost});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1]) {
        cur[j] = std::min(cur[j], prev2[j - 2] + 1);
      }
    }
    prev2 = prev;
    prev = cur;
  }
  return prev[b.size()];
}

std::optional<std::string> Suggestion::closest(std::string_view word,
                                               const std::vector<std::string>& known) {
  const std::size_t limit = std::max<std::size_t>(2, word.size() / 3);
  // A word that is the start of exactly one known word ("throughput") suggests it.
  if (word.size() >= 4) {
    std::optional<std::string> prefix_of;
    int count = 0;
    for (const std::string& k : known) {
      if (k.size() > word.size() && k.compare(0, word.size(), word) == 0) {
        prefix_of = k;
        ++count;
      }
    }
    if (count == 1) return prefix_of;
  }
  std::optional<std::string> best;
  std::size_t best_distance = limit + 1;
  for (const std::string& k : known) {
    // Words whose lengths differ by more than the limit cannot be within it: skipping them
    // bounds the work, whatever the length of what was written (kMaxWord bounds the rest).
    const std::size_t gap =
        k.size() > word.size() ? k.size() - word.size() : word.size() - k.size();
    if (gap > limit || k.size() > kMaxWord || word.size() > kMaxWord) continue;
    const std::size_t d = edit_distance(word, k);
    if (d < best_distance) {
      best_distance = d;
      best = k;
    }
  }
  return best;
}

}  // namespace cropline::scenarios
