#pragma once

#include "scenarios/BatchRunner.hpp"
#include "scenarios/Sweep.hpp"

namespace cropline::scenarios {

// A batch across the ranks of an MPI job (`mpirun -np N cropline batch ... --mpi`). Rank 0
// hands out runs one at a time and is the only one that writes; the other ranks load the same
// sweep, simulate what they are given and send back the outcome, serialised as JSON (doubles
// round-trip exactly, so the rows are the same value for value as a local batch). With one
// rank, rank 0 runs everything on its own threads.
class MpiBatch {
 public:
  // Initialises MPI; finalises it on destruction.
  MpiBatch(int& argc, char**& argv);
  ~MpiBatch();
  MpiBatch(const MpiBatch&) = delete;
  MpiBatch& operator=(const MpiBatch&) = delete;

  int rank() const { return rank_; }
  int size() const { return size_; }

  // On rank 0: the executor that sends tasks to the other ranks (or nullptr with one rank).
  BatchRunner::Executor executor(const Sweep& sweep);
  // On rank 0, once the batch is over: tells the other ranks to stop.
  void stop_workers();
  // On the other ranks: serves tasks until told to stop.
  void serve(const Sweep& sweep);

 private:
  int rank_ = 0;
  int size_ = 1;
};

}  // namespace cropline::scenarios
