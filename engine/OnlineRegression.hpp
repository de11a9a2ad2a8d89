#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace cropline::engine {

// A least-squares line y = a + b x fitted as the points arrive, in constant memory, with
// Welford's updates of the means and co-moments (no cancellation of large sums).
//
// Used on the times of a cell's attempts against their index: the slope is the time per
// attempt. For a periodic pattern of m attempts a cycle (staggered arms, K grippers at once)
// the slope's error is O(m A / n^2) for n attempts with phase deviations A, where the span over
// n - 1 attempts errs by O(A / n); and the slope's standard error, O(A / n^1.5), bounds it once
// n is well above 12 m^2.
class OnlineRegression {
 public:
  void add(double x, double y) {
    ++n_;
    const double dx = x - mean_x_;
    mean_x_ += dx / double(n_);
    const double dy = y - mean_y_;
    mean_y_ += dy / double(n_);
    sxx_ += dx * (x - mean_x_);
    sxy_ += dx * (y - mean_y_);
    syy_ += dy * (y - mean_y_);
  }
  void reset() { *this = OnlineRegression{}; }

  std::uint64_t n() const { return n_; }
  // Whether the points have at least two distinct x.
  bool defined() const { return n_ >= 2 && sxx_ > 0; }
  double slope() const { return sxy_ / sxx_; }
  // The slope's standard error from the residuals (0 with fewer than three points, or when
  // they lie on the line to rounding).
  double slope_se() const {
    if (n_ < 3) return 0.0;
    const double residual = std::max(0.0, syy_ - sxy_ * sxy_ / sxx_);
    return std::sqrt(residual / double(n_ - 2) / sxx_);
  }

 private:
  std::uint64_t n_ = 0;
  double mean_x_ = 0, mean_y_ = 0, sxx_ = 0, sxy_ = 0, syy_ = 0;
};

}  // namespace cropline::engine
