add_cropline_test(experiments_tests
  SOURCES ComparisonTest.cpp OptimizerTest.cpp SelectionTest.cpp SensitivityTest.cpp SweepTest.cpp
    ValidationTest.cpp
  LIBRARIES cropline::experiments)
