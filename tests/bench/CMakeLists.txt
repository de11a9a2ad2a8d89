add_cropline_test(bench_models_tests SOURCES BenchModelsTest.cpp
                  LIBRARIES cropline_bench_models cropline::models)
# The script that measures every performance target, against this build's programs.
if(CROPLINE_BENCH)
  add_test(NAME bench.targets_script
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/targets_script.sh ${PROJECT_SOURCE_DIR}/bench/targets.sh
                   ${CMAKE_BINARY_DIR})
endif()
