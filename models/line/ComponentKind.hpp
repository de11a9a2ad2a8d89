#pragma once

#include <memory>
#include <span>
#include <string>
#include <string_view>

#include "models/line/ComponentSpec.hpp"

namespace cropline::models {

class LineComponent;
class ParameterReader;
struct LineContext;

// What a component does for the line's graph: where items enter and leave and where they wait.
enum class Role {
  source,    // items enter the line here
  buffer,    // items wait here, nothing is done to them
  machine,   // works on one item (or a batch) at a time: stations, crop cells
  conveyor,  // carries items from its loading end to its far end
  sink,      // items leave the line here
};

// A kind of component: its name in a scenario, a line for the docs, its role, how it reads its
// parameters and how it is built inside a simulation. Adding an equipment type is one file
// with its Spec, its kind() and its component class, plus its line in ComponentKinds.cpp (and
// in scheduling/ScheduleBuilder.cpp if it has a fixed cycle).
struct ComponentKind {
  std::string_view name;
  std::string_view summary;
  Role role;
  // Reads a component's parameters; nullptr when the reader has reported a problem.
  ComponentSpecPtr (*read)(std::string name, ParameterReader& reader);
  std::unique_ptr<LineComponent> (*build)(const ComponentSpec& spec, LineContext& context);
};

// Every kind cropline knows, in the order the docs list them.
class ComponentKinds {
 public:
  static std::span<const ComponentKind* const> all();
  static const ComponentKind* find(std::string_view name);
};

const char* role_name(Role role);

}  // namespace cropline::models
