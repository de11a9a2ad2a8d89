#include "models/line/ItemAttributes.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "models/calibration/KaleCalibration.hpp"
#include "models/calibration/SeedlingCalibration.hpp"
#include "models/crops/BroccoliCrop.hpp"
#include "models/line/Components.hpp"
#include "models/line/LineError.hpp"
#include "models/line/LineSpec.hpp"
#include "models/presets/Presets.hpp"

namespace cropline::models {

const std::vector<AttributeDraw>* ItemAttributes::given_by(const LineSpec& spec,
                                                           std::size_t component) {
  const ComponentSpecPtr& c = spec.components[component];
  if (const auto* s = LineSpec::get<Source>(c)) return &s->attributes;
  if (const auto* s = LineSpec::get<Station>(c)) return &s->attributes;
  return nullptr;
}

std::vector<std::string> ItemAttributes::outcome_values(const LineSpec& spec,
                                                        std::size_t component) {
  const std::optional<WorkcellSpec> w = Presets::workcell_of(spec.components[component]);
  if (!w) return {};
  std::vector<std::string> values = {"good"};
  auto add = [&](const auto& kinds) { values.insert(values.end(), kinds.begin(), kinds.end()); };
  switch (w->crop.kind) {
    case WorkcellSpec::Crop::Kind::kale:
      add(KaleCalibration::kFailureKinds);
      break;
    case WorkcellSpec::Crop::Kind::broccoli:
      add(BroccoliCrop::kFailureKinds);
      break;
    case WorkcellSpec::Crop::Kind::seedling:
      add(SeedlingCalibration::kFailureModes);
      break;
    case WorkcellSpec::Crop::Kind::none:
      return {};
  }
  return values;
}

ItemAttributes::ItemAttributes(const LineSpec& spec) {
  std::vector<std::size_t> first_by;  // the component that first gave each attribute
  for (std::size_t i = 0; i < spec.components.size(); ++i) {
    std::vector<AttributeDraw> from_outcome;
    if (const auto o = spec.outcome_attributes.find(spec.components[i]->name());
        o != spec.outcome_attributes.end()) {
      std::vector<std::string> values = outcome_values(spec, i);
      if (values.empty()) {
        throw LineError(
            fmt::format("{} '{}' has an 'outcome_attribute', but only a crop cell "
                        "(a workcell with a crop, or a paper's machine) has outcomes",
                        LineSpec::kind_of(spec.components[i]), spec.components[i]->name()),
            i, {});
      }
      from_outcome.push_back({o->second, std::move(values), {}});
    }
    const auto* given = given_by(spec, i);
    if (given == nullptr && !from_outcome.empty()) given = &from_outcome;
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
