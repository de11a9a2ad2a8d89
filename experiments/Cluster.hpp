#pragma once

#include "experiments/BatchRunner.hpp"
#include "experiments/Sweep.hpp"

namespace cropline::experiments {

// A batch spread over the processes of a cluster job: one coordinator hands out runs and
// writes the store, the other processes simulate what they are given. experiments/mpi/ has
// the Open MPI one, built into the cropline-mpi executable only.
class Cluster {
 public:
  virtual ~Cluster() = default;

  virtual bool coordinator() const = 0;
  // On the coordinator: the executor that sends tasks to the others (nullptr when alone).
  virtual BatchRunner::Executor executor(const Sweep& sweep) = 0;
  // On the coordinator, once the batch is over: tells the others to stop.
  virtual void stop_workers() = 0;
  // On the others: serves tasks until told to stop.
  virtual void serve(const Sweep& sweep) = 0;
};

}  // namespace cropline::experiments
