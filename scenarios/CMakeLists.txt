add_library(cropline_scenarios
  InputFile.cpp
  KpiUncertainty.cpp
  Precision.cpp
  QuantityParser.cpp
  ScenarioDescription.cpp
  ScenarioLoader.cpp
  RunSpec.cpp
  RunSummary.cpp
  ReplayWindow.cpp
  ScenarioRunner.cpp
  Suggestion.cpp
  TableReader.cpp
  TomlLibrary.cpp
  TomlParameters.cpp
  TomlText.cpp
  WarmupStudy.cpp
  WorkcellToml.cpp
)
add_library(cropline::scenarios ALIAS cropline_scenarios)
# toml++'s implementation needs a unit of its own: in a batch, a file before it would have
# included toml++ without it.
set_source_files_properties(TomlLibrary.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
target_link_libraries(cropline_scenarios
  PUBLIC cropline::models cropline_toml nlohmann_json::nlohmann_json
  PRIVATE cropline_warnings)
