#include "models/equipment/Source.hpp"

#include <fmt/format.h>

#include "engine/RunawayError.hpp"
#include "models/equipment/MachineState.hpp"
#include "models/line/Limits.hpp"
#include "models/line/LineContext.hpp"
#include "models/line/LineSpec.hpp"
#include "models/line/ParameterReader.hpp"

namespace cropline::models {
namespace {

using Need = ParameterReader::Need;

ComponentSpecPtr read_source(std::string name, ParameterReader& r) {
  Source::Spec s{std::move(name), Source::Mode::saturated, {}, {}, {}};
  const bool has_ia = r.has("interarrival");
  const bool has_schedule = r.has("schedule");
  const bool saturated = r.boolean("saturated", Need::optional).value_or(false);
  if (int(has_ia) + int(has_schedule) + int(saturated) != 1) {
    r.error_here(fmt::format(
        "{} needs exactly one of 'interarrival', 'schedule' or 'saturated = true'", r.context()));
  }
  if (has_ia) {
    s.mode = Source::Mode::interarrival;
    s.interarrival = r.distribution<engine::Dimension::time>("interarrival", Need::required);
  }
  if (has_schedule) {
    s.mode = Source::Mode::schedule;
    if (auto times = r.times("schedule", Need::required)) {
      for (std::size_t i = 1; i < times->size(); ++i) {
        if ((*times)[i] < (*times)[i - 1]) {
          r.error_at_element(
              "schedule", i,
              fmt::format("'schedule' of {} must be in ascending order", r.context()));
        }
      }
      s.schedule = std::move(*times);
    }
  }
  if (auto lim = r.integer("limit", Need::optional, 1, INT64_MAX)) s.limit = std::uint64_t(*lim);
  if (auto u = r.integer("units", Need::optional, 1, Limits::kUnits)) s.units = std::uint32_t(*u);
  if (auto a = AttributeDraw::read(r)) s.attributes = std::move(*a);
  if (r.failed()) return nullptr;
  return make_spec<Source>(std::move(s));
}

std::unique_ptr<LineComponent> build_source(const ComponentSpec& spec, LineContext& c) {
  const auto& s = *LineSpec::get<Source>(spec);
  return std::make_unique<Source>(c.sim, s, c.flow, c.attributes_of(s.attributes),
                                  c.calendar_of(s.name));
}

}  // namespace

const ComponentKind& Source::kind() {
  static const ComponentKind k{
      "source", "where items enter: by interarrival distribution, at scheduled times, or saturated",
      Role::source, &read_source, &build_source};
  return k;
}

Source::Source(engine::Simulation& sim, Spec spec, FlowStats& flow,
               std::vector<std::size_t> attributes, std::optional<ShiftCalendar> hours)
    : sim_(sim),
      spec_(std::move(spec)),
      flow_(flow),
      rng_(sim.random_stream(spec_.name)),
      attribute_at_(std::move(attributes)),
      hours_(std::move(hours)),
      states_(machine_state_names(), MachineState::busy, sim.now()) {
  // Its own stream, so that giving items attributes changes no other draw.
  if (!spec_.attributes.empty())
    attribute_rng_.emplace(sim.random_stream("attributes/" + spec_.name));
  states_.trace_as(sim.trace(), spec_.name, sim.now());
}

void Source::start() {
  process_ = run();
  sim_.start(process_, spec_.name);
}

std::optional<std::vector<double>> Source::state_shares(engine::Time now) const {
  return states_.shares(now);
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
    if (hours_ && !hours_->working(sim_.now())) {
      states_.set(sim_.now(), MachineState::idle);
      co_await sim_.delay(hours_->next_start(sim_.now()) - sim_.now());
    }
    // An item enters the line when the next component takes it: a saturated source's waiting
    // part, or an arrival held back by a full buffer, is not yet work in process.
    states_.set(sim_.now(), MachineState::blocked);
    next_ = Item{0, engine::Time::zero(), spec_.units, {}, 0};
    for (std::size_t a = 0; a < spec_.attributes.size(); ++a) {
      next_.attributes[attribute_at_[a]] = spec_.attributes[a].draw(*attribute_rng_);
    }
    // Capturing `this` alone keeps the function small enough not to allocate per item.
    co_await out_->put_made(next_, [this](Item& item) {
      flow_.add_wip(sim_.now(), 1);
      made_.add();
      item.id = flow_.next_id++;
      item.created = sim_.now();
    });
    if (flow_.wip.current() > double(Limits::kWorkInProcess)) [[unlikely]] {
      throw engine::RunawayError(fmt::format(
          "source '{}' floods the line: {} items in process at {} (cropline stops a run at "
          "{}); give it a slower interarrival or a limit, or the line more capacity",
          spec_.name, flow_.wip.current(), sim_.now(), Limits::kWorkInProcess));
    }
  }
  states_.set(sim_.now(), MachineState::idle);
}

}  // namespace cropline::models
