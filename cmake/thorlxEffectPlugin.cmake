# thorlx_add_effect_plugin(NAME source...): an effect plugin (thorlx/effect_plugin.h)
# built outside libthorlx's tree, against the installed package:
#   find_package(thorlx REQUIRED)
#   thorlx_add_effect_plugin(my_effects my_effects.cpp)
# gives libmy_effects.so, which a model file names with
#   <thorlx:plugin name="my_effects" library="my_effects" .../>
# (found through $THORLX_EFFECT_PLUGIN_PATH, the model file's directory, or a path).
# Only the two entry points THORLX_EFFECT_PLUGIN defines are exported.
function(thorlx_add_effect_plugin name)
  add_library(${name} MODULE ${ARGN})
  target_link_libraries(${name} PRIVATE thorlx::thorlx)
  set_target_properties(${name} PROPERTIES PREFIX "lib" CXX_VISIBILITY_PRESET hidden CXX_STANDARD 17)
endfunction()
