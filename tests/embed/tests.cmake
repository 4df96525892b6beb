# Embedding: the C++ API (LegInstance) and the C plugin ABI (thorlx_plugin).
thorlx_add_test(test_embed_leg_instance embed/leg_instance_test.cpp)
thorlx_add_test(test_embed_plugin embed/c_abi_plugin_equivalence_test.cpp embed/c_abi_plugin_threads_test.cpp
                embed/c_abi_plugin_misuse_test.cpp)
target_link_libraries(test_embed_plugin PRIVATE thorlx_plugin)
# The C host example (apps/thorlx-host-example), run as a host would run it.
if(TARGET thorlx-host-example)
  thorlx_add_test(test_embed_host_example embed/host_example_test.cpp)
  add_dependencies(test_embed_host_example thorlx-host-example thorlx_plugin)
  target_compile_definitions(test_embed_host_example PRIVATE
    THORLX_HOST_EXAMPLE="$<TARGET_FILE:thorlx-host-example>" THORLX_PLUGIN_FILE="$<TARGET_FILE:thorlx_plugin>"
    THORLX_TEST_WORK_DIR="${CMAKE_CURRENT_BINARY_DIR}")
endif()
# The embedding tests again, built with AddressSanitizer and UndefinedBehaviorSanitizer in a
# build directory of their own (the first run builds libthorlx there: several minutes at -j2).
# With clang (scripts/install_deps.sh installs it) that build is also the fuzzing build, and
# fuzz_smoke then runs every libFuzzer target in it for a bounded time (issue 13).
if(NOT THORLX_SANITIZE)
  find_program(THORLX_CLANG_CXX clang++)
  find_program(THORLX_CLANG_C clang)
  set(sanitize_dir ${PROJECT_BINARY_DIR}/sanitize)
  set(clang_args)
  if(THORLX_CLANG_CXX AND THORLX_CLANG_C)
    set(sanitize_dir ${PROJECT_BINARY_DIR}/sanitize-clang)
    set(clang_args -DCLANG_CXX=${THORLX_CLANG_CXX} -DCLANG_C=${THORLX_CLANG_C})
  endif()
  add_test(NAME embed_sanitizers
           COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DWORK_DIR=${sanitize_dir}
                   -DGENERATOR=${CMAKE_GENERATOR} ${clang_args}
                   -DSIMBODY=${THORLX_SIMBODY} -DSIMBODY_PREFIX=${THORLX_SIMBODY_PREFIX} -P ${CMAKE_CURRENT_SOURCE_DIR}/embed/run_sanitizer_test.cmake)
  # COST, in seconds as ctest records it (about 430 s in a fresh clone, its build included):
  # without earlier timings ctest would start it last, alone; its minutes of building are
  # better spent beside the other tests. ctest averages this value into its cost data, so it
  # must be a real duration, not a large priority number.
  set_tests_properties(embed_sanitizers PROPERTIES TIMEOUT 3600 LABELS "build;sanitizers" COST 430)
  # Each fuzz target for 20 s, seeded from the bundled files; a crash, sanitizer report, hang
  # or runaway allocation fails the test, with the input kept in <dir>/findings/. Without
  # clang this fails with the reason (scripts/fuzz.sh: needs clang++), never silently passes.
  add_test(NAME fuzz_smoke COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/fuzz.sh --build ${sanitize_dir} 20)
  set_tests_properties(fuzz_smoke PROPERTIES DEPENDS embed_sanitizers TIMEOUT 1800 LABELS "build;sanitizers" COST 150)
endif()
# Benchmark, not a test: build it and run it by hand (docs/embedding.md, Cost).
add_executable(embed_benchmark embed/embed_benchmark.cpp)
target_link_libraries(embed_benchmark PRIVATE thorlx_plugin)
# The FMI 2.0 FMU.
include(embed/fmu/tests.cmake)
