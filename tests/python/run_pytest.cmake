# ctest python_package: makes a venv of the build tree with the pinned PyPI
# packages of python/requirements.txt (again only when that file changes), then
# runs pytest on tests/python against the build tree's package.
# Variables: PYTHON, VENV, SOURCE_DIR, PACKAGE_DIR (<build>/python), SIM (thorlx-sim).
include(${SOURCE_DIR}/cmake/ThorlxVenv.cmake)
thorlx_venv(${PYTHON} ${VENV} py)
file(SHA256 ${SOURCE_DIR}/python/requirements.txt wanted)
set(stamp ${VENV}/thorlx-requirements.sha256)
set(have "")
if(EXISTS ${stamp})
  file(READ ${stamp} have)
endif()
if(NOT have STREQUAL wanted)
  execute_process(COMMAND ${py} -m pip install --disable-pip-version-check -q -r ${SOURCE_DIR}/python/requirements.txt
                  RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "pip install -r python/requirements.txt into ${VENV} failed (${rc}): it needs PyPI")
  endif()
  file(WRITE ${stamp} "${wanted}")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} -E env PYTHONPATH=${PACKAGE_DIR} THORLX_SIM=${SIM} PYTHONDONTWRITEBYTECODE=1
                        ${py} -m pytest -q -p no:cacheprovider ${SOURCE_DIR}/tests/python
                WORKING_DIRECTORY ${SOURCE_DIR} RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "pytest tests/python failed (${rc})")
endif()
