# ctest driver: install the build tree into a fresh prefix, build the consumer
# project against it with find_package(thorlx), run it, and check pkg-config.
# Inputs: -DBUILD_DIR=... -DSOURCE_DIR=... -DWORK_DIR=...
file(REMOVE_RECURSE "${WORK_DIR}")
execute_process(COMMAND ${CMAKE_COMMAND} --install "${BUILD_DIR}" --prefix "${WORK_DIR}/prefix"
                RESULT_VARIABLE rc OUTPUT_QUIET)
if(rc)
  message(FATAL_ERROR "cmake --install failed (${rc})")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} -S "${SOURCE_DIR}/tests/consumer" -B "${WORK_DIR}/build" -G Ninja
                        -DCMAKE_PREFIX_PATH=${WORK_DIR}/prefix
                        -DTHORLX_EXAMPLE_PLUGIN_SOURCE=${SOURCE_DIR}/libthorlx/plugins/bushing_damper/bushing_damper.cpp
                        RESULT_VARIABLE rc)
if(rc)
  message(FATAL_ERROR "configuring the consumer with find_package(thorlx) failed (${rc})")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} --build "${WORK_DIR}/build" RESULT_VARIABLE rc)
if(rc)
  message(FATAL_ERROR "building the consumer failed (${rc})")
endif()
execute_process(COMMAND "${WORK_DIR}/build/consumer" RESULT_VARIABLE rc)
if(rc)
  message(FATAL_ERROR "the consumer failed (${rc})")
endif()
execute_process(COMMAND "${WORK_DIR}/build/plugin_consumer" RESULT_VARIABLE rc)
if(rc)
  message(FATAL_ERROR "the plugin consumer (C, thorlx::thorlx_plugin) failed (${rc})")
endif()
execute_process(COMMAND nm -D --defined-only "${WORK_DIR}/build/libconsumer_effects.so" OUTPUT_VARIABLE syms RESULT_VARIABLE rc)
if(rc OR NOT syms MATCHES "thorlx_register_effects" OR NOT syms MATCHES "thorlx_effect_plugin_abi_version")
  message(FATAL_ERROR "the out-of-tree effect plugin does not export its entry points: ${syms}")
endif()
set(ENV{PKG_CONFIG_PATH} "${WORK_DIR}/prefix/lib/pkgconfig:${WORK_DIR}/prefix/lib/x86_64-linux-gnu/pkgconfig")
execute_process(COMMAND pkg-config --libs --cflags thorlx RESULT_VARIABLE rc OUTPUT_VARIABLE flags)
if(rc OR NOT flags MATCHES "-lthorlx")
  message(FATAL_ERROR "pkg-config thorlx failed: ${flags}")
endif()
message(STATUS "consumer built and ran against the installed package; pkg-config: ${flags}")
