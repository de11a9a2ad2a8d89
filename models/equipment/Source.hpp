#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "engine/Counter.hpp"
#include "engine/QuantityDistribution.hpp"
#include "engine/Simulation.hpp"
#include "engine/StateTimer.hpp"
#include "engine/Store.hpp"
#include "models/equipment/AttributeDraw.hpp"
#include "models/equipment/FlowStats.hpp"
#include "models/equipment/Item.hpp"
#include "models/equipment/ShiftCalendar.hpp"
#include "models/line/ComponentKind.hpp"
#include "models/line/ComponentSpec.hpp"
#include "models/line/LineComponent.hpp"

namespace cropline::models {

// Where items enter a line: by interarrival distribution, at scheduled times, or saturated (a
// part is always ready, so the next machine never starves for lack of input). A source whose
// output is full holds its item and counts as blocked.
class Source final : public LineComponent {
 public:
  enum class Mode { interarrival, schedule, saturated };
  struct Spec {
    std::string name;
    Mode mode = Mode::saturated;
    std::optional<engine::TimeDistribution> interarrival;
    std::vector<engine::Time> schedule;          // for Mode::schedule, ascending
    std::optional<std::uint64_t> limit;          // stop after this many items
    std::uint32_t units = 1;                     // units each item holds: 128 for a plug tray
    std::vector<AttributeDraw> attributes = {};  // given to each item made
    // The spec as a component of a line (LineSpec::components).
    operator ComponentSpecPtr() const;
  };
  static const ComponentKind& kind();
  static bool endless(const Spec& s) { return s.mode == Mode::saturated && !s.limit; }

  // `attributes` holds, for each of spec.attributes, its index among the line's (Item::attributes).
  // `hours`: when it makes items (an arrival outside them waits for the next window).
  Source(engine::Simulation& sim, Spec spec, FlowStats& flow,
         std::vector<std::size_t> attributes = {}, std::optional<ShiftCalendar> hours = {});

  const std::string& name() const override { return spec_.name; }
  void send_to(Outlet& out) override { out_ = &out; }
  std::optional<int> start_order() const override { return 4; }
  void start() override;
  void reset(engine::Time now) override {
    states_.reset(now);
    made_.reset();
  }
  std::optional<std::uint64_t> count() const override { return made_.value(); }
  std::optional<std::vector<double>> state_shares(engine::Time now) const override;

  const engine::StateTimer& states() const { return states_; }

 private:
  engine::Process run();

  engine::Simulation& sim_;
  Spec spec_;
  engine::Counter made_;
  FlowStats& flow_;
  engine::RandomStream rng_;
  std::vector<std::size_t> attribute_at_;
  Item next_;  // the item waiting to enter, with its attributes drawn
  std::optional<ShiftCalendar> hours_;
  std::optional<engine::RandomStream> attribute_rng_;
  engine::StateTimer states_;
  Outlet* out_ = nullptr;
  engine::Process process_;
};

inline Source::Spec::operator ComponentSpecPtr() const {
  return make_spec<Source>(*this);
}

}  // namespace cropline::models
