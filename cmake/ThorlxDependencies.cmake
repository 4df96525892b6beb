# All third-party dependencies come from Debian packages (scripts/install_deps.sh).
if(THORLX_SIMBODY STREQUAL "release")
  # scripts/build_simbody_release.sh keeps the build in a cache and links simbody-release to it.
  set(_thorlx_cache "$ENV{THORLX_CACHE_DIR}")
  if(NOT _thorlx_cache)
    if(DEFINED ENV{XDG_CACHE_HOME} AND NOT "$ENV{XDG_CACHE_HOME}" STREQUAL "")
      set(_thorlx_cache "$ENV{XDG_CACHE_HOME}/thorlx")
    else()
      set(_thorlx_cache "$ENV{HOME}/.cache/thorlx")
    endif()
  endif()
  set(THORLX_SIMBODY_PREFIX "${_thorlx_cache}/simbody-release" CACHE PATH
      "Install prefix of the Release Simbody (scripts/build_simbody_release.sh prints it)")
  find_package(Simbody 3.7 CONFIG PATHS "${THORLX_SIMBODY_PREFIX}" NO_DEFAULT_PATH)
  if(NOT Simbody_FOUND)
    message(FATAL_ERROR "THORLX_SIMBODY=release: no Release Simbody under THORLX_SIMBODY_PREFIX="
            "'${THORLX_SIMBODY_PREFIX}'. Build it once with 'bash scripts/build_simbody_release.sh' "
            "(about 10 minutes, cached per machine), or configure with -DTHORLX_SIMBODY=debian "
            "to use Debian's binary libsimbody-dev (assertions on, about 2x slower).")
  endif()
else()
  find_package(Simbody 3.7 REQUIRED CONFIG PATHS /usr NO_DEFAULT_PATH)
endif()
message(STATUS "Simbody ${Simbody_VERSION} (${THORLX_SIMBODY}): ${Simbody_DIR}")
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(PkgConfig REQUIRED)
pkg_check_modules(URDFDOM REQUIRED IMPORTED_TARGET urdfdom)
pkg_check_modules(TINYXML REQUIRED IMPORTED_TARGET tinyxml)
pkg_check_modules(LCM REQUIRED IMPORTED_TARGET lcm)   # streaming (private to the library); lcm.pc needs libglib2.0-dev
find_package(Threads REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(Ceres 2.1 REQUIRED)
find_package(ZLIB REQUIRED)  # gzip for the HTML report's inlined plotly.js
