add_library(cropline_experiments
  BatchRunner.cpp
  Comparison.cpp
  PointArtifacts.cpp
  Optimizer.cpp
  Selection.cpp
  Sensitivity.cpp
  Sweep.cpp
  Validation.cpp
)
add_library(cropline::experiments ALIAS cropline_experiments)
target_link_libraries(cropline_experiments
  PUBLIC cropline::scenarios cropline::scheduling
  PRIVATE cropline_warnings)

# Distributed batches, when Open MPI is there (scripts/setup.sh installs it): a target of its
# own, linked only by the cropline-mpi executable, so that every other command starts without
# loading Open MPI.
find_package(MPI COMPONENTS CXX QUIET)
include(CMakeDependentOption)
cmake_dependent_option(CROPLINE_MPI "Build MPI batches (cropline batch --mpi)" ON "MPI_CXX_FOUND" OFF)
if(CROPLINE_MPI)
  add_library(cropline_experiments_mpi mpi/MpiBatch.cpp)
  add_library(cropline::experiments_mpi ALIAS cropline_experiments_mpi)
  target_link_libraries(cropline_experiments_mpi
    PUBLIC cropline::experiments
    PRIVATE MPI::MPI_CXX cropline_warnings)
endif()
