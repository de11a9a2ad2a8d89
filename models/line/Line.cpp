#include "models/line/Line.hpp"

#include <fmt/format.h>

#include "models/equipment/MachineState.hpp"

namespace cropline::models {

struct Line::Parts {
  std::vector<std::unique_ptr<Source>> sources;
  std::vector<std::unique_ptr<Buffer>> buffers;
  std::vector<std::unique_ptr<Station>> stations;
  std::vector<std::unique_ptr<Sink>> sinks;
  std::vector<std::unique_ptr<Conveyor>> conveyors;
  std::vector<std::unique_ptr<CropCell>> cells;
  std::vector<std::unique_ptr<engine::Store<Item>>> handovers;
  std::vector<engine::Store<Item>*> input;  // by component index: where items for it go
};

Line::Line(engine::Simulation& sim, const LineSpec& spec)
    : sim_(sim), graph_(spec), parts_(std::make_unique<Parts>()) {
  Parts& p = *parts_;
  const std::size_t n = spec.components.size();
  p.input.assign(n, nullptr);
  std::vector<Source*> source_at(n, nullptr);
  std::vector<Station*> station_at(n, nullptr);
  std::vector<Conveyor*> conveyor_at(n, nullptr);
  std::vector<CropCell*> cell_at(n, nullptr);

  for (std::size_t i = 0; i < n; ++i) {
    const auto& c = spec.components[i];
    if (const auto* s = std::get_if<Source::Spec>(&c)) {
      p.sources.push_back(std::make_unique<Source>(sim, *s, flow_));
      source_at[i] = p.sources.back().get();
    } else if (const auto* b = std::get_if<Buffer::Spec>(&c)) {
      p.buffers.push_back(std::make_unique<Buffer>(sim, *b));
      p.input[i] = &p.buffers.back()->store();
    } else if (const auto* m = std::get_if<Station::Spec>(&c)) {
      Station::Spec with_shifts = *m;
      if (!with_shifts.shifts) with_shifts.shifts = spec.shifts;
      p.stations.push_back(std::make_unique<Station>(sim, std::move(with_shifts), flow_));
      station_at[i] = p.stations.back().get();
    } else if (const auto* k = std::get_if<Sink::Spec>(&c)) {
      p.sinks.push_back(std::make_unique<Sink>(sim, *k, flow_));
      p.input[i] = &p.sinks.back()->input();
    } else if (const auto* v = std::get_if<Conveyor::Spec>(&c)) {
      p.conveyors.push_back(std::make_unique<Conveyor>(sim, *v));
      conveyor_at[i] = p.conveyors.back().get();
    } else if (const auto* kh = std::get_if<KaleHarvester::Spec>(&c)) {
      p.cells.push_back(std::make_unique<KaleHarvester>(sim, *kh, flow_));
      cell_at[i] = p.cells.back().get();
    } else if (const auto* bp = std::get_if<BroccoliPicker::Spec>(&c)) {
      p.cells.push_back(std::make_unique<BroccoliPicker>(sim, *bp, flow_));
      cell_at[i] = p.cells.back().get();
    } else {
      p.cells.push_back(std::make_unique<SeedlingTransplanter>(
          sim, std::get<SeedlingTransplanter::Spec>(c), flow_));
      cell_at[i] = p.cells.back().get();
    }
  }
  // A station reads from its buffer when one feeds it, else from a hand-over position that
  // every upstream machine puts into.
  for (std::size_t i = 0; i < n; ++i) {
    if (!station_at[i] && !conveyor_at[i] && !cell_at[i]) continue;
    const std::vector<std::size_t> up = graph_.upstream(i);
    const bool from_buffer = up.size() == 1 && spec.components[up[0]].index() == 1;
    if (conveyor_at[i]) {
      if (from_buffer) conveyor_at[i]->feed_from(*p.input[up[0]]);
      p.input[i] = &conveyor_at[i]->input();
    } else if (from_buffer) {
      p.input[i] = p.input[up[0]];
    } else {
      p.handovers.push_back(std::make_unique<engine::Store<Item>>(
          sim, LineSpec::name_of(spec.components[i]) + "/in", 0));
      p.input[i] = p.handovers.back().get();
    }
  }
  for (std::size_t i = 0; i < n; ++i) {
    const std::optional<std::size_t> next = graph_.downstream(i);
    if (!next) continue;
    engine::Store<Item>& out = *p.input[*next];
    if (source_at[i]) source_at[i]->connect(out);
    if (station_at[i]) station_at[i]->connect(*p.input[i], out);
    if (conveyor_at[i]) conveyor_at[i]->connect(out);
    if (cell_at[i]) cell_at[i]->connect(*p.input[i], out);
  }
  for (auto& c : p.cells) c->start();
  for (auto& c : p.conveyors) c->start();
  for (auto& s : p.sinks) s->start();
  for (auto& s : p.stations) s->start();
  for (auto& s : p.sources) s->start();
}

Line::~Line() = default;

LineResult Line::run(const RunControl& control) {
  if (control.horizon.has_value() == control.items.has_value()) {
    throw std::invalid_argument("a run needs either a horizon or a number of items");
  }
  Parts& p = *parts_;
  const engine::Time warmup_end = sim_.now() + control.warmup;
  bool warm = control.warmup == engine::Time::zero();
  auto reset = [this, &p, &warm] {
    const engine::Time now = sim_.now();
    flow_.reset(now);
    for (auto& s : p.stations) s->reset(now);
    for (auto& c : p.cells) c->reset(now);
    for (auto& s : p.sources) s->states().reset(now);
    warm = true;
  };
  if (!warm) sim_.schedule(warmup_end, reset, engine::priority::late);

  if (control.horizon) {
    sim_.run_until(warmup_end + *control.horizon);
  } else {
    bool done = false;
    for (auto& s : p.sinks) {
      s->on_item([&] {
        if (warm && flow_.completed.value() >= *control.items) done = true;
      });
    }
    while (!done && sim_.step()) {
    }
    for (auto& s : p.sinks) s->on_item({});
    if (!done) {
      throw std::runtime_error(fmt::format("the line stopped after {} of {} items",
                                           flow_.completed.value(), *control.items));
    }
  }

  const engine::Time now = sim_.now();
  LineResult r;
  r.window_s = (now - warmup_end).to_seconds();
  r.completed = flow_.completed.value();
  r.scrapped = flow_.scrapped.value();
  r.throughput_per_h = r.window_s > 0 ? 3600.0 * static_cast<double>(r.completed) / r.window_s : 0;
  r.wip = flow_.wip.mean(now);
  r.time_in_system_s = flow_.time_in_system.mean();
  r.events = sim_.events_processed();
  for (auto& s : p.sources) {
    std::vector<double> shares;
    for (std::size_t k = 0; k < kMachineStateNames.size(); ++k) {
      shares.push_back(s->states().share(k, now));
    }
    r.machines.push_back({s->name(), shares});
  }
  for (auto& s : p.stations) r.machines.push_back({s->name(), s->state_shares(now)});
  for (auto& c : p.cells) r.machines.push_back({c->name(), c->state_shares(now)});
  r.attempts = flow_.attempts.value();
  r.good = flow_.good.value();
  for (const auto& [kind, count] : flow_.failures) r.failures[kind] = count.value();
  for (const auto& [name, tally] : flow_.quality) r.quality[name] = tally.mean();
  return r;
}

}  // namespace cropline::models
