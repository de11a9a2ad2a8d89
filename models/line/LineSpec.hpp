#pragma once

#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "models/equipment/Buffer.hpp"
#include "models/equipment/Conveyor.hpp"
#include "models/equipment/Sink.hpp"
#include "models/equipment/Source.hpp"
#include "models/equipment/Station.hpp"

namespace cropline::models {

// A line as data: its components and the transfers between them, in the order given.
struct LineSpec {
  using Component =
      std::variant<Source::Spec, Buffer::Spec, Station::Spec, Sink::Spec, Conveyor::Spec>;
  struct Transfer {
    std::string from;
    std::string to;
  };

  std::vector<Component> components;
  std::vector<Transfer> transfers;
  // Working hours of every station that has none of its own.
  std::optional<ShiftCalendar> shifts;

  static const std::string& name_of(const Component& c) {
    return std::visit([](const auto& s) -> const std::string& { return s.name; }, c);
  }
  static const char* kind_of(const Component& c) {
    static constexpr const char* kinds[] = {"source", "buffer", "station", "sink", "conveyor"};
    return kinds[c.index()];
  }
};

}  // namespace cropline::models
