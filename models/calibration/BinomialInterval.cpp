#include "models/calibration/BinomialInterval.hpp"

#include <stdexcept>

#include <boost/math/distributions/beta.hpp>
#include <fmt/format.h>

namespace cropline::models {

BinomialInterval BinomialInterval::clopper_pearson(double s, double n, double level) {
  if (!(n > 0) || s < 0 || s > n) {
    throw std::invalid_argument(
        fmt::format("binomial interval needs 0 <= s <= n, n > 0; got {} of {}", s, n));
  }
  const double alpha = 1 - level;
  BinomialInterval ci;
  if (s > 0)
    ci.lower = boost::math::quantile(boost::math::beta_distribution<>(s, n - s + 1), alpha / 2);
  if (s < n)
    ci.upper = boost::math::quantile(boost::math::beta_distribution<>(s + 1, n - s), 1 - alpha / 2);
  return ci;
}

}  // namespace cropline::models
