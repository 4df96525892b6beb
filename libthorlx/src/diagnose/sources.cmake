list(APPEND THORLX_SOURCES
  src/diagnose/candidate_effect.cpp
  src/diagnose/diagnosis.cpp
  src/diagnose/diagnosis_report.cpp
  src/diagnose/discrepancy_families.cpp
  src/diagnose/discrepancy_locator.cpp
  src/diagnose/noise_floor.cpp
  src/diagnose/observability.cpp)
