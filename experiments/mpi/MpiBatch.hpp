#pragma once

#include "experiments/BatchRunner.hpp"
#include "experiments/Cluster.hpp"
#include "experiments/Sweep.hpp"

namespace cropline::experiments {

// A batch across the ranks of an MPI job (`mpirun -np N cropline batch ... --mpi`). Rank 0
// hands out runs one at a time and is the only one that writes; the other ranks load the same
// sweep, simulate what they are given and send back the outcome, serialised as JSON (doubles
// round-trip exactly, so the rows are the same value for value as a local batch). With one
// rank, rank 0 runs everything on its own threads.
class MpiBatch final : public Cluster {
 public:
  // Initialises MPI; finalises it on destruction.
  MpiBatch(int& argc, char**& argv);
  ~MpiBatch() override;
  MpiBatch(const MpiBatch&) = delete;
  MpiBatch& operator=(const MpiBatch&) = delete;

  int rank() const { return rank_; }
  int size() const { return size_; }

  bool coordinator() const override { return rank_ == 0; }
  BatchRunner::Executor executor(const Sweep& sweep) override;
  void stop_workers() override;
  void serve(const Sweep& sweep) override;

 private:
  int rank_ = 0;
  int size_ = 1;
};

}  // namespace cropline::experiments
