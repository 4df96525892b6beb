# For ctest drivers (cmake -P) that run Python tests in a venv of the build tree:
#   thorlx_venv(PYTHON VENV OUT_PY)  makes VENV from PYTHON if it is not there and sets
#   OUT_PY to its interpreter. The packages are each driver's to install (pinned, PyPI).
function(thorlx_venv python venv out_py)
  if(NOT EXISTS ${venv}/bin/python)
    execute_process(COMMAND ${python} -m venv ${venv} RESULT_VARIABLE rc)
    if(NOT rc EQUAL 0)
      message(FATAL_ERROR "'${python} -m venv ${venv}' failed (${rc}): is python3-venv installed (scripts/install_deps.sh)?")
    endif()
  endif()
  set(${out_py} ${venv}/bin/python PARENT_SCOPE)
endfunction()
