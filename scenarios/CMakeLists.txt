add_library(cropline_scenarios
  InputFile.cpp
  KpiUncertainty.cpp
  QuantityParser.cpp
  ScenarioLoader.cpp
  RunSummary.cpp
  ScenarioRunner.cpp
  Suggestion.cpp
  TableReader.cpp
  TomlLibrary.cpp
  TomlParameters.cpp
)
add_library(cropline::scenarios ALIAS cropline_scenarios)
target_link_libraries(cropline_scenarios
  PUBLIC cropline::models cropline_toml nlohmann_json::nlohmann_json
  PRIVATE cropline_warnings)
