add_executable(engine_tests
  ConditionTest.cpp
  ConfidenceIntervalTest.cpp
  ContainerTest.cpp
  DistributionTest.cpp
  EventListTest.cpp
  ProcessTest.cpp
  QueueingTheoryTest.cpp
  RandomStreamTest.cpp
  ResourceTest.cpp
  SimulationTest.cpp
  StatisticsTest.cpp
  StoreTest.cpp
  TimeTest.cpp
  TraceTest.cpp
)
target_link_libraries(engine_tests PRIVATE cropline::engine GTest::gtest_main cropline_warnings)
include(GoogleTest)
gtest_discover_tests(engine_tests DISCOVERY_TIMEOUT 60)
