add_cropline_test(scheduling_tests
  SOURCES CellScheduleTest.cpp EventGraphTest.cpp ScheduleBuilderTest.cpp WholeLineTest.cpp
  LIBRARIES cropline::scheduling cropline::scenarios)
