# Comparison with measurements: reading measurement sets, matching, SAE J211
# processing, rating, failure windows, residuals, totals, JSON (and the HTML report).
list(APPEND THORLX_SOURCES
  src/compare/comparison.cpp
 
  src/compare/channel_map.cpp
  src/compare/measurement_set.cpp
  src/compare/channel_matching.cpp
  src/compare/processing.cpp
  src/compare/time_zero.cpp
  src/compare/data_quality.cpp
  src/compare/repeats.cpp
  src/compare/event_phases.cpp
  src/compare/failure_windows.cpp
  src/compare/error_kind.cpp
  src/compare/channel_rating.cpp
  src/compare/residuals.cpp
  src/compare/simulation_data.cpp
  src/compare/crash_test_comparison.cpp
  src/compare/totals.cpp
  src/compare/injury_criteria.cpp
  src/compare/comparison_json.cpp
  src/compare/plain_csv.cpp
  src/compare/processed_curves.cpp)
# The HTML report inlines plotly.js, gzipped. Debian's python3-plotly ships it
# unminified (8.7 MB); esbuild (Debian package) minifies it at build time into
# the build tree's share/thorlx, installed beside the bundled data. Without
# esbuild the report inlines Debian's file as it is (reports about 1 MB larger).
# The environment variable THORLX_PLOTLY_JS overrides both at run time.
set(THORLX_PLOTLY_JS "/usr/share/python3-plotly/plotly.js" CACHE FILEPATH
    "plotly.js inlined into HTML comparison reports (Debian package python3-plotly)")
find_program(THORLX_ESBUILD esbuild DOC "esbuild, which minifies plotly.js for the HTML report")
set(THORLX_PLOTLY_MIN_JS "${PROJECT_BINARY_DIR}/share/thorlx/plotly.min.js")
list(APPEND THORLX_SOURCES src/compare/html_report.cpp)
set_property(SOURCE src/compare/html_report.cpp APPEND PROPERTY
  COMPILE_DEFINITIONS "THORLX_PLOTLY_JS_DEFAULT=\"${THORLX_PLOTLY_JS}\""
                      "THORLX_PLOTLY_MIN_JS_BUILD=\"${THORLX_PLOTLY_MIN_JS}\"")
if(THORLX_ESBUILD AND EXISTS "${THORLX_PLOTLY_JS}")
  add_custom_command(OUTPUT "${THORLX_PLOTLY_MIN_JS}"
    COMMAND ${CMAKE_COMMAND} -DESBUILD=${THORLX_ESBUILD} -DIN=${THORLX_PLOTLY_JS} -DOUT=${THORLX_PLOTLY_MIN_JS}
            -P ${PROJECT_SOURCE_DIR}/cmake/MinifyPlotly.cmake
    DEPENDS "${THORLX_PLOTLY_JS}" ${PROJECT_SOURCE_DIR}/cmake/MinifyPlotly.cmake
    COMMENT "Minifying plotly.js for the HTML report (esbuild)")
  add_custom_target(thorlx_plotly_min ALL DEPENDS "${THORLX_PLOTLY_MIN_JS}")
  install(FILES "${THORLX_PLOTLY_MIN_JS}" DESTINATION ${CMAKE_INSTALL_DATADIR}/thorlx)
else()
  message(STATUS "esbuild or ${THORLX_PLOTLY_JS} not found: HTML reports inline plotly.js unminified")
endif()
