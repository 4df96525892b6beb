# Effect plugins (thorlx/effect_plugin.h) shipped with the library: shared
# libraries a model file names with <thorlx:plugin>. They land in one directory
# of the build tree (libthorlx searches it) and in lib/thorlx/effect_plugins when installed.
set(THORLX_EFFECT_PLUGIN_OUTPUT_DIR ${PROJECT_BINARY_DIR}/effect_plugins)

function(thorlx_add_effect_plugin name)
  add_library(${name} MODULE ${ARGN})
  target_link_libraries(${name} PRIVATE thorlx)
  target_compile_options(${name} PRIVATE -Wall -Wextra)
  set_target_properties(${name} PROPERTIES PREFIX "lib" LIBRARY_OUTPUT_DIRECTORY ${THORLX_EFFECT_PLUGIN_OUTPUT_DIR}
                                           CXX_VISIBILITY_PRESET hidden INSTALL_RPATH "$ORIGIN/../..")
  install(TARGETS ${name} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/thorlx/effect_plugins)
endfunction()

thorlx_add_effect_plugin(thorlx_bushing_damper bushing_damper/bushing_damper.cpp)
