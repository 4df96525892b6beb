cmake_minimum_required(VERSION 3.22)
project(thorlx VERSION 0.1.0 LANGUAGES C CXX
        DESCRIPTION "THOR-LX crash-dummy lower leg on Simbody")

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# Which Simbody, and with it whether NDEBUG is defined. Simbody's headers hold inline
# code whose layout depends on NDEBUG, so every file that includes them must agree with
# the library (a mismatch crashes inside SimTK::State): the project follows Simbody.
#   release: Debian's Simbody source built Release by scripts/build_simbody_release.sh
#            into a per-machine cache (NDEBUG, about 2x faster); the default.
#   debian:  Debian's binary libsimbody-dev, built without NDEBUG (its assertions run).
set(THORLX_SIMBODY "release" CACHE STRING "Simbody to build against: release (cached Release build of Debian's source) or debian (the binary package)")
set_property(CACHE THORLX_SIMBODY PROPERTY STRINGS release debian)
if(NOT THORLX_SIMBODY MATCHES "^(release|debian)$")
  message(FATAL_ERROR "THORLX_SIMBODY must be 'release' or 'debian', got '${THORLX_SIMBODY}'")
endif()
foreach(cfg RELEASE RELWITHDEBINFO MINSIZEREL)
  string(REPLACE "-DNDEBUG" "" CMAKE_CXX_FLAGS_${cfg} "${CMAKE_CXX_FLAGS_${cfg}}")
  string(REPLACE "-DNDEBUG" "" CMAKE_C_FLAGS_${cfg} "${CMAKE_C_FLAGS_${cfg}}")
endforeach()
if(THORLX_SIMBODY STREQUAL "release")
  add_compile_definitions(NDEBUG)  # every build type: Simbody's (and Eigen's) assertions off
  # Installed libraries and tools find the cached Simbody, not Debian's binary of the same soname.
  set(CMAKE_INSTALL_RPATH_USE_LINK_PATH ON)
endif()
# A wheel (pyproject.toml) carries what Python needs at run time and nothing of the
# build machine: the Release Simbody's libraries beside libthorlx, found by $ORIGIN
# alone (no RUNPATH into ~/.cache), and no headers, CMake or pkg-config files.
option(THORLX_BUNDLE_SIMBODY "Install the Release Simbody's libraries beside libthorlx (for a wheel)" OFF)
option(THORLX_INSTALL_DEVELOPMENT "Install the headers and the CMake and pkg-config package files" ON)
if(THORLX_BUNDLE_SIMBODY)
  if(NOT THORLX_SIMBODY STREQUAL "release")
    message(FATAL_ERROR "THORLX_BUNDLE_SIMBODY=ON bundles the Release Simbody; THORLX_SIMBODY is '${THORLX_SIMBODY}'")
  endif()
  set(CMAKE_INSTALL_RPATH_USE_LINK_PATH OFF)
endif()
set(THORLX_NAMELINK "")  # the unversioned libNAME.so link is for linkers: a development file
if(NOT THORLX_INSTALL_DEVELOPMENT)
  set(THORLX_NAMELINK NAMELINK_SKIP)
endif()

include(GNUInstallDirs)
# Relocatable install: installed tools and libraries find libthorlx beside them
# ($ORIGIN, RUNPATH), wherever the prefix is moved.
file(RELATIVE_PATH THORLX_BIN_TO_LIB "${CMAKE_INSTALL_FULL_BINDIR}" "${CMAKE_INSTALL_FULL_LIBDIR}")
set(CMAKE_INSTALL_RPATH "$ORIGIN/${THORLX_BIN_TO_LIB};$ORIGIN")
include(cmake/ThorlxDependencies.cmake)
if(THORLX_BUNDLE_SIMBODY)
  foreach(lib SimTKcommon SimTKmath SimTKsimbody)
    install(FILES "$<TARGET_SONAME_FILE:${lib}>" DESTINATION ${CMAKE_INSTALL_LIBDIR})  # the file its soname names
  endforeach()
endif()

option(THORLX_BUILD_TESTS "Build the GoogleTest suite" ON)
option(THORLX_BUILD_APPS "Build the command-line tools" ON)

# Sanitizers for everything this project compiles, e.g. -DTHORLX_SANITIZE=address,undefined
# (ON means that pair). The ctest test embed_sanitizers builds the embedding tests this way in
# a build directory of its own. Debian's Simbody is not instrumented: errors inside it go
# unseen, and memory it allocates is not tracked.
set(THORLX_SANITIZE "" CACHE STRING "Sanitizers to build with (-fsanitize=...), e.g. address,undefined; empty: none")
if(THORLX_SANITIZE)
  if(THORLX_SANITIZE STREQUAL "ON" OR THORLX_SANITIZE STREQUAL "TRUE" OR THORLX_SANITIZE STREQUAL "1")
    set(THORLX_SANITIZE "address,undefined" CACHE STRING "" FORCE)
  endif()
  add_compile_options(-fsanitize=${THORLX_SANITIZE} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${THORLX_SANITIZE})
endif()

# libFuzzer targets (fuzz/): clang only; everything compiled here then carries the
# fuzzer's coverage instrumentation. Use with THORLX_SANITIZE=address,undefined.
option(THORLX_FUZZ "Build the libFuzzer targets in fuzz/ (clang)" OFF)
if(THORLX_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "THORLX_FUZZ needs clang (-DCMAKE_CXX_COMPILER=clang++), not ${CMAKE_CXX_COMPILER_ID}")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
  # Not clang's object-size check: Simbody's Mat rows are strided views into the
  # matrix (SimTKcommon/internal/Mat.h), which it reports on the bundled model itself.
  add_compile_options(-fno-sanitize=object-size)
endif()

# Where the bundled model files, scenarios and channel table live; tests and apps
# use this so they run from the build tree without installing.
set(THORLX_SOURCE_DATA_DIR "${PROJECT_SOURCE_DIR}")

add_subdirectory(libthorlx)
if(THORLX_BUILD_APPS)
  add_subdirectory(apps)
endif()
# The Python package (python/): pybind11 from Debian; not in sanitizer or fuzzing
# builds (an instrumented module would need its runtime preloaded into Python).
if(THORLX_SANITIZE OR THORLX_FUZZ)
  set(thorlx_python_default OFF)
else()
  set(thorlx_python_default ON)
endif()
option(THORLX_BUILD_PYTHON "Build the Python package thorlx (python/, needs pybind11-dev)" ${thorlx_python_default})
if(THORLX_BUILD_PYTHON)
  add_subdirectory(python)
endif()
if(THORLX_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(THORLX_FUZZ)
  add_subdirectory(fuzz)
endif()

# --- install: CMake package + pkg-config -----------------------------------
if(THORLX_INSTALL_DEVELOPMENT)
  include(CMakePackageConfigHelpers)
  configure_package_config_file(cmake/thorlxConfig.cmake.in
    "${PROJECT_BINARY_DIR}/thorlxConfig.cmake"
    INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/thorlx
    PATH_VARS CMAKE_INSTALL_DATADIR)
  write_basic_package_version_file("${PROJECT_BINARY_DIR}/thorlxConfigVersion.cmake"
    COMPATIBILITY SameMinorVersion)
  install(FILES "${PROJECT_BINARY_DIR}/thorlxConfig.cmake" "${PROJECT_BINARY_DIR}/thorlxConfigVersion.cmake"
    cmake/thorlxEffectPlugin.cmake DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/thorlx)
  install(EXPORT thorlxTargets NAMESPACE thorlx:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/thorlx)
  # pkg-config users get the same Simbody and NDEBUG setting as the library.
  if(THORLX_SIMBODY STREQUAL "release")
    set(THORLX_PC_NDEBUG "-DNDEBUG")
    set(THORLX_PC_SIMBODY_LIBS "-L${THORLX_SIMBODY_PREFIX}/lib -Wl,-rpath,${THORLX_SIMBODY_PREFIX}/lib")
  endif()
  # prefix relative to the .pc file (${pcfiledir}): the package works wherever it is moved.
  file(RELATIVE_PATH THORLX_PC_TO_PREFIX "${CMAKE_INSTALL_FULL_LIBDIR}/pkgconfig" "${CMAKE_INSTALL_PREFIX}")
  configure_file(cmake/thorlx.pc.in "${PROJECT_BINARY_DIR}/thorlx.pc" @ONLY)
  install(FILES "${PROJECT_BINARY_DIR}/thorlx.pc" DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
endif()
install(DIRECTORY models data DESTINATION ${CMAKE_INSTALL_DATADIR}/thorlx)
