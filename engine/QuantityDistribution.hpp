#pragma once

#include <utility>

#include "engine/Distribution.hpp"
#include "engine/Quantity.hpp"
#include "engine/Time.hpp"

namespace cropline::engine {

// A distribution of a quantity of dimension D (ball diameters, stalk masses, process times).
// It keeps the unit it was given in, so that a model asking for the unit it computes in gets
// the distribution unchanged when the units agree, and one change of scale otherwise.
template <Dimension D>
class QuantityDistribution {
 public:
  // A distribution in the canonical unit of D (what a scenario gives, after conversion).
  static QuantityDistribution canonical(Distribution d) { return {std::move(d), 1.0}; }
  // A distribution written in a unit of which `per_canonical` make one canonical unit
  // (1000 for millimetres of a length).
  static QuantityDistribution in_units(Distribution d, double per_canonical) {
    return {std::move(d), per_canonical};
  }

  // The distribution in the unit of which `per_canonical` make one canonical unit.
  Distribution in(double per_canonical) const {
    return per_canonical == per_canonical_ ? d_ : d_.scaled(per_canonical / per_canonical_);
  }
  Distribution canonical() const { return in(1.0); }
  // A draw in the canonical unit.
  double sample(RandomStream& rng) const {
    return per_canonical_ == 1.0 ? d_.sample(rng) : d_.sample(rng) / per_canonical_;
  }
  Time sample_time(RandomStream& rng) const requires(D == Dimension::time) {
    return per_canonical_ == 1.0 ? d_.sample_time(rng)
                                 : Time::drawn_seconds(d_.sample(rng) / per_canonical_);
  }
  // Support in the canonical unit.
  double min() const { return d_.min() / per_canonical_; }
  double max() const { return d_.max() / per_canonical_; }
  std::string describe() const { return d_.describe(); }

 private:
  QuantityDistribution(Distribution d, double per_canonical)
      : d_(std::move(d)), per_canonical_(per_canonical) {}
  Distribution d_;
  double per_canonical_;
};

using TimeDistribution = QuantityDistribution<Dimension::time>;
using LengthDistribution = QuantityDistribution<Dimension::length>;
using MassDistribution = QuantityDistribution<Dimension::mass>;

// A distribution of durations written in seconds.
inline TimeDistribution in_seconds(Distribution d) {
  return TimeDistribution::canonical(std::move(d));
}

}  // namespace cropline::engine
