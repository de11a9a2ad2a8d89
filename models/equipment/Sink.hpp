#pragma once

#include <functional>
#include <string>

#include "engine/Simulation.hpp"
#include "engine/Store.hpp"
#include "models/equipment/FlowStats.hpp"
#include "models/equipment/Item.hpp"

namespace cropline::models {

// Where items leave a line. It takes every item at once and records its time in system.
class Sink {
 public:
  struct Spec {
    std::string name;
  };

  Sink(engine::Simulation& sim, Spec spec, FlowStats& flow);

  engine::Store<Item>& input() { return in_; }
  void start();
  const std::string& name() const { return spec_.name; }
  // Called on every item received, after the statistics: a run by item count stops here.
  void on_item(std::function<void()> fn) { on_item_ = std::move(fn); }

 private:
  engine::Process run();

  engine::Simulation& sim_;
  Spec spec_;
  FlowStats& flow_;
  engine::Store<Item> in_;
  std::function<void()> on_item_;
  engine::Process process_;
};

}  // namespace cropline::models
