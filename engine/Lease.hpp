#pragma once

#include <utility>

namespace cropline::engine {

class Resource;
class Simulation;

// One unit of a Resource, held until the lease is destroyed or released: at the end of the
// scope that acquired it, also when an interrupt unwinds that scope.
class [[nodiscard]] Lease {
 public:
  Lease() = default;
  Lease(Resource& resource, Simulation& sim) : resource_(&resource), sim_(&sim) {}
  Lease(const Lease&) = delete;
  Lease& operator=(const Lease&) = delete;
  Lease(Lease&& o) noexcept : resource_(std::exchange(o.resource_, nullptr)), sim_(o.sim_) {}
  Lease& operator=(Lease&& o) noexcept {
    if (this != &o) {
      release();
      resource_ = std::exchange(o.resource_, nullptr);
      sim_ = o.sim_;
    }
    return *this;
  }
  ~Lease() { release(); }

  bool held() const { return resource_ != nullptr; }
  void release();

 private:
  Resource* resource_ = nullptr;
  Simulation* sim_ = nullptr;  // asked, not the resource, whether the run is being torn down
};

}  // namespace cropline::engine
