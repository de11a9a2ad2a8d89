add_executable(reports_tests GanttSvgTest.cpp ResultStoreTest.cpp)
target_link_libraries(reports_tests PRIVATE cropline::reports GTest::gtest_main cropline_warnings)
target_compile_definitions(reports_tests PRIVATE
  CROPLINE_SCENARIOS_DIR="${PROJECT_SOURCE_DIR}/scenarios")
include(GoogleTest)
gtest_discover_tests(reports_tests DISCOVERY_TIMEOUT 60)
add_test(NAME reports.report_renders_in_chromium
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/render_report.sh $<TARGET_FILE:cropline> ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(reports.report_renders_in_chromium PROPERTIES PASS_REGULAR_EXPRESSION "PASS" TIMEOUT 300)
