# Comparison with measurements: reading measurement sets, matching, SAE J211
# processing, rating, failure windows, residuals, totals, JSON (and the HTML report).
list(APPEND THORLX_SOURCES
  src/compare/comparison.cpp
 
  src/compare/channel_map.cpp
  src/compare/measurement_set.cpp
  src/compare/channel_matching.cpp
  src/compare/processing.cpp
  src/compare/time_zero.cpp
  src/compare/event_phases.cpp
  src/compare/failure_windows.cpp
  src/compare/error_kind.cpp
  src/compare/channel_rating.cpp
  src/compare/residuals.cpp
  src/compare/simulation_data.cpp
  src/compare/test_comparison.cpp
  src/compare/totals.cpp
  src/compare/injury_criteria.cpp
  src/compare/comparison_json.cpp
  src/compare/plain_csv.cpp
  src/compare/processed_curves.cpp)
# The HTML report inlines plotly.js from THORLX_PLOTLY_JS (Debian's python3-plotly
# by default); the environment variable THORLX_PLOTLY_JS overrides it at run time.
set(THORLX_PLOTLY_JS "/usr/share/python3-plotly/plotly.js" CACHE FILEPATH
    "plotly.js inlined into HTML comparison reports (Debian package python3-plotly)")
list(APPEND THORLX_SOURCES src/compare/html_report.cpp)
set_property(SOURCE src/compare/html_report.cpp APPEND PROPERTY
  COMPILE_DEFINITIONS "THORLX_PLOTLY_JS_DEFAULT=\"${THORLX_PLOTLY_JS}\"")
