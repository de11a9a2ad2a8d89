#include "models/equipment/Sink.hpp"

#include "engine/Trace.hpp"
#include "models/line/LineContext.hpp"
#include "models/line/LineSpec.hpp"
#include "models/line/ParameterReader.hpp"

namespace cropline::models {
namespace {

ComponentSpecPtr read_sink(std::string name, ParameterReader& r) {
  Sink::Spec s{std::move(name)};
  s.scrap = r.boolean("scrap", ParameterReader::Need::optional).value_or(false);
  if (r.failed()) return nullptr;
  return make_spec<Sink>(std::move(s));
}

std::unique_ptr<LineComponent> build_sink(const ComponentSpec& spec, LineContext& c) {
  return std::make_unique<Sink>(c.sim, *LineSpec::get<Sink>(spec), c.flow);
}

}  // namespace

const ComponentKind& Sink::kind() {
  static const ComponentKind k{"sink", "where items leave the line; records time in system",
                               Role::sink, &read_sink, &build_sink};
  return k;
}

Sink::Sink(engine::Simulation& sim, Spec spec, FlowStats& flow)
    : sim_(sim), spec_(std::move(spec)), flow_(flow), in_(sim, spec_.name, 0) {}

void Sink::start() {
  process_ = run();
  sim_.start(process_, spec_.name);
}

engine::Process Sink::run() {
  for (;;) {
    const Item item = co_await in_.get();
    flow_.add_wip(sim_.now(), -1);
    if (spec_.scrap) {
      flow_.scrapped.add();
    } else {
      flow_.time_in_system.add((sim_.now() - item.created).to_seconds());
      flow_.completed.add();
      flow_.units_completed.add(item.units);
      if (item.reworked) flow_.reworked.add();
      for (std::size_t a = 0; a < flow_.classes.size(); ++a) {
        flow_.classes[a][item.attributes[a]].add();
      }
    }
    received_.add();
    if (engine::Trace* t = sim_.trace())
      t->record(sim_.now(), sim_.now(), spec_.name, "out", item.id);
    if (on_item_) on_item_();
  }
}

}  // namespace cropline::models
