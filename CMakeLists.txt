cmake_minimum_required(VERSION 3.25)
project(cropline VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Discrete-event simulator and cycle scheduler for vegetable-handling lines")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(CROPLINE_WERROR "Treat compiler warnings as errors (on in the presets CI uses)" OFF)
option(CROPLINE_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(CROPLINE_TESTS "Build the GoogleTest suites" ON)
option(CROPLINE_BENCH "Build the Google Benchmark programs" ON)
option(CROPLINE_DEBUG_CHECKS "Check the kernel's preconditions and invariants (debug and asan presets)"
       OFF)

# Unity builds: each target compiles its sources in batches of eight. Most of a file's compile
# time is code generation for the inline functions it uses (GoogleTest's assertions, the JSON and
# TOML libraries, the sanitizers' instrumentation of them); a batch generates each once. A file
# whose helpers must stay private keeps them in a named namespace or marks them static.
option(CROPLINE_UNITY "Compile each target's sources in batches (faster clean builds)" ON)
if(CROPLINE_UNITY)
  set(CMAKE_UNITY_BUILD ON)
  set(CMAKE_UNITY_BUILD_BATCH_SIZE 8)
  # GCC places a coroutine's locals in a frame type of no linkage and, once the .cpp is not the
  # main file, warns that the frame "has a field whose type has no linkage": a false alarm here.
  add_compile_options(-Wno-subobject-linkage)
endif()

# The simulation's hot paths (engine, models) compile file by file in optimised builds: a batch
# shares GCC's inlining budget across its files, and the seedling cell's loop lost its inlined
# clock and statistics calls (1.16x its CPU, in interleaved pairs). The sanitizer build batches
# them too.
# Under the sanitizers the rest compiles at -O0 (the preset's flags) and the hot paths at -O1,
# where the tests spend their time: instrumented code compiles in about half the time at -O0.
function(cropline_hot_path target)
  if(NOT CROPLINE_SANITIZE)
    set_target_properties(${target} PROPERTIES UNITY_BUILD OFF)
  else()
    target_compile_options(${target} PRIVATE -O1)
  endif()
endfunction()

# ccache, when setup installed it, keeps rebuilds after a checkout switch short.
find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# Warnings apply to every cropline target through this interface library.
add_library(cropline_warnings INTERFACE)
target_compile_options(cropline_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                                                   -Wno-sign-conversion)
if(CROPLINE_WERROR)
  target_compile_options(cropline_warnings INTERFACE -Werror)
endif()

if(CROPLINE_SANITIZE)
  # The asan preset compiles with line tables only (-g1): reports keep file and line, and GCC
  # takes half the time it takes at -O2 -g.
  # GCC 12's flow analysis reports maybe-uninitialized inside std::variant and std::vector
  # moves once sanitizer instrumentation is on; the release build keeps the warning.
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all
                      -Wno-maybe-uninitialized)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Boost 1.74 REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(fmt REQUIRED)
find_package(PkgConfig REQUIRED)
find_package(CLI11 REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(nlohmann_json REQUIRED)
# SQLite from its archive where one is installed (libsqlite3-dev ships it): with {fmt} and toml++
# compiled into cropline (engine/detail/FmtLibrary.cpp, scenarios/TomlLibrary.cpp) and libstdc++
# linked statically into the command, a cropline process loads the C library only, and its
# start-up is not the dynamic loader relocating six shared libraries.
find_library(SQLite3_LIBRARY NAMES libsqlite3.a sqlite3)
find_package(SQLiteCpp REQUIRED)
if(SQLite3_LIBRARY MATCHES "[.]a$")
  target_link_libraries(SQLite::SQLite3 INTERFACE m)
endif()
add_library(cropline_fmt INTERFACE)
get_target_property(_fmt_includes fmt::fmt INTERFACE_INCLUDE_DIRECTORIES)
target_include_directories(cropline_fmt SYSTEM INTERFACE ${_fmt_includes})
add_library(cropline_toml INTERFACE)
get_target_property(_toml_includes tomlplusplus::tomlplusplus INTERFACE_INCLUDE_DIRECTORIES)
target_include_directories(cropline_toml SYSTEM INTERFACE ${_toml_includes})
target_compile_definitions(cropline_toml INTERFACE TOML_HEADER_ONLY=0)

# pcg-cpp ships headers only, with no CMake or pkg-config file.
find_path(PCG_INCLUDE_DIR pcg_random.hpp REQUIRED)
add_library(pcg INTERFACE)
target_include_directories(pcg SYSTEM INTERFACE ${PCG_INCLUDE_DIR})

add_subdirectory(engine)
add_subdirectory(models)
add_subdirectory(scheduling)
add_subdirectory(scenarios)
add_subdirectory(experiments)
add_subdirectory(reports)
add_subdirectory(cli)

# The models the kernel benchmarks time, also checked by a test against their exact answers.
add_library(cropline_bench_models STATIC bench/BenchModels.cpp)
target_link_libraries(cropline_bench_models PUBLIC cropline::engine PRIVATE cropline_warnings)

if(CROPLINE_TESTS)
  find_package(GTest REQUIRED)
  include(GoogleTest)
  enable_testing()
  # One GoogleTest executable of a tests/ folder: its sources, the libraries it tests, and the
  # folders of scenarios it reads, as compile definitions.
  function(add_cropline_test name)
    cmake_parse_arguments(T "" "" "SOURCES;LIBRARIES" ${ARGN})
    add_executable(${name} ${T_SOURCES})
    target_link_libraries(${name} PRIVATE ${T_LIBRARIES} GTest::gtest_main cropline_warnings)
    # A test file's own code is assertions; the libraries it calls keep -O3. At -O1 the suites
    # compile in four fifths of the time (a fifth of a CI run's build).
    if(CMAKE_BUILD_TYPE STREQUAL "Release")
      target_compile_options(${name} PRIVATE -O1)
    endif()
    target_compile_definitions(${name} PRIVATE
      CROPLINE_SCENARIOS_DIR="${PROJECT_SOURCE_DIR}/scenarios"
      CROPLINE_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/scenarios/examples"
      CROPLINE_SWEEPS_DIR="${PROJECT_SOURCE_DIR}/experiments/sweeps"
      CROPLINE_TESTS_DIR="${PROJECT_SOURCE_DIR}/tests")
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
  endfunction()
  add_subdirectory(tests)
endif()

if(CROPLINE_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
