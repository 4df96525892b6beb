thorlx_add_test(test_diagnose_hidden_effects diagnose/diagnose_test.cpp)
# A hidden effect written as a plugin (libthorlx_bushing_damper), outside the catalogue.
thorlx_add_test(test_diagnose_plugin_effect diagnose/plugin_effect_test.cpp)
add_dependencies(test_diagnose_plugin_effect thorlx_bushing_damper)
