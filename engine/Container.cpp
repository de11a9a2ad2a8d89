#include "engine/Container.hpp"

#include "engine/Simulation.hpp"

namespace cropline::engine {

Container::Container(Simulation& sim, std::string name, double capacity, double initial)
    : sim_(sim), name_(std::move(name)), capacity_(capacity), level_(initial) {
  if (!(capacity_ > 0)) {
    throw SimulationError(fmt::format("container '{}' needs a positive capacity", name_));
  }
  if (initial < 0 || initial > capacity_) {
    throw SimulationError(
        fmt::format("container '{}': initial level {} outside [0, {}]", name_, initial, capacity_));
  }
}

Container::Awaiter Container::put(double amount) {
  if (!(amount > 0) || amount > capacity_) {
    throw SimulationError(
        fmt::format("container '{}': cannot put {} (capacity {})", name_, amount, capacity_));
  }
  return Awaiter(*this, amount, true);
}

Container::Awaiter Container::get(double amount) {
  if (!(amount > 0) || amount > capacity_) {
    throw SimulationError(
        fmt::format("container '{}': cannot get {} (capacity {})", name_, amount, capacity_));
  }
  return Awaiter(*this, amount, false);
}

// After any change of level, serve the heads of both queues for as long as either can move.
void Container::settle() {
  for (bool moved = true; moved;) {
    moved = false;
    for (detail::IntrusiveList<Awaiter>* q : {&getters_, &putters_}) {
      Awaiter* head = q->front();
      if (head && head->try_now()) {
        q->remove(*head);
        head->grant();
        moved = true;
      }
    }
  }
}

bool Container::Awaiter::try_now() {
  if (put_) {
    if (c_.level_ + amount_ > c_.capacity_) return false;
    c_.level_ += amount_;
  } else {
    if (c_.level_ < amount_) return false;
    c_.level_ -= amount_;
  }
  return true;
}

bool Container::Awaiter::await_ready() {
  if (!queue().empty() || !try_now()) return false;
  c_.settle();
  return true;
}

bool Container::Awaiter::await_suspend(detail::ProcessPromise::Handle h) {
  return suspend(h, this, [&] { queue().push_back(*this); });
}

void Container::Awaiter::await_resume() {
  finish();
}

void Container::Awaiter::leave() {
  queue().remove(*this);
  // The head may have been holding back the requests behind it.
  c_.settle();
}

Container::Awaiter::~Awaiter() {
  if (linked() && !tearing_down()) queue().remove(*this);
}

}  // namespace cropline::engine
