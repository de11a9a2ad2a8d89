#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "engine/Counter.hpp"
#include "engine/Store.hpp"
#include "engine/Time.hpp"
#include "models/equipment/Item.hpp"
#include "models/line/LineResult.hpp"
#include "models/line/Outlet.hpp"

namespace cropline::models {

// A component running inside a line. The line wires components through stores: each takes
// its items from one store and sends them to the next component's input store.
class LineComponent {
 public:
  virtual ~LineComponent() = default;
  virtual const std::string& name() const = 0;

  // The store items for this component go into, when it has one of its own (a buffer, a sink,
  // a conveyor's loading end); machines have none and read from a buffer that feeds them
  // alone, or from a hand-over position the line makes for them.
  virtual engine::Store<Item>* own_input() { return nullptr; }
  // Where the component takes its items from, when something else holds them.
  virtual void take_from(engine::Store<Item>& /*in*/) {}
  virtual void send_to(Outlet& /*out*/) {}
  // Where a crop cell (or a station that scraps after a repair) sends its failed items
  // (LineSpec::failed_to), counting each in `sent`; nullptr: they stay in place.
  virtual void send_failures_to(Outlet* /*out*/, engine::Counter& /*sent*/) {}

  // Components start in this order, lowest first, so that a run is repeatable: crop cells,
  // conveyors, sinks, stations, then sources. Components that start nothing return nullopt.
  virtual std::optional<int> start_order() const { return std::nullopt; }
  virtual void start() {}
  // Starts a new observation window (the end of the warm-up).
  virtual void reset(engine::Time /*now*/) {}
  // Shares of time in each MachineState over the window, for components with a state timer.
  virtual std::optional<std::vector<double>> state_shares(engine::Time /*now*/) const {
    return std::nullopt;
  }
  // Rows of its own equipment in the machine-state table (a workcell's resources, named
  // "cell/resource"), after the component's own row.
  virtual std::vector<LineResult::Machine> part_states(engine::Time /*now*/) const { return {}; }
  // For buffers: what the component held over the window.
  virtual std::optional<LineResult::Content> content(engine::Time /*now*/) const {
    return std::nullopt;
  }
  // For sources and sinks: the items made or received over the window.
  virtual std::optional<std::uint64_t> count() const { return std::nullopt; }
  // For sinks: called on every item received (a run by item count stops there).
  virtual void on_item(const std::function<void()>& /*fn*/) {}
};

}  // namespace cropline::models
