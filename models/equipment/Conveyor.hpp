#pragma once

#include <cstddef>
#include <string>

#include "engine/Container.hpp"
#include "engine/Quantity.hpp"
#include "engine/Resource.hpp"
#include "engine/Simulation.hpp"
#include "engine/StateTimer.hpp"
#include "engine/Store.hpp"
#include "engine/TimeWeighted.hpp"
#include "models/equipment/BreakdownSpec.hpp"
#include "models/equipment/Item.hpp"
#include "models/equipment/ShiftCalendar.hpp"
#include "models/line/ComponentKind.hpp"
#include "models/line/ComponentSpec.hpp"
#include "models/line/LineComponent.hpp"

namespace cropline::models {

// A conveyor of a given length, speed and pitch (the least spacing of items on it); it holds
// floor(length / pitch) items.
// - accumulating belt: items travel length / speed; one that cannot leave waits at the end
//   while the belt runs on under it, and those behind close up to one pitch;
// - non-accumulating belt: the belt stops while the item at the end cannot leave, and with it
//   every item on it, and no item can be placed;
// - indexing chain with pushers: moves every item one pitch per index, each index taking
//   index_time; it indexes whenever it holds an item, and an index pushes the item in the
//   last position off the end, waiting until the next component takes it.
class Conveyor final : public LineComponent {
 public:
  enum class Kind { accumulating, non_accumulating, indexing };
  struct Spec {
    std::string name;
    Kind kind = Kind::accumulating;
    engine::Length length = engine::units::m(1.0);
    engine::Speed speed = engine::units::m_per_s(0.1);  // belts only
    engine::Length pitch = engine::units::m(0.1);
    engine::Time index_time;  // indexing chains only
    // Failures of the drive, counted in calendar time: the conveyor stops, with every item on
    // it, until the repair's end.
    std::optional<BreakdownSpec> breakdowns = {};
    // Further failure modes ([[component.failure_mode]]), each on its own calendar-time clock.
    std::vector<BreakdownSpec> failure_modes = {};
    // The spec as a component of a line (LineSpec::components).
    operator ComponentSpecPtr() const;
  };
  static const ComponentKind& kind();

  // `calendar`: its working hours (it stands still outside them); `technicians`: the crew of
  // each failure mode (`breakdowns` first) that names a repair crew, nullptr for one that does
  // not.
  Conveyor(engine::Simulation& sim, Spec spec, std::optional<ShiftCalendar> calendar = {},
           std::vector<engine::Resource*> technicians = {});

  static std::size_t capacity_of(const Spec& spec);
  std::size_t capacity() const { return capacity_; }
  // Time an item needs from entry to exit on a free conveyor.
  engine::Time transit_time() const;

  // Where items for the conveyor go: its own loading position, unless a buffer feeds it.
  engine::Store<Item>& input() { return *in_; }
  void feed_from(engine::Store<Item>& buffer) { in_ = &buffer; }
  engine::Store<Item>* own_input() override { return &entry_; }
  void take_from(engine::Store<Item>& in) override { in_ = &in; }
  void send_to(Outlet& out) override { out_ = &out; }
  std::optional<int> start_order() const override { return 1; }
  void start() override;
  const std::string& name() const override { return spec_.name; }
  // Items aboard, from loading to handing over at the end: time-average, most, shares of the
  // time full and empty.
  void reset(engine::Time now) override {
    content_.reset(now);
    full_.reset(now);
    empty_.reset(now);
    if (states_) states_->reset(now);
  }
  std::optional<LineResult::Content> content(engine::Time now) const override {
    return LineResult::Content{content_.mean(now), content_.max(), full_.mean(now),
                               empty_.mean(now)};
  }
  // A conveyor that breaks down or follows a calendar has a row of the machine table: failed,
  // idle (off its calendar) or busy (free to run).
  std::optional<std::vector<double>> state_shares(engine::Time now) const override;

 private:
  void count_aboard(engine::Time now, int delta) {
    content_.add(now, delta);
    full_.set(now, content_.current() >= static_cast<double>(capacity_) ? 1.0 : 0.0);
    empty_.set(now, content_.current() == 0 ? 1.0 : 0.0);
  }

  struct Carried {
    Item item;
    double exit_at;  // belt position (m) or index count at which the item reaches the end
    engine::Time entered;
  };

  engine::Process load_belt();
  engine::Process unload_belt();
  engine::Process run_chain();
  // Belt position in metres: it advances only while the belt runs.
  double belt_position() const;
  // Stops the belt for one more reason (its end blocked, off shift, failed), or lifts one;
  // it runs when no reason holds.
  void set_running(bool running);
  // Waits until nothing holds the conveyor still.
  engine::Process wait_until_running();
  engine::Process follow_calendar();
  engine::Process fail_and_repair(std::size_t mode);
  void show(std::size_t state);
  // What the belt, running, takes to carry to `position`: zero once it is there. The loader
  // and the unloader wait in their own loops, not in a sub-process: a frame, a start and a
  // join for every item cost more than the wait itself. (A time, not an optional one: GCC
  // returns an optional through memory, written a byte and read a word, which stalls.)
  engine::Time belt_wait(double position) const;

  engine::Simulation& sim_;
  Spec spec_;
  std::size_t capacity_;
  engine::Store<Item> entry_;
  engine::Store<Item>* in_ = &entry_;
  engine::Store<Carried> carried_;
  engine::Container free_;
  Outlet* out_ = nullptr;
  engine::TimeWeighted content_, full_, empty_{engine::Time::zero(), 1.0};
  bool running_ = true;
  int stops_ = 0;  // reasons it stands still
  std::optional<ShiftCalendar> calendar_;
  std::vector<engine::Resource*> technicians_;
  std::optional<engine::StateTimer> states_;
  std::vector<const BreakdownSpec*> modes_;        // `breakdowns`, then the failure modes
  std::vector<engine::RandomStream> failure_rng_;  // one per mode
  bool off_shift_ = false;
  int failed_ = 0;  // modes under repair
  engine::Process calendar_follower_;
  std::vector<engine::Process> breakdowns_;
  double position_at_change_ = 0;
  engine::Time changed_at_;
  double last_entry_ = -1e300;
  engine::Time last_exit_ = engine::Time::seconds(-1e9);
  engine::Event restarted_;
  engine::Process loader_, unloader_;
};

inline Conveyor::Spec::operator ComponentSpecPtr() const {
  return make_spec<Conveyor>(*this);
}

}  // namespace cropline::models
