add_cropline_test(scenarios_tests
  SOURCES
    PrecisionTest.cpp
    QuantityParserTest.cpp
    ReplayWindowTest.cpp
    ReplicationPoolTest.cpp
    ScenarioDescriptionTest.cpp
    ScenarioLoaderTest.cpp
    RunSpecTest.cpp
    RunSummaryTest.cpp
    ScenarioRunnerTest.cpp
    SuggestionTest.cpp
    TomlTextTest.cpp
    WarmupStudyTest.cpp
  LIBRARIES cropline::scenarios)
target_compile_definitions(scenarios_tests PRIVATE
  CROPLINE_MALFORMED_DIR="${CMAKE_CURRENT_SOURCE_DIR}/malformed")
