# ctest driver: configure a build of its own with THORLX_SANITIZE=address,undefined,
# build the embedding tests in it and run them. The build directory is kept, so a
# second run only rebuilds what changed.
# With clang (-DCLANG_CXX=..., -DCLANG_C=...) the build also carries the libFuzzer
# coverage instrumentation (THORLX_FUZZ=ON), so the fuzz targets (test fuzz_smoke,
# run after this one) build in it without compiling libthorlx a second time.
# Inputs: -DSOURCE_DIR=... -DWORK_DIR=... -DGENERATOR=... -DSIMBODY=release|debian -DSIMBODY_PREFIX=...
# (the same Simbody as the main build)
set(compiler)
if(CLANG_CXX)
  set(compiler -DCMAKE_CXX_COMPILER=${CLANG_CXX} -DCMAKE_C_COMPILER=${CLANG_C} -DTHORLX_FUZZ=ON)
endif()
if(NOT EXISTS "${WORK_DIR}/CMakeCache.txt")
  execute_process(COMMAND ${CMAKE_COMMAND} -S "${SOURCE_DIR}" -B "${WORK_DIR}" -G "${GENERATOR}"
                          -DCMAKE_BUILD_TYPE=RelWithDebInfo -DTHORLX_SANITIZE=address,undefined ${compiler}
                          -DTHORLX_SIMBODY=${SIMBODY} -DTHORLX_SIMBODY_PREFIX=${SIMBODY_PREFIX}
                  RESULT_VARIABLE rc)
  if(rc)
    message(FATAL_ERROR "configuring the sanitizer build failed (${rc})")
  endif()
endif()
set(tests test_embed_plugin test_embed_leg_instance test_embed_host_example test_fmu_api)
execute_process(COMMAND ${CMAKE_COMMAND} --build "${WORK_DIR}" -j2 --target ${tests} RESULT_VARIABLE rc)
if(rc)
  message(FATAL_ERROR "building the embedding tests with sanitizers failed (${rc})")
endif()
# Simbody's own allocations are not instrumented and some live until exit: no leak check.
set(env ASAN_OPTIONS=detect_leaks=0:abort_on_error=0:halt_on_error=1
        UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1)
foreach(t ${tests})
  execute_process(COMMAND ${CMAKE_COMMAND} -E env ${env} "${WORK_DIR}/tests/${t}" RESULT_VARIABLE rc
                  OUTPUT_VARIABLE out ERROR_VARIABLE err)
  string(REGEX MATCH "\\[  PASSED  \\] [0-9]+ tests?" passed "${out}")
  message(STATUS "${t} under AddressSanitizer and UndefinedBehaviorSanitizer: ${passed}")
  if(rc OR err MATCHES "runtime error|AddressSanitizer")
    message(FATAL_ERROR "${t} failed under the sanitizers (${rc}):\n${out}\n${err}")
  endif()
endforeach()
