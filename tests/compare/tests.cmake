# The HTML report; its browser test (Debian's chromium) keeps the page and a
# screenshot in the build tree under artifacts/.
thorlx_add_test(test_compare_html_report compare/html_report_test.cpp)
target_compile_definitions(test_compare_html_report PRIVATE THORLX_ARTIFACT_DIR="${CMAKE_BINARY_DIR}/artifacts")

# The compare core: measurement sets, matching, processing, time zero, rating,
# failure windows, phases, error kinds, totals, JSON; and the thorlx-compare tool.
thorlx_add_test(test_compare_measurement_set compare/measurement_set_test.cpp)
thorlx_add_test(test_compare_processing compare/processing_test.cpp)
thorlx_add_test(test_compare_repeats compare/repeats_test.cpp)
thorlx_add_test(test_compare_failure_windows compare/failure_windows_test.cpp)
thorlx_add_test(test_compare_totals compare/totals_test.cpp)
target_link_libraries(test_compare_totals PRIVATE nlohmann_json::nlohmann_json)
# The tool itself, run from the test with std::system.
thorlx_add_test(test_compare_tool compare/compare_tool_test.cpp)
target_link_libraries(test_compare_tool PRIVATE nlohmann_json::nlohmann_json)
target_compile_definitions(test_compare_tool PRIVATE THORLX_COMPARE_EXE="$<TARGET_FILE:thorlx-compare>")
add_dependencies(test_compare_tool thorlx-compare)
# Benchmark, not a test: the whole per-channel comparison of 20 channels x 1200 samples.
add_executable(compare_benchmark compare/compare_benchmark.cpp)
target_link_libraries(compare_benchmark PRIVATE thorlx::thorlx)
# The Tibia Index and the peaks labs report.
thorlx_add_test(test_compare_injury_criteria compare/injury_criteria_test.cpp)
