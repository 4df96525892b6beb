# The test tree mirrors libthorlx/src. Each folder lists its tests in tests.cmake
# with thorlx_add_test(NAME source...).
find_package(GTest REQUIRED)
include(GoogleTest)

function(thorlx_add_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE thorlx::thorlx GTest::gtest GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/libthorlx/src ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE THORLX_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 120 DISCOVERY_MODE PRE_TEST PROPERTIES TIMEOUT 900)
endfunction()

include(model/tests.cmake OPTIONAL)
include(forces/tests.cmake OPTIONAL)
include(sim/tests.cmake OPTIONAL)
include(io/tests.cmake OPTIONAL)
include(signal/tests.cmake OPTIONAL)
include(compare/tests.cmake OPTIONAL)
include(calibrate/tests.cmake OPTIONAL)
include(embed/tests.cmake OPTIONAL)
include(diagnose/tests.cmake OPTIONAL)
include(stream/tests.cmake OPTIONAL)
include(cli/tests.cmake OPTIONAL)
include(python/tests.cmake OPTIONAL)

# The installed package, as another project sees it (find_package + pkg-config).
add_test(NAME install_and_consume
         COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                 -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/consumer_work
                 -DEXPECT_MINIFIED_PLOTLY=$<TARGET_EXISTS:thorlx_plotly_min> -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run_consumer_test.cmake)
set_tests_properties(install_and_consume PROPERTIES TIMEOUT 600)
