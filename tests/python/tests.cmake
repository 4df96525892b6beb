# The Python package (python/), by pytest in a venv of the build tree (PyPI, pinned).
if(THORLX_BUILD_PYTHON AND THORLX_BUILD_APPS)
  add_test(NAME python_package
           COMMAND ${CMAKE_COMMAND} -DPYTHON=${THORLX_PYTHON_EXECUTABLE} -DVENV=${PROJECT_BINARY_DIR}/python-venv
                   -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DPACKAGE_DIR=${PROJECT_BINARY_DIR}/python
                   -DSIM=$<TARGET_FILE:thorlx-sim> -P ${CMAKE_CURRENT_SOURCE_DIR}/python/run_pytest.cmake)
  set_tests_properties(python_package PROPERTIES TIMEOUT 1200 LABELS build)
endif()
# The wheel that `pip install .` builds, installed into a fresh venv and run on its own:
# a full build of the library through scikit-build-core, so minutes (tests/python/wheel_test.cmake).
if(THORLX_BUILD_PYTHON AND THORLX_BUILD_APPS AND THORLX_SIMBODY STREQUAL "release")
  add_test(NAME python_wheel
           COMMAND ${CMAKE_COMMAND} -DPYTHON=${THORLX_PYTHON_EXECUTABLE} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                   -DWORK=${PROJECT_BINARY_DIR}/python-wheel -DSIM=$<TARGET_FILE:thorlx-sim>
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/python/wheel_test.cmake)
  set_tests_properties(python_wheel PROPERTIES TIMEOUT 3600 LABELS build COST 340)
endif()
