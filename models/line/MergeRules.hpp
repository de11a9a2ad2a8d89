#pragma once

#include <optional>
#include <span>
#include <string_view>

namespace cropline::models {

// How a component fed by several others (a merge) chooses between senders waiting at once.
// An item that finds room goes in whatever the rule: the rule decides only between waiters.
enum class MergeRule {
  first_come,   // the first to arrive (the default)
  priority,     // the highest transfer `input_priority`, ties the first to arrive
  alternating,  // the inputs in the transfers' order, in turn, skipping one with nothing waiting
};

struct MergeRules {
  static std::span<const std::string_view> names();
  static std::optional<MergeRule> parse(std::string_view name);
  static std::string_view name(MergeRule rule);
};

}  // namespace cropline::models
