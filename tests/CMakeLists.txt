# The test tree mirrors libthorlx/src. Each folder lists its tests in tests.cmake
# with thorlx_add_test(NAME source... [LABEL label]).
#
# Labels by cost (docs/testing.md): unlabelled tests take seconds; "diagnosis" are
# whole diagnoses (tens of seconds each); "build" build something of their own (the
# sanitizer tree, the fuzz targets, the wheel, the installed package: minutes);
# "long" is the full hidden-effect matrix, a benchmark that CI leaves out
# (scripts/diagnose_benchmark.sh runs it). A developer's fast loop:
#   ctest --preset release -LE 'long|diagnosis|build'
find_package(GTest REQUIRED)
include(GoogleTest)

function(thorlx_add_test name)
  cmake_parse_arguments(T "" "LABEL;PREFIX" "" ${ARGN})
  add_executable(${name} ${T_UNPARSED_ARGUMENTS})
  target_link_libraries(${name} PRIVATE thorlx::thorlx GTest::gtest GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/libthorlx/src ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE THORLX_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  set(labels)
  if(T_LABEL)
    set(labels LABELS ${T_LABEL})
  endif()
  # PREFIX: a second build of the same tests (a matrix's every case) gets names of its own;
  # ctest sets a test's properties by name, so two tests of one name share one label.
  set(prefix)
  if(T_PREFIX)
    set(prefix TEST_PREFIX ${T_PREFIX})
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 120 DISCOVERY_MODE PRE_TEST ${prefix} PROPERTIES TIMEOUT 900 ${labels})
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
include(validate/tests.cmake)
include(stream/tests.cmake OPTIONAL)
include(cli/tests.cmake OPTIONAL)
include(python/tests.cmake OPTIONAL)

# The installed package, as another project sees it (find_package + pkg-config).
add_test(NAME install_and_consume
         COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                 -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/consumer_work
                 -DEXPECT_MINIFIED_PLOTLY=$<TARGET_EXISTS:thorlx_plotly_min> -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run_consumer_test.cmake)
set_tests_properties(install_and_consume PROPERTIES TIMEOUT 600 LABELS build)
