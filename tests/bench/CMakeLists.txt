add_cropline_test(bench_models_tests SOURCES BenchModelsTest.cpp
                  LIBRARIES cropline_bench_models cropline::models)
# The script that measures every performance target, against this build's programs.
if(CROPLINE_BENCH)
  add_test(NAME bench.targets_script
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/targets_script.sh ${PROJECT_SOURCE_DIR}/bench/targets.sh
                   ${CMAKE_BINARY_DIR})
  # The export's memory benchmark end to end, on a sweep small enough for a test.
  add_test(NAME bench.export_scale
           COMMAND export_scale ${PROJECT_SOURCE_DIR}/experiments/sweeps/examples.toml 1)
  set_tests_properties(bench.export_scale PROPERTIES
                       PASS_REGULAR_EXPRESSION "json peak RSS at 10x the runs over 1x: [0-9.]+")
endif()
