#pragma once

#include <functional>
#include <memory>

#include "experiments/Cluster.hpp"

namespace cropline::cli {

// Starts a cluster batch from the command line (cropline-mpi gives Open MPI's); empty in the
// plain cropline executable, which hands `batch --mpi` over to cropline-mpi.
using ClusterFactory = std::function<std::unique_ptr<experiments::Cluster>(int&, char**&)>;

// The cropline command: parses the options, runs the command's one library function, and
// maps what escapes it to the exit status (0 success, 2 bad input, 1 internal failure).
int run(int argc, char** argv, const ClusterFactory& cluster);

}  // namespace cropline::cli
