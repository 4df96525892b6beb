# libFuzzer targets (issue 13): the model-file and scenario readers, the channel
# files (CSV, ISO-MME), the LCM log and stream decoder, and C-ABI call sequences.
# Built only with clang and THORLX_FUZZ=ON (the library then carries the
# fuzzer's coverage instrumentation); fuzz/run_fuzz_test.cmake builds them in a
# build of their own with AddressSanitizer and UndefinedBehaviorSanitizer, seeds
# each from the bundled files and runs it for a bounded time.
foreach(target fuzz_model_file fuzz_scenario_file fuzz_channel_files fuzz_lcm_decoder)
  add_executable(${target} ${target}.cpp)
  target_link_libraries(${target} PRIVATE thorlx::thorlx)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
endforeach()
if(TARGET thorlx_plugin)
  add_executable(fuzz_c_abi fuzz_c_abi.cpp)
  target_include_directories(fuzz_c_abi PRIVATE ${PROJECT_SOURCE_DIR}/libthorlx/include)
  target_link_libraries(fuzz_c_abi PRIVATE thorlx_plugin)
  target_link_options(fuzz_c_abi PRIVATE -fsanitize=fuzzer)
  target_compile_definitions(fuzz_c_abi PRIVATE THORLX_FUZZ_MODEL="${PROJECT_SOURCE_DIR}/models/thorlx_left.urdf")
endif()
