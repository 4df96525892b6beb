# ctest driver: install the build tree into a fresh prefix, then MOVE the prefix
# elsewhere (a relocatable install must not care), build the consumer project
# against it with find_package(thorlx) and with pkg-config, run both, and run an
# installed tool on a bundled scenario by name with an empty environment, from a
# folder outside the source and build trees: it must find its library (RUNPATH
# $ORIGIN) and its data (beside the library) in the moved prefix.
# Inputs: -DBUILD_DIR=... -DSOURCE_DIR=... -DWORK_DIR=...
file(REMOVE_RECURSE "${WORK_DIR}")
execute_process(COMMAND ${CMAKE_COMMAND} --install "${BUILD_DIR}" --prefix "${WORK_DIR}/installed"
                RESULT_VARIABLE rc OUTPUT_QUIET)
if(rc)
  message(FATAL_ERROR "cmake --install failed (${rc})")
endif()
file(RENAME "${WORK_DIR}/installed" "${WORK_DIR}/prefix")
set(prefix "${WORK_DIR}/prefix")

# An installed tool, by scenario name, no environment variables, run elsewhere.
file(MAKE_DIRECTORY "${WORK_DIR}/elsewhere")
execute_process(COMMAND env -i "${prefix}/bin/thorlx-sim" ball1 --out run --quiet
                WORKING_DIRECTORY "${WORK_DIR}/elsewhere" RESULT_VARIABLE rc ERROR_VARIABLE err)
if(rc)
  message(FATAL_ERROR "the moved install's thorlx-sim ball1 failed (${rc}): ${err}")
endif()
file(READ "${WORK_DIR}/elsewhere/run/summary.json" summary)
string(JSON scenario_file GET "${summary}" scenario_file)
string(JSON model_file GET "${summary}" model)
file(REAL_PATH "${prefix}" real_prefix)
foreach(f scenario_file model_file)
  file(REAL_PATH "${${f}}" real_f)
  string(FIND "${real_f}" "${real_prefix}/" at)
  if(NOT at EQUAL 0)
    message(FATAL_ERROR "the moved install's thorlx-sim read ${f} ${real_f}, not from its own prefix ${real_prefix}")
  endif()
endforeach()
execute_process(COMMAND ldd "${prefix}/bin/thorlx-sim" OUTPUT_VARIABLE ldd_out)
string(REGEX MATCH "libthorlx\\.so[^\n]*" libline "${ldd_out}")
string(FIND "${libline}" "${real_prefix}/" at)
if(at EQUAL -1)
  message(FATAL_ERROR "the moved install's thorlx-sim loads ${libline}, not the prefix's libthorlx")
endif()
message(STATUS "moved install: thorlx-sim ball1 read ${scenario_file} and loads ${libline}")
# An installed thorlx-compare on the bundled Ball 1 measurement: its report inlines
# the plotly.js minified at build time and installed beside the data.
execute_process(COMMAND env -i "${prefix}/bin/thorlx-compare" --scenarios ball1
                        --measurements "${prefix}/share/thorlx/data/measurements" --out compare --quiet
                WORKING_DIRECTORY "${WORK_DIR}/elsewhere" RESULT_VARIABLE rc OUTPUT_QUIET ERROR_VARIABLE err)
if(rc)
  message(FATAL_ERROR "the moved install's thorlx-compare ball1 failed (${rc}): ${err}")
endif()
file(READ "${WORK_DIR}/elsewhere/compare/report.html" report)
if(EXPECT_MINIFIED_PLOTLY AND NOT report MATCHES "plotly\\.min\\.js, minified at build time")
  message(FATAL_ERROR "the moved install's report does not inline the installed plotly.min.js")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} -S "${SOURCE_DIR}/tests/consumer" -B "${WORK_DIR}/build" -G Ninja
                        -DCMAKE_PREFIX_PATH=${WORK_DIR}/prefix
                        -DTHORLX_EXAMPLE_PLUGIN_SOURCE=${SOURCE_DIR}/libthorlx/effect_plugins/bushing_damper/bushing_damper.cpp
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
execute_process(COMMAND pkg-config --libs --cflags thorlx RESULT_VARIABLE rc OUTPUT_VARIABLE flags
                OUTPUT_STRIP_TRAILING_WHITESPACE)
if(rc OR NOT flags MATCHES "-lthorlx")
  message(FATAL_ERROR "pkg-config thorlx failed: ${flags}")
endif()
execute_process(COMMAND pkg-config --variable=prefix thorlx OUTPUT_VARIABLE pc_prefix OUTPUT_STRIP_TRAILING_WHITESPACE)
file(REAL_PATH "${pc_prefix}" real_pc_prefix)
if(NOT real_pc_prefix STREQUAL real_prefix)
  message(FATAL_ERROR "pkg-config's prefix ${pc_prefix} is not where the package is (${real_prefix})")
endif()
# A consumer built from pkg-config's flags alone (and its libdir as run path).
execute_process(COMMAND pkg-config --variable=libdir thorlx OUTPUT_VARIABLE pc_libdir OUTPUT_STRIP_TRAILING_WHITESPACE)
execute_process(COMMAND pkg-config --variable=datadir thorlx OUTPUT_VARIABLE pc_datadir OUTPUT_STRIP_TRAILING_WHITESPACE)
separate_arguments(flag_list UNIX_COMMAND "${flags}")
execute_process(COMMAND c++ -std=c++17 "${SOURCE_DIR}/tests/consumer/main.cpp" -o "${WORK_DIR}/pc_consumer" ${flag_list}
                        "-DTHORLX_INSTALLED_DATA=\"${pc_datadir}\"" -w -Wl,-rpath,${pc_libdir}
                RESULT_VARIABLE rc ERROR_VARIABLE err)
if(rc)
  message(FATAL_ERROR "building a consumer with pkg-config's flags failed (${rc}): ${err}")
endif()
execute_process(COMMAND "${WORK_DIR}/pc_consumer" RESULT_VARIABLE rc)
if(rc)
  message(FATAL_ERROR "the pkg-config consumer failed (${rc})")
endif()
message(STATUS "consumer built and ran against the installed package; pkg-config: ${flags}")
