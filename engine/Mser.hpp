#pragma once

#include <cstddef>
#include <span>

namespace cropline::engine {

// Where a run's initial transient ends, by MSER-5 (White 1997; Franklin and White 2008 for
// batches of five): the series is cut into batches of `batch` observations, and the number
// of leading batches to delete is the one that minimises the squared standard error of the
// remaining batches' mean, sum((z_j - mean)^2) / n^2 over the n batches kept. Deleting a
// transient lowers the spread faster than it loses batches; deleting steady-state batches
// does not. Applied to the mean over replications of each interval's output, as is usual.
//
// The cut is sought in the first half of the batches only. Near the end a few batches can
// agree by chance, or exactly where the output is periodic, and their statistic, near zero,
// would win however settled the series was; a least statistic at the end of the first half
// means the series is still changing there.
struct Mser {
  std::size_t batch = 5;
  std::size_t batches = 0;    // whole batches in the series (a last partial one is left out)
  std::size_t truncated = 0;  // leading batches to delete
  // The least statistic lies before the end of the first half: at it, the series is still
  // changing, and is too short to tell (a run still settling, or a line without a steady
  // state).
  bool settled = false;
  // The least statistic: the squared standard error of the mean of the batches kept.
  double statistic = 0;
  double mean = 0;  // of the batches kept

  std::size_t truncated_observations() const { return truncated * batch; }

  // At least two whole batches are needed; with fewer, nothing is deleted and it is not
  // settled.
  static Mser of(std::span<const double> series, std::size_t batch = 5);
};

}  // namespace cropline::engine
