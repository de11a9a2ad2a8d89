#pragma once

#include <cstddef>
#include <optional>
#include <string>

#include "engine/Store.hpp"
#include "engine/Trace.hpp"
#include "models/equipment/Item.hpp"
#include "models/line/ComponentKind.hpp"
#include "models/line/ComponentSpec.hpp"
#include "models/line/LineComponent.hpp"

namespace cropline::models {

// A first-in, first-out buffer between machines. The capacity counts the parts waiting in the
// buffer only, not a part in service on the machine before or after it.
class Buffer final : public LineComponent {
 public:
  static constexpr std::size_t unbounded = engine::Store<Item>::unbounded;

  struct Spec {
    std::string name;
    std::size_t capacity = unbounded;
    // The spec as a component of a line (LineSpec::components).
    operator ComponentSpecPtr() const;
  };
  static const ComponentKind& kind();
  static bool unlimited(const Spec& s) { return s.capacity == unbounded; }

  Buffer(engine::Simulation& sim, Spec spec)
      : spec_(std::move(spec)),
        store_(sim, spec_.name, spec_.capacity),
        content_(sim.now()),
        full_(sim.now()),
        empty_(sim.now(), 1.0) {
    store_.observe(&content_, &full_, &empty_);
    if (engine::Trace* t = sim.trace()) t->record(sim.now(), sim.now(), spec_.name, "level", 0);
  }

  const std::string& name() const override { return spec_.name; }
  engine::Store<Item>* own_input() override { return &store_; }
  engine::Store<Item>& store() { return store_; }
  void reset(engine::Time now) override {
    content_.reset(now);
    full_.reset(now);
    empty_.reset(now);
  }
  std::optional<LineResult::Content> content(engine::Time now) const override {
    return LineResult::Content{content_.mean(now), content_.max(), full_.mean(now),
                               empty_.mean(now)};
  }

 private:
  Spec spec_;
  engine::Store<Item> store_;
  engine::TimeWeighted content_, full_, empty_;
};

inline Buffer::Spec::operator ComponentSpecPtr() const {
  return make_spec<Buffer>(*this);
}

}  // namespace cropline::models
