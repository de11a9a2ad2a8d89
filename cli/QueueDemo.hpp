#pragma once

#include <cstdint>
#include <string>

namespace cropline::cli {

// M/M/1 through the kernel (a source process, customer processes, one Resource), run for a
// number of replications and printed against the exact values.
struct QueueDemoOptions {
  double lambda = 0.9;
  double mu = 1.0;
  int replications = 10;
  double warmup_s = 5000;
  double window_s = 50000;
  std::uint64_t seed = 1;
};

std::string run_queue_demo(const QueueDemoOptions& options);

}  // namespace cropline::cli
