#include "models/line/MergeRules.hpp"

#include <array>

namespace cropline::models {
namespace {

constexpr std::array<std::string_view, 3> kMergeNames = {"first_come", "priority", "alternating"};

}  // namespace

std::span<const std::string_view> MergeRules::names() {
  return kMergeNames;
}

std::optional<MergeRule> MergeRules::parse(std::string_view name) {
  for (std::size_t i = 0; i < kMergeNames.size(); ++i) {
    if (kMergeNames[i] == name) return static_cast<MergeRule>(i);
  }
  return std::nullopt;
}

std::string_view MergeRules::name(MergeRule rule) {
  return kMergeNames[static_cast<std::size_t>(rule)];
}

}  // namespace cropline::models
