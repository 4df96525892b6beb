thorlx_add_test(test_diagnose_noise_floor diagnose/noise_floor_test.cpp)
thorlx_add_test(test_diagnose_options diagnose/diagnosis_options_test.cpp)
thorlx_add_test(test_diagnose_hidden_effects diagnose/diagnose_test.cpp LABEL diagnosis)
# A hidden effect written as a plugin (libthorlx_bushing_damper), outside the catalogue.
thorlx_add_test(test_diagnose_plugin_effect diagnose/effect_plugin_diagnosis_test.cpp LABEL diagnosis)
add_dependencies(test_diagnose_plugin_effect thorlx_bushing_damper)
# Every generic family reads its own element with its sign (issue 24, item 4).
thorlx_add_test(test_diagnose_family_signs diagnose/family_sign_test.cpp LABEL diagnosis)
# Lab data: a 1 kHz set, and a null set with a pre-event segment, an offset, mains hum and drift.
thorlx_add_test(test_diagnose_lab_data diagnose/lab_data_diagnosis_test.cpp LABEL diagnosis)
# Hidden effects written into the measured files (a triaxial accelerometer's lag).
thorlx_add_test(test_diagnose_reading_effect diagnose/reading_effect_diagnosis_test.cpp LABEL diagnosis)
# A hidden effect no family has the form of (the plugin's hardening bushing spring): a law learned (about 4 min).
# About 5 min here: a benchmark (label long, scripts/diagnose_benchmark.sh), not CI; the
# plugin-law case (DiagnoseEffectPlugin.LearnsTheLawWithoutAListAndReachesTheFloor) keeps CI on the learned-law path.
thorlx_add_test(test_diagnose_learned_law diagnose/learned_law_test.cpp LABEL long)
add_dependencies(test_diagnose_learned_law thorlx_bushing_damper)
# One hidden-effect case per catalogue effect, and the hidden effects outside the
# catalogue found by the generic families; each case writes its row of a confusion
# matrix (scripts/confusion_matrix.py turns the rows into docs/diagnose_confusion.md).
# Each matrix builds twice: every case (label long: scripts/diagnose_benchmark.sh, not
# CI) and a subset of classes apart (THORLX_CASES; label diagnosis: CI runs it).
function(thorlx_add_matrix_test name source ci_cases)
  thorlx_add_test(${name}_all ${source} LABEL long PREFIX all.)  # its own names: else CI ran the subset twice
  thorlx_add_test(${name} ${source} LABEL diagnosis)
  target_compile_definitions(${name} PRIVATE THORLX_CASES="${ci_cases}")
  foreach(t ${name} ${name}_all)
    target_link_libraries(${t} PRIVATE nlohmann_json::nlohmann_json)
    target_compile_definitions(${t} PRIVATE THORLX_CONFUSION_DIR="${PROJECT_BINARY_DIR}/artifacts/confusion")
  endforeach()
endfunction()
# A tendon law, a joint friction and a sensor offset; a fixture, a sensor lag and a mass.
thorlx_add_matrix_test(test_diagnose_hidden_effect_matrix diagnose/hidden_effect_matrix_test.cpp
                       "achilles_hysteresis,tibia_slider_coulomb,lower_cell_offset")
thorlx_add_matrix_test(test_diagnose_families diagnose/family_effect_test.cpp
                       "compliant_knee_fixture,lower_cell_fz_lag,heavier_foot")
# The diagnosis as a section of the HTML report.
thorlx_add_test(test_diagnose_report diagnose/diagnosis_report_test.cpp)
# The residual's fixed step settled for a fast degree of freedom (a turning knee fixture).
thorlx_add_test(test_diagnose_settle_step diagnose/settle_step_test.cpp)
