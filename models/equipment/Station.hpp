#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "engine/Counter.hpp"
#include "engine/QuantityDistribution.hpp"
#include "engine/Resource.hpp"
#include "engine/Simulation.hpp"
#include "engine/StateTimer.hpp"
#include "engine/Store.hpp"
#include "models/equipment/AttributeDraw.hpp"
#include "models/equipment/BreakdownSpec.hpp"
#include "models/equipment/FlowStats.hpp"
#include "models/equipment/Item.hpp"
#include "models/equipment/MachineState.hpp"
#include "models/equipment/ShiftCalendar.hpp"
#include "models/line/ComponentKind.hpp"
#include "models/line/ComponentSpec.hpp"
#include "models/line/LineComponent.hpp"

namespace cropline::models {

// A machine with `servers` identical parallel servers, each taking one part at a time from the
// input, processing it for a time drawn from its distribution, and then waiting until the
// output has room (blocking after service). Breakdowns, when given, hit each server apart.
class Station final : public LineComponent {
 public:
  struct Spec {
    std::string name;
    engine::TimeDistribution process_time =
        engine::TimeDistribution::canonical(engine::Distribution::constant(1.0));
    std::size_t servers = 1;
    std::optional<BreakdownSpec> breakdowns;
    std::optional<ShiftCalendar> shifts;  // none: always working
    // The crew one of whose people must run each operation; empty: none needed.
    std::string operator_crew = {};
    // Batching: a server gathers `pack` items (>= 2) and makes them one, holding their units
    // (a crate of 12 kale); or, with `unpack`, hands on each unit of an item as an item of its
    // own (the seedlings of a plug tray). The process time is once per batch either way.
    std::size_t pack = 0;
    bool unpack = false;
    // Attributes it gives each item it works on (a grading table), drawn when done.
    std::vector<AttributeDraw> attributes = {};
    // Further failure modes ([[component.failure_mode]]), each with its own times, on the same
    // clock as `breakdowns`: the first to fall due stops the server.
    std::vector<BreakdownSpec> failure_modes = {};
    // A changeover before an item: every `every` items, or when the item's value of the
    // attribute `on_change` differs from the last item's; done by one of `crew` when given
    // (and by the station's operator, whom it holds already, when it needs one).
    struct Setup {
      engine::TimeDistribution time;
      std::size_t every = 0;
      std::string on_change = {};
      std::string crew = {};
    };
    std::optional<Setup> setup = {};
    // The spec as a component of a line (LineSpec::components).
    operator ComponentSpecPtr() const;
  };

  static const ComponentKind& kind();

  // `operators` is the crew the spec names (nullptr for none), `technicians` the repair crew
  // of each failure mode (`breakdowns` first), nullptr where it needs none; `attributes`, for
  // each of spec.attributes, its index among the line's.
  Station(engine::Simulation& sim, Spec spec, FlowStats& flow,
          engine::Resource* operators = nullptr, std::vector<engine::Resource*> technicians = {},
          std::vector<std::size_t> attributes = {}, engine::Resource* setup_crew = nullptr,
          std::optional<std::size_t> setup_attribute = {});

  void take_from(engine::Store<Item>& in) override { in_ = &in; }
  void send_to(Outlet& out) override { out_ = &out; }
  void send_failures_to(Outlet* out, engine::Counter& sent) override {
    failed_out_ = out;
    failed_sent_ = &sent;
  }
  std::optional<int> start_order() const override { return 3; }
  void start() override;

  const std::string& name() const override { return spec_.name; }
  const Spec& spec() const { return spec_; }
  // Share of server time in each MachineState over the current window.
  std::optional<std::vector<double>> state_shares(engine::Time now) const override;
  std::uint64_t completed() const { return completed_.value(); }
  std::uint64_t failures() const { return failures_.value(); }
  void reset(engine::Time now) override;

 private:
  struct Server {
    std::string tag;  // its name in the trace and its random streams: "name", or "name#k"
    engine::StateTimer states;
    engine::RandomStream work_rng;
    engine::RandomStream failure_rng;            // the first failure mode's
    std::vector<engine::RandomStream> mode_rng;  // the others', "name/failures/mode"
    std::vector<double> working_to_failure;      // per mode, seconds of work left
    engine::Process process;
    std::vector<engine::Process> breakdowns;  // one per calendar-time failure mode
    // A calendar-time failure that falls due during a repair extends it instead.
    bool repairing = false;
    engine::Time owed;
    // Items since the last changeover, and the value of the attribute it was set up for.
    std::size_t since_setup = 0;
    std::optional<std::uint8_t> set_up_for;
    std::optional<engine::RandomStream> setup_rng = {};
    MachineState actual = MachineState::starved;  // what it does, shown idle when off shift
    bool off_shift = false;
  };

  engine::Process serve(Server& s);
  // Records what a server does, as idle when it waits outside working hours.
  void show(Server& s, MachineState state);
  // Marks the servers off shift and back at the calendar's boundaries.
  engine::Process follow_shifts();
  engine::Process calendar_failures(Server& s, std::size_t mode);
  // The working-time failure mode of server `s` that falls due first.
  static std::size_t first_due(const Server& s);
  // Processes `work` seconds with failures counted in working time; false if scrapped.
  engine::Process work_with_failures(Server& s, engine::Time work, bool& scrapped);
  // Down for `duration` once a technician, when the mode has a repair crew, is free.
  engine::Process repair(Server& s, engine::Time duration, std::size_t mode);
  engine::RandomStream& rng_of(Server& s, std::size_t mode) {
    return mode == 0 ? s.failure_rng : s.mode_rng[mode - 1];
  }

  engine::Simulation& sim_;
  Spec spec_;
  FlowStats& flow_;
  engine::Resource* operators_;
  std::vector<const BreakdownSpec*> modes_;  // `breakdowns`, then the failure modes
  std::vector<engine::Resource*> technicians_;
  bool calendar_clock_ = false;
  std::vector<Server> servers_;
  std::vector<std::size_t> attribute_at_;
  engine::Resource* setup_crew_;
  std::optional<std::size_t> setup_attribute_;
  std::optional<engine::RandomStream> attribute_rng_;
  engine::Process shift_follower_;
  engine::Store<Item>* in_ = nullptr;
  Outlet* out_ = nullptr;
  Outlet* failed_out_ = nullptr;  // where parts scrapped after a repair go; none: scrapped
  engine::Counter* failed_sent_ = nullptr;
  engine::Counter completed_;
  engine::Counter failures_;
};

inline Station::Spec::operator ComponentSpecPtr() const {
  return make_spec<Station>(*this);
}

}  // namespace cropline::models
