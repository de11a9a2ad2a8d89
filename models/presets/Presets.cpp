#include "models/presets/Presets.hpp"

#include <array>

#include "models/cells/Workcell.hpp"
#include "models/line/LineSpec.hpp"
#include "models/presets/BroccoliPicker.hpp"
#include "models/presets/KaleHarvester.hpp"
#include "models/presets/SeedlingTransplanter.hpp"

namespace cropline::models {

std::span<const Presets::Preset> Presets::all() {
  static const std::array<Preset, 3> presets = {
      Preset{"kale_harvester", "kale",
             [](const ComponentSpec& c) {
               return KaleHarvester::describe(*LineSpec::get<KaleHarvester>(c));
             }},
      Preset{"broccoli_picker", "head",
             [](const ComponentSpec& c) {
               return BroccoliPicker::describe(*LineSpec::get<BroccoliPicker>(c));
             }},
      Preset{"seedling_transplanter", "seedling",
             [](const ComponentSpec& c) {
               return SeedlingTransplanter::describe(*LineSpec::get<SeedlingTransplanter>(c));
             }},
  };
  return presets;
}

const Presets::Preset* Presets::find(std::string_view kind) {
  for (const Preset& p : all()) {
    if (p.kind == kind) return &p;
  }
  return nullptr;
}

std::optional<WorkcellSpec> Presets::workcell_of(const ComponentSpecPtr& component) {
  if (const auto* w = LineSpec::get<Workcell>(component)) return *w;
  if (const Preset* p = find(component->kind().name)) return p->describe(*component);
  return std::nullopt;
}

}  // namespace cropline::models
