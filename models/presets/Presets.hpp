#pragma once

#include <optional>
#include <span>
#include <string_view>

#include "models/cells/WorkcellSpec.hpp"
#include "models/line/ComponentSpec.hpp"

namespace cropline::models {

// The component kinds that are a paper's machine written as a workcell description from the
// kind's own parameters: what the line builds and the scheduler analyses for each, and what
// `cropline describe` writes out.
class Presets {
 public:
  struct Preset {
    std::string_view kind;  // the component kind's name
    const char* item;       // what one item of it is, for people
    WorkcellSpec (*describe)(const ComponentSpec& spec);
  };
  static std::span<const Preset> all();
  // nullptr for a kind that is not a preset.
  static const Preset* find(std::string_view kind);
  // The workcell a component is: as written, or its preset's description; none for a
  // component that is neither.
  static std::optional<WorkcellSpec> workcell_of(const ComponentSpecPtr& component);
};

}  // namespace cropline::models
