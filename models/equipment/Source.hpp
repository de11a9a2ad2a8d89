#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "engine/Distribution.hpp"
#include "engine/Simulation.hpp"
#include "engine/StateTimer.hpp"
#include "engine/Store.hpp"
#include "models/equipment/FlowStats.hpp"
#include "models/equipment/Item.hpp"

namespace cropline::models {

// Where items enter a line: by interarrival distribution, at scheduled times, or saturated (a
// part is always ready, so the next machine never starves for lack of input). A source whose
// output is full holds its item and counts as blocked.
class Source {
 public:
  enum class Mode { interarrival, schedule, saturated };
  struct Spec {
    std::string name;
    Mode mode = Mode::saturated;
    std::optional<engine::Distribution> interarrival;
    std::vector<engine::Time> schedule;  // for Mode::schedule, ascending
    std::optional<std::uint64_t> limit;  // stop after this many items
  };

  Source(engine::Simulation& sim, Spec spec, FlowStats& flow);

  void connect(engine::Store<Item>& out) { out_ = &out; }
  void start();

  const std::string& name() const { return spec_.name; }
  const engine::StateTimer& states() const { return states_; }
  engine::StateTimer& states() { return states_; }

 private:
  engine::Process run();

  engine::Simulation& sim_;
  Spec spec_;
  FlowStats& flow_;
  engine::RandomStream rng_;
  engine::StateTimer states_;
  engine::Store<Item>* out_ = nullptr;
  engine::Process process_;
};

}  // namespace cropline::models
