#pragma once

#include <optional>
#include <span>
#include <string_view>

namespace cropline::models {

// How a component with several transfers out chooses where each item goes.
enum class RouteRule {
  round_robin,      // each destination in turn, waiting for the one whose turn it is
  probability,      // drawn by the transfers' weights, waiting for the one drawn
  shortest_queue,   // the destination with the fewest items waiting for it (ties: first)
  first_available,  // the first, in the transfers' order, that accepts now; else the first to
                    // accept
  priority,         // the first that accepts by the transfers' priority, highest first
  attribute,        // the destination whose transfer names the item's value of an attribute
};

struct RouteRules {
  static std::span<const std::string_view> names();
  static std::optional<RouteRule> parse(std::string_view name);
  static std::string_view name(RouteRule rule);
};

}  // namespace cropline::models
