# ctest fmu_fmpy: makes a venv with FMPy (pinned) if missing, then runs fmu_fmpy_test.py on
# the packaged FMU. Variables: PYTHON, VENV, FMPY_VERSION, FMU, REFERENCE, SOURCE_DIR, WORK_DIR.
include(${SOURCE_DIR}/cmake/ThorlxVenv.cmake)
thorlx_venv(${PYTHON} ${VENV} py)
execute_process(COMMAND ${py} -c "import fmpy, sys; sys.exit(0 if fmpy.__version__ == '${FMPY_VERSION}' else 1)"
                RESULT_VARIABLE have OUTPUT_QUIET ERROR_QUIET)
if(NOT have EQUAL 0)
  execute_process(COMMAND ${py} -m pip install --disable-pip-version-check -q fmpy==${FMPY_VERSION} RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "pip install fmpy==${FMPY_VERSION} into ${VENV} failed (${rc}): it needs PyPI")
  endif()
endif()
file(REMOVE_RECURSE ${WORK_DIR})
file(MAKE_DIRECTORY ${WORK_DIR})
execute_process(COMMAND ${py} ${SOURCE_DIR}/tests/embed/fmu/fmu_fmpy_test.py --fmu ${FMU} --reference ${REFERENCE}
                        --source-dir ${SOURCE_DIR} --work-dir ${WORK_DIR} --fmpy-version ${FMPY_VERSION}
                RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "fmu_fmpy_test.py failed (${rc})")
endif()
