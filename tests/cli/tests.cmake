# The tools' one command-line layer: the parser, and every tool's --help against
# what it accepts (runs the tools as programs).
if(TARGET thorlx_cli)
  thorlx_add_test(test_cli_command_line cli/command_line_test.cpp)
  target_link_libraries(test_cli_command_line PRIVATE thorlx_cli)
  add_dependencies(test_cli_command_line thorlx-sim thorlx-synth thorlx-compare thorlx-calibrate thorlx-diagnose thorlx-monitor)
  target_compile_definitions(test_cli_command_line PRIVATE THORLX_SIM_EXE="$<TARGET_FILE:thorlx-sim>"
    THORLX_SYNTH_EXE="$<TARGET_FILE:thorlx-synth>" THORLX_COMPARE_EXE="$<TARGET_FILE:thorlx-compare>"
    THORLX_CALIBRATE_EXE="$<TARGET_FILE:thorlx-calibrate>" THORLX_DIAGNOSE_EXE="$<TARGET_FILE:thorlx-diagnose>"
    THORLX_MONITOR_EXE="$<TARGET_FILE:thorlx-monitor>")
endif()
