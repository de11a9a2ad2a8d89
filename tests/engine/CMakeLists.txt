add_cropline_test(engine_tests
  SOURCES
    ConditionTest.cpp
    ConfidenceIntervalTest.cpp
    ContainerTest.cpp
    DistributionTest.cpp
    EventListTest.cpp
    ProcessTest.cpp
    QuantilesTest.cpp
    QueueingTheoryTest.cpp
    RandomStreamTest.cpp
    ResourceTest.cpp
    SimulationTest.cpp
    StatisticsTest.cpp
    StoreTest.cpp
    TimeTest.cpp
    TraceTest.cpp
  LIBRARIES cropline::engine)
