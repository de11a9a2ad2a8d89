#pragma once

#include <cstdint>
#include <functional>
#include <string>

#include "engine/Counter.hpp"
#include "engine/Simulation.hpp"
#include "engine/Store.hpp"
#include "models/equipment/FlowStats.hpp"
#include "models/equipment/Item.hpp"
#include "models/line/ComponentKind.hpp"
#include "models/line/ComponentSpec.hpp"
#include "models/line/LineComponent.hpp"

namespace cropline::models {

// Where items leave a line. It takes every item at once and records its time in system.
class Sink final : public LineComponent {
 public:
  struct Spec {
    std::string name;
    // A reject bin: what it receives is counted as scrapped, not as completed.
    bool scrap = false;
    // The spec as a component of a line (LineSpec::components).
    operator ComponentSpecPtr() const;
  };
  static const ComponentKind& kind();

  Sink(engine::Simulation& sim, Spec spec, FlowStats& flow);

  const std::string& name() const override { return spec_.name; }
  engine::Store<Item>* own_input() override { return &in_; }
  engine::Store<Item>& input() { return in_; }
  std::optional<int> start_order() const override { return 2; }
  void start() override;
  void on_item(const std::function<void()>& fn) override { on_item_ = fn; }
  std::optional<std::uint64_t> count() const override { return received_.value(); }
  void reset(engine::Time /*now*/) override { received_.reset(); }

 private:
  engine::Process run();

  engine::Simulation& sim_;
  Spec spec_;
  FlowStats& flow_;
  engine::Store<Item> in_;
  std::function<void()> on_item_;
  engine::Counter received_;
  engine::Process process_;
};

inline Sink::Spec::operator ComponentSpecPtr() const {
  return make_spec<Sink>(*this);
}

}  // namespace cropline::models
