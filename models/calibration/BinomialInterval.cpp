#include "models/calibration/BinomialInterval.hpp"

#include <stdexcept>

#include <fmt/format.h>

#include "engine/Quantiles.hpp"

namespace cropline::models {

BinomialInterval BinomialInterval::clopper_pearson(double s, double n, double level) {
  if (!(n > 0) || s < 0 || s > n) {
    throw std::invalid_argument(
        fmt::format("binomial interval needs 0 <= s <= n, n > 0; got {} of {}", s, n));
  }
  const double alpha = 1 - level;
  BinomialInterval ci;
  if (s > 0) ci.lower = engine::Quantiles::beta(s, n - s + 1, alpha / 2);
  if (s < n) ci.upper = engine::Quantiles::beta(s + 1, n - s, 1 - alpha / 2);
  return ci;
}

}  // namespace cropline::models
