#pragma once

#include "engine/Distribution.hpp"
#include "engine/QuantityDistribution.hpp"
#include "models/equipment/BreakdownSpec.hpp"

namespace cropline::models::testing {

// Failures every Exp(mtbf) and repairs in Exp(mttr), in seconds: the memoryless case the
// theory the tests check against is written for.
inline BreakdownSpec exponential_breakdowns(double mtbf, double mttr, BreakdownSpec::Clock clock) {
  return BreakdownSpec{engine::TimeDistribution::canonical(engine::Distribution::exponential(mtbf)),
                       engine::TimeDistribution::canonical(engine::Distribution::exponential(mttr)),
                       clock};
}

}  // namespace cropline::models::testing
