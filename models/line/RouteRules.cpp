#include "models/line/RouteRules.hpp"

#include <array>

namespace cropline::models {
namespace {

constexpr std::array<std::string_view, 6> kNames = {
    "round_robin", "probability", "shortest_queue", "first_available", "priority", "attribute"};

}  // namespace

std::span<const std::string_view> RouteRules::names() {
  return kNames;
}

std::optional<RouteRule> RouteRules::parse(std::string_view name) {
  for (std::size_t i = 0; i < kNames.size(); ++i) {
    if (kNames[i] == name) return static_cast<RouteRule>(i);
  }
  return std::nullopt;
}

std::string_view RouteRules::name(RouteRule rule) {
  return kNames[static_cast<std::size_t>(rule)];
}

}  // namespace cropline::models
