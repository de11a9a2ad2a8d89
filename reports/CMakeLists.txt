add_library(cropline_reports Export.cpp ResultStore.cpp)
add_library(cropline::reports ALIAS cropline_reports)
target_link_libraries(cropline_reports
  PUBLIC cropline::scenarios SQLiteCpp
  PRIVATE cropline_warnings)
target_compile_definitions(cropline_reports PRIVATE CROPLINE_VERSION="${PROJECT_VERSION}")
