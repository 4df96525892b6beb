# cmake -DESBUILD=... -DIN=plotly.js -DOUT=plotly.min.js -P MinifyPlotly.cmake
# Minifies plotly.js with esbuild and keeps its licence banner (the leading
# comment, which esbuild would drop) at the top of the result. Written to a
# temporary file and renamed, so a failed run leaves no half file.
file(READ "${IN}" head LIMIT 400)
string(FIND "${head}" "*/" end)
if(NOT head MATCHES "^/\\*" OR end EQUAL -1)
  message(FATAL_ERROR "MinifyPlotly: ${IN} does not start with plotly.js's licence comment")
endif()
math(EXPR end "${end} + 2")
string(SUBSTRING "${head}" 0 ${end} banner)
get_filename_component(dir "${OUT}" DIRECTORY)
file(MAKE_DIRECTORY "${dir}")
execute_process(COMMAND "${ESBUILD}" --minify --log-level=warning "${IN}" --outfile=${OUT}.body
                RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "MinifyPlotly: esbuild failed on ${IN} (status ${rc})")
endif()
file(READ "${OUT}.body" body)
file(WRITE "${OUT}.tmp" "${banner}\n${body}")
file(REMOVE "${OUT}.body")
file(RENAME "${OUT}.tmp" "${OUT}")
