# Embedding: the C++ API (thorlx/embed/leg_instance.h) is part of libthorlx;
# the C ABI (thorlx/thorlx_plugin.h) is its own shared library, thorlx_plugin,
# that a host links or loads with dlopen. Its SOVERSION is the plugin ABI
# version (THORLX_PLUGIN_ABI_VERSION; thorlx_plugin.cpp checks they agree).
list(APPEND THORLX_SOURCES src/embed/leg_instance.cpp)

set(THORLX_PLUGIN_ABI_VERSION 1)
add_library(thorlx_plugin SHARED src/embed/thorlx_plugin.cpp)
add_library(thorlx::thorlx_plugin ALIAS thorlx_plugin)
target_link_libraries(thorlx_plugin PRIVATE thorlx)
target_include_directories(thorlx_plugin
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
         $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_options(thorlx_plugin PRIVATE -Wall -Wextra)
target_compile_definitions(thorlx_plugin PRIVATE THORLX_PLUGIN_BUILD
  THORLX_PLUGIN_SOVERSION=${THORLX_PLUGIN_ABI_VERSION} THORLX_VERSION_STRING="${PROJECT_VERSION}")
# Only the thorlx_* functions are exported; the installed plugin finds libthorlx beside it.
set_target_properties(thorlx_plugin PROPERTIES
  C_VISIBILITY_PRESET hidden CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON
  VERSION ${THORLX_PLUGIN_ABI_VERSION}.0.0 SOVERSION ${THORLX_PLUGIN_ABI_VERSION}
  INSTALL_RPATH "$ORIGIN" LINK_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/embed/thorlx_plugin.map)
target_link_options(thorlx_plugin PRIVATE -Wl,--version-script=${CMAKE_CURRENT_SOURCE_DIR}/src/embed/thorlx_plugin.map)
install(TARGETS thorlx_plugin EXPORT thorlxTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} ${THORLX_NAMELINK}
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# The FMI 2.0 co-simulation FMU (thorlx_leg.fmu) over LegInstance.
include(${CMAKE_CURRENT_LIST_DIR}/fmu/fmu.cmake)
