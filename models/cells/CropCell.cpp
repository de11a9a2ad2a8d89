#include "models/cells/CropCell.hpp"

#include "engine/Trace.hpp"
#include "models/equipment/MachineState.hpp"

namespace cropline::models {

CropCell::CropCell(LineContext& context, std::string name)
    : sim_(context.sim),
      name_(std::move(name)),
      flow_(context.flow),
      ideal_(context.options.deterministic),
      states_(machine_state_names(), MachineState::starved, context.sim.now()) {}

void CropCell::start() {
  process_ = run();
  sim_.start(process_, name_);
}

std::optional<std::vector<double>> CropCell::state_shares(engine::Time now) const {
  return states_.shares(now);
}

engine::Store<Item>::GetAwaiter CropCell::take() {
  set_state(MachineState::starved);
  return in_->get();
}

void CropCell::count_failure(std::size_t index, bool goes_on) {
  failures_[index]->add();
  if (failed_sent_ != nullptr) failed_sent_->add();
  if (goes_on) return;
  // Left in place (in its hole, for a later pass), it leaves the line but is not scrapped.
  if (failed_sent_ == nullptr) flow_.scrapped.add();
  flow_.add_wip(sim_.now(), -1);
}

// The flow's maps hold their entries where they are: the pointers stay valid for the run.
void CropCell::declare_failures(std::span<const char* const> kinds) {
  for (const char* k : kinds) {
    failures_.push_back(&flow_.failures[k]);
    failure_names_.push_back(k);
  }
}

void CropCell::declare_quality(std::span<const char* const> names) {
  for (const char* n : names) quality_.push_back(&flow_.quality[n]);
}

void CropCell::record_trace(const std::string& resource, engine::Time start, const char* activity,
                            std::uint64_t item) {
  sim_.trace()->record(start, sim_.now(), resource, activity, item);
}

}  // namespace cropline::models
