# The mutation fuzzer, over every shipped scenario and sweep, for a bounded time (see
# ScenarioFuzz.cpp). It runs longer under the sanitizers, where a crash is caught at once.
add_executable(scenario_fuzz ScenarioFuzz.cpp)
target_link_libraries(scenario_fuzz PRIVATE cropline::experiments cropline_warnings)
file(GLOB CROPLINE_FUZZ_SEEDS ${PROJECT_SOURCE_DIR}/scenarios/*.toml
     ${PROJECT_SOURCE_DIR}/scenarios/examples/*.toml ${PROJECT_SOURCE_DIR}/experiments/sweeps/*.toml)
if(CROPLINE_SANITIZE)
  set(CROPLINE_FUZZ_SECONDS 40)
else()
  set(CROPLINE_FUZZ_SECONDS 20)
endif()
add_test(NAME fuzz.scenarios_and_sweeps
         COMMAND scenario_fuzz ${CROPLINE_FUZZ_SECONDS} 20261216 ${CROPLINE_FUZZ_SEEDS}
         WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(fuzz.scenarios_and_sweeps PROPERTIES PASS_REGULAR_EXPRESSION "PASS" TIMEOUT 300
                     COST 900)
