# libthorlx: the THOR-LX leg library. Each module lists its own sources in a
# sources.cmake beside them (appending to THORLX_SOURCES).
set(THORLX_SOURCES src/channel_set.cpp src/install_layout.cpp src/parallel.cpp)
include(src/model/sources.cmake)
include(src/forces/sources.cmake)
include(src/sim/sources.cmake)
include(src/io/sources.cmake OPTIONAL)
include(src/signal/sources.cmake OPTIONAL)
include(src/compare/sources.cmake OPTIONAL)
include(src/calibrate/sources.cmake OPTIONAL)
include(src/embed/sources.cmake OPTIONAL)
include(src/stream/sources.cmake OPTIONAL)
include(src/diagnose/sources.cmake OPTIONAL)
include(src/validate/sources.cmake)

add_library(thorlx SHARED ${THORLX_SOURCES})
add_library(thorlx::thorlx ALIAS thorlx)
if(TARGET thorlx_plotly_min)
  add_dependencies(thorlx thorlx_plotly_min)  # the HTML report reads the minified plotly.js
endif()
target_include_directories(thorlx
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
         $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(thorlx
  PUBLIC ${Simbody_LIBRARIES} Threads::Threads
  PRIVATE PkgConfig::URDFDOM PkgConfig::TINYXML Eigen3::Eigen nlohmann_json::nlohmann_json Ceres::ceres
          PkgConfig::LCM thorlx_lcm_types ZLIB::ZLIB ${CMAKE_DL_LIBS})
target_include_directories(thorlx PUBLIC ${Simbody_INCLUDE_DIR})
if(THORLX_SIMBODY STREQUAL "release")
  # Code that includes Simbody's headers must agree with its NDEBUG (CMakeLists.txt): consumers too.
  target_compile_definitions(thorlx INTERFACE NDEBUG)
endif()
target_compile_options(thorlx PRIVATE -Wall -Wextra)
set_target_properties(thorlx PROPERTIES VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})
# Bundled files: the source tree's for the library in its build directory; for an
# installed copy, found relative to the library (src/install_layout.h), so the install
# tree can be moved anywhere.
file(RELATIVE_PATH THORLX_LIB_TO_DATA "${CMAKE_INSTALL_FULL_LIBDIR}" "${CMAKE_INSTALL_FULL_DATADIR}/thorlx")
target_compile_definitions(thorlx PRIVATE THORLX_DATA_DIR="${THORLX_SOURCE_DATA_DIR}"
                                         THORLX_BUILD_LIBRARY_DIR="${CMAKE_CURRENT_BINARY_DIR}"
                                         THORLX_LIB_TO_DATA="${THORLX_LIB_TO_DATA}"
                                         THORLX_EFFECT_PLUGIN_BUILD_DIR="${PROJECT_BINARY_DIR}/effect_plugins")
target_link_libraries(thorlx PRIVATE ${CMAKE_DL_LIBS})

install(TARGETS thorlx EXPORT thorlxTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} ${THORLX_NAMELINK}
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
if(THORLX_INSTALL_DEVELOPMENT)
  install(DIRECTORY include/thorlx DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endif()

add_subdirectory(effect_plugins)
