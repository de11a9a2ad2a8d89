#include "engine/Condition.hpp"

#include "engine/Simulation.hpp"

namespace cropline::engine {

Condition::Condition(Simulation& sim, Mode mode, std::vector<Event> children)
    : EventState(sim), mode_(mode), children_(std::move(children)) {
  if (children_.empty()) throw SimulationError("a condition needs at least one event");
  links_ = std::make_unique<Link[]>(children_.size());
  for (std::size_t i = 0; i < children_.size(); ++i) {
    links_[i].owner = this;
    links_[i].index = i;
  }
  // Register on every child first, then count those already processed, so that the order of
  // evaluation is the order of the children.
  for (std::size_t i = 0; i < children_.size(); ++i) {
    if (children_[i].processed()) continue;
    children_[i].state()->add_waiter(links_[i]);
  }
  for (std::size_t i = 0; i < children_.size() && status() == Status::pending; ++i) {
    if (children_[i].processed()) evaluate(i, *children_[i].state());
  }
}

Condition::~Condition() {
  detach();
}

void Condition::detach() {
  for (std::size_t i = 0; i < children_.size(); ++i) {
    if (links_[i].linked()) children_[i].state()->remove_waiter(links_[i]);
  }
}

void Condition::on_child(EventWaiter& w, EventState& child) {
  auto& link = static_cast<Link&>(w);
  link.owner->evaluate(link.index, child);
}

void Condition::evaluate(std::size_t index, EventState& child) {
  if (status() != Status::pending) return;
  if (!child.ok()) {
    detach();
    fail(child.error());
    return;
  }
  ++done_;
  if (first_ == static_cast<std::size_t>(-1)) first_ = index;
  if (mode_ == Mode::any || done_ == children_.size()) {
    detach();
    succeed();
  }
}

namespace {
Event make(Condition::Mode mode, std::vector<Event> events) {
  if (events.empty()) throw SimulationError("a condition needs at least one event");
  Simulation& sim = events.front().state()->sim();
  return Event(new Condition(sim, mode, std::move(events)));
}
}  // namespace

Event any_of(std::vector<Event> events) {
  return make(Condition::Mode::any, std::move(events));
}
Event all_of(std::vector<Event> events) {
  return make(Condition::Mode::all, std::move(events));
}

}  // namespace cropline::engine
