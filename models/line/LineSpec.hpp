#pragma once

#include <array>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "models/equipment/ShiftCalendar.hpp"
#include "models/line/ComponentKind.hpp"
#include "models/line/ComponentSpec.hpp"
#include "models/line/MergeRules.hpp"
#include "models/line/RouteRules.hpp"

namespace cropline::models {

// A line as data: its components and the transfers between them, in the order given.
struct LineSpec {
  struct Transfer {
    std::string from;
    std::string to;
    double weight = 1.0;     // for a sender routed by probability
    int priority = 0;        // for a sender routed by priority, highest first
    int input_priority = 0;  // for a receiver merging by priority, highest first
    // For a sender routed by attribute: the values that take this transfer; empty: every
    // value no other transfer names.
    std::vector<std::string> when = {};
  };

  std::vector<ComponentSpecPtr> components;
  std::vector<Transfer> transfers;
  // A pool of people (operators, technicians) that stations share.
  struct Crew {
    std::string name;
    std::size_t size = 1;
    std::string calendar = {};  // the [[calendar]] its people work to; empty: always
  };
  std::vector<Crew> crews;
  // How each component with several transfers out chooses between them, by name.
  std::map<std::string, RouteRule> routes;
  // The attribute each sender routed by attribute reads (`route_attribute`), by name.
  std::map<std::string, std::string> route_attributes;
  // How each component with several transfers in chooses between senders waiting at once,
  // by name; first come when not given.
  std::map<std::string, MergeRule> merges;
  // Where a crop cell sends its failed items (`failed_to`: a reject bin, a rework station),
  // by the cell's name; a cell without one scraps them where they fail.
  std::map<std::string, std::string> failed_to;
  // The crop cells whose failed items stay where they are (`failed_to = "in_place"`: the plant
  // left in its pipeline hole for a later pass), neither scrapped nor in the line any more.
  std::set<std::string> failed_in_place;
  // The attribute each crop cell gives the items it hands on from its outcome
  // (`outcome_attribute`): "good", or the way it failed, by the cell's name.
  std::map<std::string, std::string> outcome_attributes;
  // Where components stand in a replay (`position`, metres; x along the line, y across), by
  // name; the others are laid out along the line's graph.
  std::map<std::string, std::array<double, 3>> positions;
  // Working hours of every station that has none of its own.
  std::optional<ShiftCalendar> shifts;
  // Named working hours ([[calendar]]), and the one each component follows (`calendar`), by
  // name: a station's replaces [shifts]; belts, crop cells and sources follow theirs.
  std::map<std::string, ShiftCalendar> calendars;
  std::map<std::string, std::string> component_calendars;
  // Planned maintenance (`maintenance`), by component: stops of a duration at a fixed
  // interval, as a calendar that works outside them.
  std::map<std::string, ShiftCalendar> maintenance;
  // The working hours a component follows: its calendar (else `fallback`), less its planned
  // maintenance; nullopt when always working.
  std::optional<ShiftCalendar> calendar_of(
      const std::string& component, const std::optional<ShiftCalendar>& fallback = {}) const {
    std::optional<ShiftCalendar> own = fallback;
    if (const auto c = component_calendars.find(component); c != component_calendars.end()) {
      if (const auto it = calendars.find(c->second); it != calendars.end()) own = it->second;
    }
    const auto m = maintenance.find(component);
    if (m == maintenance.end()) return own;
    return own ? ShiftCalendar::both(*own, m->second) : m->second;
  }

  template <class Component>
  LineSpec& add(typename Component::Spec spec) {
    components.push_back(make_spec<Component>(std::move(spec)));
    return *this;
  }
  LineSpec& connect(std::string from, std::string to) {
    transfers.push_back({std::move(from), std::move(to)});
    return *this;
  }

  // The Spec of a component of kind Component, or nullptr for a component of another kind.
  template <class Component>
  static const typename Component::Spec* get(const ComponentSpec& c) {
    const auto* held = dynamic_cast<const SpecOf<Component>*>(&c);
    return held ? &held->spec() : nullptr;
  }
  template <class Component>
  static const typename Component::Spec* get(const ComponentSpecPtr& c) {
    return get<Component>(*c);
  }
  // The first component of kind Component, or nullptr.
  template <class Component>
  const typename Component::Spec* first() const {
    for (const ComponentSpecPtr& c : components) {
      if (const auto* s = get<Component>(c)) return s;
    }
    return nullptr;
  }
  // Changes every component of kind Component: specs are shared, so each is copied, changed
  // and put back.
  template <class Component, class Change>
  void update_all(Change&& change) {
    for (ComponentSpecPtr& c : components) {
      if (const auto* s = get<Component>(c)) {
        typename Component::Spec copy = *s;
        change(copy);
        c = make_spec<Component>(std::move(copy));
      }
    }
  }

  static const std::string& name_of(const ComponentSpecPtr& c) { return c->name(); }
  static std::string_view kind_of(const ComponentSpecPtr& c) { return c->kind().name; }
  static Role role_of(const ComponentSpecPtr& c) { return c->kind().role; }
};

}  // namespace cropline::models
