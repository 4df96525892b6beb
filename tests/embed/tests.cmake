# Embedding: the C++ API (LegInstance) and the C plugin ABI (thorlx_plugin).
thorlx_add_test(test_embed_leg_instance embed/leg_instance_test.cpp)
thorlx_add_test(test_embed_plugin embed/plugin_equivalence_test.cpp embed/plugin_threads_test.cpp
                embed/plugin_misuse_test.cpp)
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
# build directory of their own (the first run builds libthorlx there: several minutes at -j1).
if(NOT THORLX_SANITIZE)
  add_test(NAME embed_sanitizers
           COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DWORK_DIR=${PROJECT_BINARY_DIR}/sanitize
                   -DGENERATOR=${CMAKE_GENERATOR}
                   -DSIMBODY=${THORLX_SIMBODY} -DSIMBODY_PREFIX=${THORLX_SIMBODY_PREFIX} -P ${CMAKE_CURRENT_SOURCE_DIR}/embed/run_sanitizer_test.cmake)
  # COST, in seconds as ctest records it (about 430 s in a fresh clone, its build included):
  # without earlier timings ctest would start it last, alone; its minutes of building are
  # better spent beside the other tests. ctest averages this value into its cost data, so it
  # must be a real duration, not a large priority number.
  set_tests_properties(embed_sanitizers PROPERTIES TIMEOUT 3600 LABELS sanitizers COST 430)
endif()
# Benchmark, not a test: build it and run it by hand (docs/embedding.md, Cost).
add_executable(embed_benchmark embed/embed_benchmark.cpp)
target_link_libraries(embed_benchmark PRIVATE thorlx_plugin)
# The FMI 2.0 FMU.
include(embed/fmu/tests.cmake)
