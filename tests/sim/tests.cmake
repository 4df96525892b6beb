thorlx_add_test(test_sim_leg_physics sim/leg_physics_test.cpp)
thorlx_add_test(test_sim_polarity sim/polarity_test.cpp)
thorlx_add_test(test_sim_scenario_errors sim/scenario_errors_test.cpp)
# Benchmark, not a test: build it and run it by hand (see README, Benchmarks).
add_executable(sim_benchmark sim/sim_benchmark.cpp)
target_link_libraries(sim_benchmark PRIVATE thorlx::thorlx)
target_compile_definitions(sim_benchmark PRIVATE THORLX_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
thorlx_add_test(test_sim_catalogue sim/catalogue_test.cpp)
# Effect plugins: the example plugin named by a model file, and the tools finding it.
thorlx_add_test(test_sim_effect_plugin sim/effect_plugin_test.cpp)
add_dependencies(test_sim_effect_plugin thorlx_bushing_damper thorlx-sim thorlx-synth)
target_link_libraries(test_sim_effect_plugin PRIVATE thorlx::thorlx)
target_compile_definitions(test_sim_effect_plugin PRIVATE THORLX_SIM_EXE="$<TARGET_FILE:thorlx-sim>"
  THORLX_SYNTH_EXE="$<TARGET_FILE:thorlx-synth>"
  THORLX_BUSHING_PLUGIN_FILE="$<TARGET_FILE:thorlx_bushing_damper>" THORLX_LIBTHORLX_FILE="$<TARGET_FILE:thorlx>")
# The ten tests against reference channels from before dense output (Debian's Simbody).
thorlx_add_test(test_sim_reference_channels sim/reference_channels_test.cpp)
thorlx_add_test(test_sim_family_elements sim/family_elements_test.cpp)
thorlx_add_test(test_sim_work_budget sim/work_budget_test.cpp)
thorlx_add_test(test_parallel sim/parallel_test.cpp)
# A plugin of misbehaving elements (a NaN force, a thrown int): the run's failure names them.
add_library(thorlx_faulty_element MODULE sim/faulty_plugin/faulty_element.cpp)
target_link_libraries(thorlx_faulty_element PRIVATE thorlx)
set_target_properties(thorlx_faulty_element PROPERTIES PREFIX "lib" CXX_VISIBILITY_PRESET hidden)
add_dependencies(test_sim_effect_plugin thorlx_faulty_element)
target_compile_definitions(test_sim_effect_plugin PRIVATE THORLX_FAULTY_PLUGIN_FILE="$<TARGET_FILE:thorlx_faulty_element>")
