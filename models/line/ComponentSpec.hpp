#pragma once

#include <memory>
#include <string>

namespace cropline::models {

struct ComponentKind;

// One component of a line as data, whatever its kind. The kind's own Spec (Station::Spec,
// Conveyor::Spec, ...) sits inside a SpecOf<Component>; LineSpec::get<Component> reads it back.
class ComponentSpec {
 public:
  virtual ~ComponentSpec() = default;
  virtual const ComponentKind& kind() const = 0;
  virtual const std::string& name() const = 0;
  // A buffer that takes any number of items.
  virtual bool unbounded() const { return false; }
  // A source that never stops and never waits.
  virtual bool endless() const { return false; }
};

using ComponentSpecPtr = std::shared_ptr<const ComponentSpec>;

// The holder of a component's own Spec. Specs are shared, not copied, between the scenarios
// of a sweep: they never change once read.
template <class Component>
class SpecOf final : public ComponentSpec {
 public:
  explicit SpecOf(typename Component::Spec spec) : spec_(std::move(spec)) {}
  const ComponentKind& kind() const override { return Component::kind(); }
  const std::string& name() const override { return spec_.name; }
  bool unbounded() const override {
    if constexpr (requires { Component::unlimited(spec_); }) return Component::unlimited(spec_);
    return false;
  }
  bool endless() const override {
    if constexpr (requires { Component::endless(spec_); }) return Component::endless(spec_);
    return false;
  }
  const typename Component::Spec& spec() const { return spec_; }

 private:
  typename Component::Spec spec_;
};

template <class Component>
ComponentSpecPtr make_spec(typename Component::Spec spec) {
  return std::make_shared<const SpecOf<Component>>(std::move(spec));
}

}  // namespace cropline::models
