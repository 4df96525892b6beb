# Channel data-set I/O: ISO-MME, CSV, units.
thorlx_add_test(test_io_units io/units_test.cpp)
thorlx_add_test(test_io_iso_mme io/iso_mme_test.cpp)
thorlx_add_test(test_io_channel_csv io/channel_csv_test.cpp)
thorlx_add_test(test_io_output_folder io/output_folder_test.cpp)
# The tools keeping the output protocol under failure (runs them as programs).
thorlx_add_test(test_io_tool_outputs io/tool_outputs_test.cpp)
add_dependencies(test_io_tool_outputs thorlx-sim thorlx-synth thorlx-compare thorlx-calibrate thorlx-diagnose thorlx-monitor)
target_link_libraries(test_io_tool_outputs PRIVATE nlohmann_json::nlohmann_json)
target_compile_definitions(test_io_tool_outputs PRIVATE THORLX_SIM_EXE="$<TARGET_FILE:thorlx-sim>"
  THORLX_SYNTH_EXE="$<TARGET_FILE:thorlx-synth>" THORLX_COMPARE_EXE="$<TARGET_FILE:thorlx-compare>"
  THORLX_CALIBRATE_EXE="$<TARGET_FILE:thorlx-calibrate>" THORLX_DIAGNOSE_EXE="$<TARGET_FILE:thorlx-diagnose>"
  THORLX_MONITOR_EXE="$<TARGET_FILE:thorlx-monitor>")
