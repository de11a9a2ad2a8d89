#pragma once

#include <span>
#include <string>
#include <vector>

#include "engine/Simulation.hpp"
#include "engine/StateTimer.hpp"
#include "engine/Store.hpp"
#include "models/equipment/FlowStats.hpp"
#include "models/equipment/Item.hpp"
#include "models/line/LineComponent.hpp"
#include "models/line/LineContext.hpp"

namespace cropline::models {

// What the three harvesting and transplanting cells share: a place in a line (an input of
// plants, an output of good items), a state timer, and the bookkeeping of attempts, good
// items, failures by kind and quality outcomes. Each cell writes its own work cycle.
class CropCell : public LineComponent {
 public:
  CropCell(LineContext& context, std::string name);
  CropCell(const CropCell&) = delete;
  CropCell& operator=(const CropCell&) = delete;

  void take_from(engine::Store<Item>& in) override { in_ = &in; }
  void send_to(Outlet& out) override { out_ = &out; }
  void send_failures_to(Outlet* out, engine::Counter& sent) override {
    failed_out_ = out;
    failed_sent_ = &sent;
  }
  std::optional<int> start_order() const override { return 0; }
  void start() override;
  const std::string& name() const override { return name_; }
  std::optional<std::vector<double>> state_shares(engine::Time now) const override;
  void reset(engine::Time now) override { states_.reset(now); }

 protected:
  virtual engine::Process run() = 0;

  // A plant taken from the input (starved meanwhile).
  engine::Store<Item>::GetAwaiter take();
  void set_state(std::size_t state) { states_.set(sim_.now(), state); }
  // Outcome bookkeeping: a failed attempt leaves the flow; a good one is to be delivered.
  void count_attempt() { flow_.attempt(sim_.now()); }
  // A failure of the kind at `index` among those declared.
  // A failed item of the kind at `index`; scrapped where it fails, unless it goes on (to a
  // reject bin or a rework station), when it is still in process.
  void count_failure(std::size_t index, bool goes_on = false);
  const char* failure_name(std::size_t index) const { return failure_names_[index]; }
  void count_good() { flow_.good.add(); }
  // A quality outcome of the kind at `index` among those declared.
  void record_quality(std::size_t index, double value) { quality_[index]->add(value); }
  // Declares the failure kinds and quality outcomes up front, so that a kind that never occurs
  // still reports 0, and counting one is an index, not a lookup by name.
  void declare_failures(std::span<const char* const> kinds);
  void declare_quality(std::span<const char* const> names);
  void trace(engine::Time start, const char* activity, std::uint64_t item) {
    trace(name_, start, activity, item);
  }
  // The check inline, the recording not: most runs trace nothing.
  void trace(const std::string& resource, engine::Time start, const char* activity,
             std::uint64_t item) {
    if (sim_.trace()) record_trace(resource, start, activity, item);
  }
  void record_trace(const std::string& resource, engine::Time start, const char* activity,
                    std::uint64_t item);

  engine::Simulation& sim_;
  std::string name_;
  FlowStats& flow_;
  // Every attempt succeeds (a deterministic run).
  bool ideal_;
  engine::StateTimer states_;
  engine::Store<Item>* in_ = nullptr;
  Outlet* out_ = nullptr;
  Outlet* failed_out_ = nullptr;            // where failed items go; none: scrapped where they fail
  engine::Counter* failed_sent_ = nullptr;  // counts them; set with no outlet: left in place

 private:
  std::vector<engine::Counter*> failures_;
  std::vector<const char*> failure_names_;
  std::vector<engine::Tally*> quality_;
  engine::Process process_;
};

}  // namespace cropline::models
