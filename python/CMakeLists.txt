# The Python package thorlx (python/thorlx/*.py) and its C++ core, the pybind11
# module thorlx._core. In the build tree the package is assembled in
# <build>/python/thorlx (the module, and the .py files copied at each build), so
# PYTHONPATH=<build>/python imports it; `pip install .` builds the same through
# scikit-build-core (pyproject.toml) and installs it with libthorlx beside it.
# pybind11 comes from Debian (pybind11-dev), or from PyPI under pip.
set(PYBIND11_FINDPYTHON ON)
if(NOT DEFINED Python_EXECUTABLE AND NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3)  # Debian's: python3-dev has its headers
endif()
find_package(Python 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 2.10 CONFIG REQUIRED)
# The interpreter the module is built for; the test python_package (tests/python) makes its venv from it.
set(THORLX_PYTHON_EXECUTABLE "${Python_EXECUTABLE}" CACHE INTERNAL "Python the thorlx module is built for")

set(THORLX_PYTHON_PACKAGE_DIR "${PROJECT_BINARY_DIR}/python/thorlx")
pybind11_add_module(thorlx_python_core MODULE src/core_module.cpp)
set_target_properties(thorlx_python_core PROPERTIES OUTPUT_NAME _core
                      LIBRARY_OUTPUT_DIRECTORY "${THORLX_PYTHON_PACKAGE_DIR}")
target_link_libraries(thorlx_python_core PRIVATE thorlx::thorlx)
target_compile_definitions(thorlx_python_core PRIVATE THORLX_VERSION="${PROJECT_VERSION}")

file(GLOB THORLX_PYTHON_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/thorlx/*.py")
set(copied)
foreach(src ${THORLX_PYTHON_SOURCES})
  get_filename_component(name "${src}" NAME)
  add_custom_command(OUTPUT "${THORLX_PYTHON_PACKAGE_DIR}/${name}"
                     COMMAND ${CMAKE_COMMAND} -E copy_if_different "${src}" "${THORLX_PYTHON_PACKAGE_DIR}/${name}"
                     DEPENDS "${src}")
  list(APPEND copied "${THORLX_PYTHON_PACKAGE_DIR}/${name}")
endforeach()
add_custom_target(thorlx_python_package ALL DEPENDS ${copied})
add_dependencies(thorlx_python_core thorlx_python_package)

# Installed: into <libdir>/pythonX.Y/site-packages/thorlx, or (scikit-build-core,
# pyproject.toml) into the wheel's thorlx/ with the library in thorlx/lib. The
# module finds libthorlx by RUNPATH relative to itself either way.
if(NOT THORLX_PYTHON_INSTALL_DIR)
  set(THORLX_PYTHON_INSTALL_DIR
      "${CMAKE_INSTALL_LIBDIR}/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/site-packages/thorlx")
endif()
file(RELATIVE_PATH module_to_lib "${CMAKE_INSTALL_PREFIX}/${THORLX_PYTHON_INSTALL_DIR}" "${CMAKE_INSTALL_FULL_LIBDIR}")
set_target_properties(thorlx_python_core PROPERTIES INSTALL_RPATH "$ORIGIN/${module_to_lib}")
install(TARGETS thorlx_python_core LIBRARY DESTINATION ${THORLX_PYTHON_INSTALL_DIR})
install(FILES ${THORLX_PYTHON_SOURCES} DESTINATION ${THORLX_PYTHON_INSTALL_DIR})
