add_library(cropline_scenarios
  BatchRunner.cpp
  Quantity.cpp
  ScenarioLoader.cpp
  RunSummary.cpp
  ScenarioRunner.cpp
  Suggestion.cpp
  Optimizer.cpp
  Sweep.cpp
  TableReader.cpp
)
add_library(cropline::scenarios ALIAS cropline_scenarios)
target_link_libraries(cropline_scenarios
  PUBLIC cropline::models tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json
  PRIVATE cropline_warnings)

# Distributed batches, when Open MPI is there (scripts/setup.sh installs it).
find_package(MPI COMPONENTS CXX QUIET)
include(CMakeDependentOption)
cmake_dependent_option(CROPLINE_MPI "Build MPI batches (cropline batch --mpi)" ON "MPI_CXX_FOUND" OFF)
if(CROPLINE_MPI)
  target_sources(cropline_scenarios PRIVATE MpiBatch.cpp)
  target_link_libraries(cropline_scenarios PUBLIC MPI::MPI_CXX)
  target_compile_definitions(cropline_scenarios PUBLIC CROPLINE_WITH_MPI=1)
endif()
