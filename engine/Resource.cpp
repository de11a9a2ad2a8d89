#include "engine/Resource.hpp"

#include "engine/Simulation.hpp"
#include "engine/detail/Kernel.hpp"

namespace cropline::engine {

Resource::Resource(Simulation& sim, std::string name, std::size_t capacity, Discipline discipline)
    : sim_(sim), name_(std::move(name)), capacity_(capacity), discipline_(discipline) {
  if (capacity_ == 0) {
    throw SimulationError(fmt::format("resource '{}' needs a capacity of at least 1", name_));
  }
}

void Resource::release() {
  if (in_use_ == 0) {
    throw SimulationError(fmt::format("resource '{}' released more often than acquired", name_));
  }
  --in_use_;
  grant();
  changed();
}

void Resource::observe(TimeWeighted* in_use) {
  observed_ = in_use;
  changed();
}

void Resource::changed() {
  if (observed_ != nullptr) observed_->set(sim_.now(), static_cast<double>(in_use_));
}

void Resource::grant() {
  while (in_use_ < capacity_ && !queue_.empty()) {
    AcquireAwaiter* a = queue_.pop_front();
    ++in_use_;
    a->grant();
  }
}

bool Resource::AcquireAwaiter::await_ready() noexcept {
  if (resource_.in_use_ < resource_.capacity_ && resource_.queue_.empty()) {
    ++resource_.in_use_;
    resource_.changed();
    return true;
  }
  return false;
}

bool Resource::AcquireAwaiter::await_suspend(detail::ProcessPromise::Handle h) {
  return suspend(h, this, [&] {
    AcquireAwaiter* pos = nullptr;
    if (resource_.discipline_ == Discipline::priority) {
      for (pos = resource_.queue_.front(); pos && pos->priority_ <= priority_;
           pos = resource_.queue_.next(*pos)) {
      }
    }
    resource_.queue_.insert_before(pos, *this);
  });
}

Lease Resource::AcquireAwaiter::await_resume() {
  finish();
  return Lease(resource_, resource_.sim_);
}

Resource::AcquireAwaiter::~AcquireAwaiter() {
  if (linked() && !tearing_down()) resource_.queue_.remove(*this);
}

void Lease::release() {
  if (resource_ == nullptr) return;
  Resource* r = std::exchange(resource_, nullptr);
  if (!detail::Kernel::tearing_down(*sim_)) r->release();
}

}  // namespace cropline::engine
