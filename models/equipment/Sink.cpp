#include "models/equipment/Sink.hpp"

namespace cropline::models {

Sink::Sink(engine::Simulation& sim, Spec spec, FlowStats& flow)
    : sim_(sim), spec_(std::move(spec)), flow_(flow), in_(sim, spec_.name, 0) {}

void Sink::start() {
  process_ = run();
  sim_.start(process_, spec_.name);
}

engine::Process Sink::run() {
  for (;;) {
    const Item item = co_await in_.get();
    flow_.wip.add(sim_.now(), -1);
    flow_.time_in_system.add((sim_.now() - item.created).to_seconds());
    flow_.completed.add();
    if (on_item_) on_item_();
  }
}

}  // namespace cropline::models
