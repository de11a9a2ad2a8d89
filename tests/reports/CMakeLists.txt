add_executable(reports_tests ResultStoreTest.cpp)
target_link_libraries(reports_tests PRIVATE cropline::reports GTest::gtest_main cropline_warnings)
target_compile_definitions(reports_tests PRIVATE
  CROPLINE_SCENARIOS_DIR="${PROJECT_SOURCE_DIR}/scenarios")
include(GoogleTest)
gtest_discover_tests(reports_tests DISCOVERY_TIMEOUT 60)
