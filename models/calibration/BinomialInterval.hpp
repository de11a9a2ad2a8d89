#pragma once

#include <cstddef>

namespace cropline::models {

// Exact (Clopper-Pearson) confidence interval of a binomial rate: s successes in n trials.
struct BinomialInterval {
  double lower = 0;
  double upper = 1;

  static BinomialInterval clopper_pearson(double successes, double trials, double level = 0.95);
  bool contains(double rate) const { return lower <= rate && rate <= upper; }
};

}  // namespace cropline::models
