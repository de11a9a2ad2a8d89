#include "engine/Mser.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

namespace cropline::engine {

Mser Mser::of(std::span<const double> series, std::size_t batch) {
  if (batch == 0) throw std::invalid_argument("MSER needs batches of at least one observation");
  Mser out;
  out.batch = batch;
  out.batches = series.size() / batch;
  const std::size_t m = out.batches;
  if (m < 2) return out;
  std::vector<double> z(m);
  for (std::size_t j = 0; j < m; ++j) {
    double sum = 0;
    for (std::size_t i = 0; i < batch; ++i) sum += series[j * batch + i];
    z[j] = sum / double(batch);
  }
  // The statistic of every cut at once, from the end backwards (Welford's update, exact for
  // a constant tail).
  std::vector<double> statistic(m), mean_kept(m);
  double mean = z[m - 1], m2 = 0;
  mean_kept[m - 1] = mean;
  for (std::size_t d = m - 1; d-- > 0;) {
    const double n = double(m - d);
    const double delta = z[d] - mean;
    mean += delta / n;
    m2 += delta * (z[d] - mean);
    statistic[d] = m2 / (n * n);
    mean_kept[d] = mean;
  }
  // A statistic below the rounding of the batch means (a part of the series constant but for
  // its last bits, as differences of sums over a run are) is none, so that such a part ties
  // with itself and is not cut into.
  double scale = 0;
  for (const double v : z) scale = std::max(scale, std::abs(v));
  const double rounding = (1e-9 * scale) * (1e-9 * scale);
  for (double& v : statistic) v = v <= rounding ? 0 : v;
  // The first cut of the least statistic in the first half: ties (a constant series) delete
  // nothing more.
  const std::size_t last = m / 2;
  std::size_t best = 0;
  for (std::size_t d = 1; d <= last; ++d) {
    if (statistic[d] < statistic[best]) best = d;
  }
  out.truncated = best;
  out.statistic = statistic[best];
  out.mean = mean_kept[best];
  out.settled = best < last;
  return out;
}

}  // namespace cropline::engine
