# ctest python_wheel: the one pip line of the README, as a user on a fresh machine runs it.
#   1. `pip wheel` of the source tree (PEP 517 with build isolation: scikit-build-core and
#      pybind11 from PyPI, the project's own CMake; scratch build folder WORK/build);
#   2. the wheel installed into a fresh venv with nothing else but its dependency (NumPy);
#   3. tests/python/check_wheel.py, run by that venv's Python under `env -i` from a folder
#      outside the repository: what the wheel holds, where its libraries load from, and a
#      run of every bundled scenario equal bit for bit to the build tree's thorlx-sim.
# Variables: PYTHON, SOURCE_DIR, WORK (a folder of the build tree), SIM (thorlx-sim).
include(${SOURCE_DIR}/cmake/ThorlxVenv.cmake)
file(REMOVE_RECURSE ${WORK}/dist ${WORK}/venv ${WORK}/run)
file(MAKE_DIRECTORY ${WORK}/run)
thorlx_venv(${PYTHON} ${WORK}/venv py)

function(step what)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "python_wheel: ${what} failed (${rc})")
  endif()
endfunction()

string(TIMESTAMP t0 "%s")
step("pip wheel ${SOURCE_DIR}" ${py} -m pip wheel --disable-pip-version-check --no-deps -q -w ${WORK}/dist
     --config-settings=build-dir=${WORK}/build ${SOURCE_DIR})
string(TIMESTAMP t1 "%s")
math(EXPR built "${t1} - ${t0}")
file(GLOB wheel ${WORK}/dist/thorlx-*.whl)
list(LENGTH wheel n)
if(NOT n EQUAL 1)
  message(FATAL_ERROR "python_wheel: expected one wheel in ${WORK}/dist, found ${n}: ${wheel}")
endif()
file(SIZE ${wheel} bytes)
message(STATUS "python_wheel: built ${wheel} (${bytes} bytes) in ${built} s")
step("pip install ${wheel}" ${py} -m pip install --disable-pip-version-check -q ${wheel})
step("check_wheel.py" env -i PATH=/usr/bin:/bin HOME=${WORK}/run ${py} ${SOURCE_DIR}/tests/python/check_wheel.py
     ${wheel} ${SIM} ${WORK}/run)
