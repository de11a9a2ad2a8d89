#include "models/line/ItemAttributes.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "models/line/Components.hpp"
#include "models/line/LineError.hpp"
#include "models/line/LineSpec.hpp"

namespace cropline::models {

const std::vector<AttributeDraw>* ItemAttributes::given_by(const LineSpec& spec,
                                                           std::size_t component) {
  const ComponentSpecPtr& c = spec.components[component];
  if (const auto* s = LineSpec::get<Source>(c)) return &s->attributes;
  if (const auto* s = LineSpec::get<Station>(c)) return &s->attributes;
  return nullptr;
}

ItemAttributes::ItemAttributes(const LineSpec& spec) {
  std::vector<std::size_t> first_by;  // the component that first gave each attribute
  for (std::size_t i = 0; i < spec.components.size(); ++i) {
    const auto* given = given_by(spec, i);
    for (std::size_t d = 0; given && d < given->size(); ++d) {
      const AttributeDraw& a = (*given)[d];
      if (const auto at = index_of(a.name)) {
        if (all_[*at].values != a.values) {
          throw LineError(
              fmt::format(
                  "{} '{}' gives attribute '{}' the values [{}], but {} '{}' gives it "
                  "[{}]: one attribute has one list of values",
                  LineSpec::kind_of(spec.components[i]), spec.components[i]->name(), a.name,
                  fmt::join(a.values, ", "), LineSpec::kind_of(spec.components[first_by[*at]]),
                  spec.components[first_by[*at]]->name(), fmt::join(all_[*at].values, ", ")),
              i, {});
        }
        continue;
      }
      if (all_.size() == Item::kAttributes) {
        throw LineError(fmt::format("{} '{}' gives attribute '{}', but the line's items "
                                    "already carry {} attributes, the most an item carries",
                                    LineSpec::kind_of(spec.components[i]),
                                    spec.components[i]->name(), a.name, Item::kAttributes),
                        i, {});
      }
      all_.push_back({a.name, a.values});
      first_by.push_back(i);
    }
  }
}

std::optional<std::size_t> ItemAttributes::index_of(const std::string& name) const {
  for (std::size_t i = 0; i < all_.size(); ++i) {
    if (all_[i].name == name) return i;
  }
  return std::nullopt;
}

}  // namespace cropline::models
