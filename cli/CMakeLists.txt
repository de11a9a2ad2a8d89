# The command's options and their mapping to the libraries, shared by the two executables.
add_library(cropline_cli STATIC
  Cli.cpp
  Console.cpp
  Progress.cpp)
target_link_libraries(cropline_cli
  PUBLIC cropline::reports cropline::scheduling CLI11::CLI11
  PRIVATE cropline_warnings)

add_executable(cropline main.cpp)
target_link_libraries(cropline PRIVATE cropline_cli cropline_warnings)
# A process's start-up was mostly the dynamic loader mapping and relocating shared libraries.
# With libstdc++ linked in, {fmt}, toml++ and SQLite built in (see the top-level CMakeLists.txt)
# and no position-independent relocations to apply, `cropline --help` costs about 3.5 ms of CPU
# against 1.7 ms for an empty process (bench/StartupCost.cpp; docs/performance.md).
set_target_properties(cropline PROPERTIES POSITION_INDEPENDENT_CODE OFF)
target_link_options(cropline PRIVATE -no-pie -static-libstdc++ -static-libgcc)

# The same command with Open MPI, for `mpirun ... cropline batch --mpi` (cropline hands over
# to it); only this executable loads Open MPI's libraries.
if(CROPLINE_MPI)
  add_executable(cropline-mpi mpi_main.cpp)
  target_link_libraries(cropline-mpi PRIVATE cropline_cli cropline::experiments_mpi cropline_warnings)
endif()
