# The FMU (libthorlx/src/embed/fmu): its binary through the fmi2* functions.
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

endif()
