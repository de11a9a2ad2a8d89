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

# The same command with Open MPI, for `mpirun ... cropline batch --mpi` (cropline hands over
# to it); only this executable loads Open MPI's libraries.
if(CROPLINE_MPI)
  add_executable(cropline-mpi mpi_main.cpp)
  target_link_libraries(cropline-mpi PRIVATE cropline_cli cropline::experiments_mpi cropline_warnings)
endif()
