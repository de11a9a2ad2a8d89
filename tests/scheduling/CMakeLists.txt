add_executable(scheduling_tests
  CellScheduleTest.cpp
  EventGraphTest.cpp
  ScheduleBuilderTest.cpp)
target_link_libraries(scheduling_tests PRIVATE cropline::scheduling cropline::scenarios
                      GTest::gtest_main cropline_warnings)
target_compile_definitions(scheduling_tests PRIVATE
  CROPLINE_SCENARIOS_DIR="${PROJECT_SOURCE_DIR}/scenarios")
include(GoogleTest)
gtest_discover_tests(scheduling_tests DISCOVERY_TIMEOUT 60)
