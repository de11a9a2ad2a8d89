#pragma once

#include <cstddef>
#include <string>

#include "engine/Store.hpp"
#include "models/equipment/Item.hpp"

namespace cropline::models {

// A first-in, first-out buffer between machines. The capacity counts the parts waiting in the
// buffer only, not a part in service on the machine before or after it.
class Buffer {
 public:
  static constexpr std::size_t unbounded = engine::Store<Item>::unbounded;

  struct Spec {
    std::string name;
    std::size_t capacity = unbounded;
  };

  Buffer(engine::Simulation& sim, Spec spec)
      : spec_(std::move(spec)), store_(sim, spec_.name, spec_.capacity) {}

  const std::string& name() const { return spec_.name; }
  engine::Store<Item>& store() { return store_; }

 private:
  Spec spec_;
  engine::Store<Item> store_;
};

}  // namespace cropline::models
