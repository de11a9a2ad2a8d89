#include "models/equipment/Source.hpp"

#include "models/equipment/MachineState.hpp"

namespace cropline::models {

Source::Source(engine::Simulation& sim, Spec spec, FlowStats& flow)
    : sim_(sim),
      spec_(std::move(spec)),
      flow_(flow),
      rng_(sim.random_stream(spec_.name)),
      states_(machine_state_names(), MachineState::busy, sim.now()) {}

void Source::start() {
  process_ = run();
  sim_.start(process_, spec_.name);
}

engine::Process Source::run() {
  std::size_t next_scheduled = 0;
  for (std::uint64_t n = 0; !spec_.limit || n < *spec_.limit; ++n) {
    states_.set(sim_.now(), MachineState::busy);
    if (spec_.mode == Mode::interarrival) {
      co_await sim_.delay(spec_.interarrival->sample_time(rng_));
    } else if (spec_.mode == Mode::schedule) {
      if (next_scheduled == spec_.schedule.size()) break;
      const engine::Time at = spec_.schedule[next_scheduled++];
      if (at > sim_.now()) co_await sim_.delay(at - sim_.now());
    }
    // An item enters the line when the next component takes it: a saturated source's waiting
    // part, or an arrival held back by a full buffer, is not yet work in process.
    states_.set(sim_.now(), MachineState::blocked);
    co_await out_->put_made([this] {
      flow_.wip.add(sim_.now(), 1);
      return Item{flow_.next_id++, sim_.now()};
    });
  }
  states_.set(sim_.now(), MachineState::idle);
}

}  // namespace cropline::models
