// cropline-mpi: the cropline command with Open MPI linked in, for `batch --mpi` under mpirun.
// `cropline batch --mpi` hands itself over to this executable, so that no other command pays
// for loading Open MPI.

#include "experiments/mpi/MpiBatch.hpp"

#include "cli/Cli.hpp"

int main(int argc, char** argv) {
  return cropline::cli::run(argc, argv, [](int& c, char**& v) {
    return std::make_unique<cropline::experiments::MpiBatch>(c, v);
  });
}
