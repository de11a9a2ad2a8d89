#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "engine/RandomStream.hpp"
#include "engine/Resource.hpp"
#include "engine/StateTimer.hpp"
#include "engine/Store.hpp"
#include "engine/Tokens.hpp"
#include "engine/detail/Ring.hpp"
#include "models/cells/CropCell.hpp"
#include "models/cells/WorkcellPlan.hpp"
#include "models/cells/WorkcellSpec.hpp"
#include "models/cells/WorkcellStep.hpp"
#include "models/line/ComponentKind.hpp"
#include "models/line/ComponentSpec.hpp"

namespace cropline::models {

// A workcell built from its description (WorkcellSpec): one process per resource, each
// performing its operations of the plan in order, forever. A wait between operations is a
// count of tokens that the awaited operation gives one to as it ends and the waiting one
// takes one from as it starts, holding at the start as many as the plan cycles it reaches
// back: the timed event graph's tokens, so that run deterministic the cell follows its graph
// exactly.
class Workcell final : public CropCell {
 public:
  using Spec = WorkcellSpec;
  static const ComponentKind& kind();
  // The most items one operation takes, decides or delivers at once (a head's slots).
  static constexpr std::int64_t kMaxItemsAtOnce = 64;

  Workcell(LineContext& context, Spec spec);
  const WorkcellPlan& plan() const { return plan_; }
  // The cell's own row is its first resource's: every resource takes from the cell's input,
  // so the crop cell's own timer would mix them.
  std::optional<std::vector<double>> state_shares(engine::Time now) const override;
  std::vector<LineResult::Machine> part_states(engine::Time now) const override;
  void reset(engine::Time now) override;

 private:
  engine::Process run() override;
  engine::Process perform(std::size_t resource);

  Spec spec_;
  WorkcellPlan plan_;
  // Each resource's steps, shared with the line's other cells whose steps are the same.
  std::shared_ptr<const WorkcellSteps> steps_;
  // A step's duration: its constant, or a draw from its operation's stream.
  engine::Time draw(const WorkcellStep& st) {
    if (st.constant) return st.fixed;
    const WorkcellSpec::Operation& op = spec_.operations[st.operation];
    return (st.shift ? op.shift : op.duration).sample_time(*durations_[st.operation]);
  }
  // One counter of the plan's waits (WorkcellPlan::counters): its tokens, and for a wait with
  // a lag the times from which its tokens may be used, oldest first, and the lag. A cache line
  // each, side by side, so that a farm of cells keeps them in the cache.
  struct alignas(64) Wait {
    bool lagged() const { return lag > engine::Time::zero(); }
    engine::Tokens tokens;
    engine::detail::Ring<engine::Time> ready;  // only when lagged
    engine::Time lag;
  };
  static_assert(sizeof(Wait) == 64);
  std::unique_ptr<Wait[]> waits_;  // per counter, in one block
  std::vector<Wait*> wait_refs_;   // as the steps read them
  // Items taken and not yet delivered, oldest first; a delivery that finds none waits for the
  // next take on `arrived_`, which takes give to only while someone waits.
  engine::detail::Ring<Item> held_;
  engine::Tokens arrived_;
  std::vector<std::optional<engine::RandomStream>> durations_;  // per operation that draws
  std::vector<std::string> shift_names_;                        // per operation, as traced
  std::vector<std::string> resource_names_;  // per resource: the cell's name/the resource's
  std::vector<engine::Process> processes_;
  // The crop model, and the outcomes decided for items not yet delivered, oldest first.
  std::optional<KaleCrop> kale_;
  std::optional<BroccoliCrop> broccoli_;
  std::optional<SeedlingCrop> seedling_;
  engine::RandomStream plants_, outcomes_;
  // An item's outcome: 0 for a good item, else 1 + its failure kind; and for a good broccoli
  // head, whether it was damaged (the "lossless" quality outcome).
  struct Verdict {
    std::uint32_t failure = 0;
    bool damaged = false;
  };
  engine::detail::Ring<Verdict> verdicts_;  // never shrinks: a cycle allocates nothing
  // Per resource: the outcomes its operation under way decided, one per item it handles.
  std::vector<std::array<Verdict, kMaxItemsAtOnce>> decided_;
  // One failure mode of a resource: its failure and repair streams, the crew repairing it (if
  // it needs one), and when it next falls due: the working time left to it, or in calendar time
  // its date.
  struct FailureMode {
    const BreakdownSpec* spec;
    engine::RandomStream failures, repairs;
    engine::Resource* technicians;
    engine::Time until_failure, failure_at;
  };
  std::vector<std::vector<FailureMode>> modes_;  // per resource; empty for one that does not fail
  // Failures in calendar time, per resource: whether it has them, until when a failure that
  // found it waiting keeps it down, whether an operation is at work (and meets the failures
  // itself), and the state it would be in but for such a failure.
  std::vector<bool> calendar_, working_;
  std::vector<engine::Time> down_until_;
  // Its working hours (`calendar`, `maintenance`); none: always. Off them, what a resource
  // waits for (an item, room) shows as idle: the state it would show on shift is kept.
  std::optional<ShiftCalendar> hours_;
  bool off_shift_ = false;
  // Where in an item the cell writes its outcome (`outcome_attribute`); none: nowhere.
  std::optional<std::size_t> outcome_at_;
  std::vector<std::size_t> on_shift_;
  // Marks the cell off shift and back at its calendar's boundaries.
  void follow_hours();
  std::vector<std::size_t> wanted_;
  // Meets the next calendar failure of mode `m` of resource `r` if it finds the resource
  // waiting.
  void watch(std::size_t r, std::size_t m);
  // The failure mode of resource `r` that falls due first, on its clock.
  std::size_t first_due(std::size_t r) const;
  // The failure mode of resource `resource` that falls due first, and the time to it: the
  // work left to it, or in calendar time what is left to its date.
  FailureMode& due_mode(std::size_t resource);
  engine::Time to_failure(std::size_t resource, const FailureMode& mode) const;
  // The operation of `left` from now, stopped by each failure that falls within it.
  engine::Process work_through_failures(std::size_t resource, engine::Time& left);
  // Resource `resource` shows state `s`, or failed while a calendar failure keeps it down.
  void show(std::size_t resource, std::size_t s);
  // Each resource's own state: busy, failed, starved (waiting for an item or for another
  // resource), blocked (waiting to deliver).
  std::vector<engine::StateTimer> resource_states_;
  bool decides_ = false;  // whether any operation decides outcomes

  // An item's outcome from the crop model, tried up to 1 + `retries` times (the last try's
  // outcome); returns the rounds it took.
  // A failed item in the trace, for a replay; out of the resources' loop, which runs often.
  [[gnu::noinline]] void trace_failure(const std::string& who, std::size_t kind,
                                       std::uint64_t item);
  std::uint32_t decide(std::uint32_t retries, Verdict& verdict);
};

}  // namespace cropline::models
