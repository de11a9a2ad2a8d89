add_executable(scenarios_tests
  QuantityTest.cpp
  ScenarioLoaderTest.cpp
  OptimizerTest.cpp
  ScenarioRunnerTest.cpp
  SuggestionTest.cpp
  SweepTest.cpp
)
target_link_libraries(scenarios_tests PRIVATE cropline::scenarios GTest::gtest_main cropline_warnings)
target_compile_definitions(scenarios_tests PRIVATE
  CROPLINE_MALFORMED_DIR="${CMAKE_CURRENT_SOURCE_DIR}/malformed"
  CROPLINE_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/scenarios/examples"
  CROPLINE_SCENARIOS_DIR="${PROJECT_SOURCE_DIR}/scenarios")
include(GoogleTest)
gtest_discover_tests(scenarios_tests DISCOVERY_TIMEOUT 60)
