add_cropline_test(reports_tests SOURCES CsvWriterTest.cpp ExportTest.cpp GanttSvgTest.cpp LineLayoutTest.cpp WarmupSvgTest.cpp OutputFileTest.cpp ReportTest.cpp TableTextTest.cpp
                                          ResultStoreTest.cpp
                  LIBRARIES cropline::reports)
add_test(NAME reports.report_renders_in_chromium
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/render_report.sh $<TARGET_FILE:cropline> ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(reports.report_renders_in_chromium PROPERTIES PASS_REGULAR_EXPRESSION "PASS" TIMEOUT 300)
add_test(NAME reports.replay_draws_the_trace
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/render_animation.sh $<TARGET_FILE:cropline> ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(reports.replay_draws_the_trace PROPERTIES PASS_REGULAR_EXPRESSION "PASS" TIMEOUT 300)
