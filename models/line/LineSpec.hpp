#pragma once

#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "models/cells/BroccoliPicker.hpp"
#include "models/cells/KaleHarvester.hpp"
#include "models/cells/SeedlingTransplanter.hpp"
#include "models/equipment/Buffer.hpp"
#include "models/equipment/Conveyor.hpp"
#include "models/equipment/Sink.hpp"
#include "models/equipment/Source.hpp"
#include "models/equipment/Station.hpp"

namespace cropline::models {

// A line as data: its components and the transfers between them, in the order given.
struct LineSpec {
  using Component =
      std::variant<Source::Spec, Buffer::Spec, Station::Spec, Sink::Spec, Conveyor::Spec,
                   KaleHarvester::Spec, BroccoliPicker::Spec, SeedlingTransplanter::Spec>;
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
    static constexpr const char* kinds[] = {
        "source",   "buffer",         "station",         "sink",
        "conveyor", "kale_harvester", "broccoli_picker", "seedling_transplanter"};
    return kinds[c.index()];
  }
};

}  // namespace cropline::models
