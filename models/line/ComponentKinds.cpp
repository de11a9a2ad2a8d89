#include <array>

#include "models/line/Components.hpp"

namespace cropline::models {

// The registration of every component kind: one line each.
std::span<const ComponentKind* const> ComponentKinds::all() {
  static const std::array<const ComponentKind*, 9> kinds = {
      &Source::kind(),         &Buffer::kind(),
      &Station::kind(),        &Conveyor::kind(),
      &Sink::kind(),           &KaleHarvester::kind(),
      &BroccoliPicker::kind(), &SeedlingTransplanter::kind(),
      &Workcell::kind()};
  return kinds;
}

const ComponentKind* ComponentKinds::find(std::string_view name) {
  for (const ComponentKind* k : all()) {
    if (k->name == name) return k;
  }
  return nullptr;
}

const char* role_name(Role role) {
  switch (role) {
    case Role::source:
      return "source";
    case Role::buffer:
      return "buffer";
    case Role::machine:
      return "machine";
    case Role::conveyor:
      return "conveyor";
    case Role::sink:
      return "sink";
  }
  return "component";
}

}  // namespace cropline::models
