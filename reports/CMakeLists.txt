# The report's charting libraries, from the npm registry (scripts/setup.sh runs npm ci here).
set(CROPLINE_WEB ${CMAKE_CURRENT_SOURCE_DIR}/web/node_modules)
set(CROPLINE_VEGA_FILES
  ${CROPLINE_WEB}/vega/build/vega.min.js
  ${CROPLINE_WEB}/vega-lite/build/vega-lite.min.js
  ${CROPLINE_WEB}/vega-embed/build/vega-embed.min.js)
foreach(js ${CROPLINE_VEGA_FILES})
  if(NOT EXISTS ${js})
    message(FATAL_ERROR "${js} is missing: run scripts/setup.sh (it installs the report's charting "
                        "libraries with npm ci in reports/web)")
  endif()
endforeach()
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CROPLINE_VEGA_FILES}
             ${CMAKE_CURRENT_SOURCE_DIR}/web/package-lock.json)
list(GET CROPLINE_VEGA_FILES 0 f)
file(READ ${f} CROPLINE_VEGA_JS)
list(GET CROPLINE_VEGA_FILES 1 f)
file(READ ${f} CROPLINE_VEGA_LITE_JS)
list(GET CROPLINE_VEGA_FILES 2 f)
file(READ ${f} CROPLINE_VEGA_EMBED_JS)
set(CROPLINE_REPORT_VERSIONS "")
foreach(pkg vega vega-lite vega-embed)
  file(READ ${CROPLINE_WEB}/${pkg}/package.json pkg_json)
  string(JSON pkg_version GET "${pkg_json}" version)
  if(CROPLINE_REPORT_VERSIONS)
    string(APPEND CROPLINE_REPORT_VERSIONS ", ")
  endif()
  string(APPEND CROPLINE_REPORT_VERSIONS "${pkg} ${pkg_version}")
endforeach()
# The page itself: its template, style sheet and script, kept as files of their own.
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/web/report.html CROPLINE_REPORT_HTML)
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/web/report.css CROPLINE_REPORT_CSS)
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/web/report.js CROPLINE_REPORT_JS)
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/web/animation.html CROPLINE_REPLAY_HTML)
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/web/animation.css CROPLINE_REPLAY_CSS)
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/web/animation.js CROPLINE_REPLAY_JS)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
             ${CMAKE_CURRENT_SOURCE_DIR}/web/report.html ${CMAKE_CURRENT_SOURCE_DIR}/web/report.css
             ${CMAKE_CURRENT_SOURCE_DIR}/web/report.js ${CMAKE_CURRENT_SOURCE_DIR}/web/animation.html
             ${CMAKE_CURRENT_SOURCE_DIR}/web/animation.css ${CMAKE_CURRENT_SOURCE_DIR}/web/animation.js)
configure_file(ReportAssets.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/ReportAssets.cpp @ONLY)

add_library(cropline_reports
  ${CMAKE_CURRENT_BINARY_DIR}/ReportAssets.cpp
  Animation.cpp
  CsvWriter.cpp
  Export.cpp
  TableText.cpp
  GanttSvg.cpp
  LineLayout.cpp
  TornadoSvg.cpp
  WarmupSvg.cpp
  Markup.cpp
  OutputFile.cpp
  Report.cpp
  ResultStore.cpp)
add_library(cropline::reports ALIAS cropline_reports)
target_link_libraries(cropline_reports
  PUBLIC cropline::experiments SQLiteCpp
  PRIVATE cropline_warnings)
target_compile_definitions(cropline_reports PRIVATE CROPLINE_VERSION="${PROJECT_VERSION}")
