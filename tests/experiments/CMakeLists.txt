add_cropline_test(experiments_tests
  SOURCES OptimizerTest.cpp SensitivityTest.cpp SweepTest.cpp
  LIBRARIES cropline::experiments)
