thorlx_add_test(test_diagnose_noise_floor diagnose/noise_floor_test.cpp)
thorlx_add_test(test_diagnose_hidden_effects diagnose/diagnose_test.cpp)
# A hidden effect written as a plugin (libthorlx_bushing_damper), outside the catalogue.
thorlx_add_test(test_diagnose_plugin_effect diagnose/effect_plugin_diagnosis_test.cpp)
add_dependencies(test_diagnose_plugin_effect thorlx_bushing_damper)
# One hidden-effect case per catalogue effect; each writes its row of the confusion
# matrix (scripts/confusion_matrix.py turns the rows into docs/diagnose_confusion.md).
thorlx_add_test(test_diagnose_hidden_effect_matrix diagnose/hidden_effect_matrix_test.cpp)
target_link_libraries(test_diagnose_hidden_effect_matrix PRIVATE nlohmann_json::nlohmann_json)
target_compile_definitions(test_diagnose_hidden_effect_matrix PRIVATE
  THORLX_CONFUSION_DIR="${PROJECT_BINARY_DIR}/artifacts/confusion")
# Hidden effects outside the catalogue, found by the generic families; rows of the families' confusion matrix.
thorlx_add_test(test_diagnose_families diagnose/family_effect_test.cpp)
target_link_libraries(test_diagnose_families PRIVATE nlohmann_json::nlohmann_json)
target_compile_definitions(test_diagnose_families PRIVATE THORLX_CONFUSION_DIR="${PROJECT_BINARY_DIR}/artifacts/confusion")
# The diagnosis as a section of the HTML report.
thorlx_add_test(test_diagnose_report diagnose/diagnosis_report_test.cpp)
