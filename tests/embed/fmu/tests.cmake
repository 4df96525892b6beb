# The FMU (libthorlx/src/embed/fmu): its binary through the fmi2* functions, and the packaged
# thorlx_leg.fmu in FMPy, an independent FMI importer from PyPI.
if(TARGET thorlx_fmu_package)
  # As thorlx_add_test, with the ctest names prefixed "fmu." (ctest -R fmu runs them all).
  add_executable(test_fmu_api embed/fmu/fmu_api_test.cpp)
  target_link_libraries(test_fmu_api PRIVATE thorlx::thorlx GTest::gtest GTest::gtest_main)
  gtest_discover_tests(test_fmu_api TEST_PREFIX "fmu." DISCOVERY_TIMEOUT 120 DISCOVERY_MODE PRE_TEST
                       PROPERTIES TIMEOUT 900)
  add_dependencies(test_fmu_api thorlx_fmu_package)
  target_include_directories(test_fmu_api PRIVATE ${PROJECT_SOURCE_DIR}/libthorlx/src/embed/fmu)
  target_link_libraries(test_fmu_api PRIVATE ${CMAKE_DL_LIBS})
  target_compile_definitions(test_fmu_api PRIVATE THORLX_FMU_DIR="${THORLX_FMU_DIR}")

  # The same run as the FMPy test's, straight through LegInstance.
  add_executable(fmu_reference embed/fmu/fmu_reference.cpp)
  target_link_libraries(fmu_reference PRIVATE thorlx::thorlx)

  # FMPy in a venv of the build tree (created on the first run; pip needs PyPI).
  set(THORLX_FMPY_VERSION 0.3.32)
  if(EXISTS /usr/bin/python3)
    set(THORLX_FMU_PYTHON /usr/bin/python3)  # Debian's, for which install_deps.sh installs python3-venv
  else()
    find_package(Python3 REQUIRED COMPONENTS Interpreter)
    set(THORLX_FMU_PYTHON ${Python3_EXECUTABLE})
  endif()
  add_test(NAME fmu_fmpy
           COMMAND ${CMAKE_COMMAND} -DPYTHON=${THORLX_FMU_PYTHON} -DVENV=${PROJECT_BINARY_DIR}/fmu/venv
                   -DFMPY_VERSION=${THORLX_FMPY_VERSION} -DFMU=${THORLX_FMU_FILE}
                   -DREFERENCE=$<TARGET_FILE:fmu_reference> -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                   -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/fmu_fmpy_work
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/embed/fmu/run_fmpy_test.cmake)
  set_tests_properties(fmu_fmpy PROPERTIES TIMEOUT 900 LABELS build)
endif()

# docs/embedding.md's variables table is the FMU's own (thorlx-fmu-describe --markdown).
add_test(NAME fmu.docs COMMAND thorlx-fmu-describe --check-doc ${PROJECT_SOURCE_DIR}/data/channels/thorlx_channels.csv
                               ${PROJECT_SOURCE_DIR}/docs/embedding.md)
