# Assembles thorlx_leg.fmu: run by the target thorlx_fmu_package (fmu.cmake) with
# OUT, DIR, DESCRIBE, VERSION, BINARY, LIBTHORLX and SOURCE_DIR set.
#
#   modelDescription.xml                   written by thorlx-fmu-describe
#   binaries/linux64/thorlx_leg.so         the fmi2* functions (RUNPATH $ORIGIN)
#   binaries/linux64/libthorlx.so.N        the library it links
#   resources/thorlx_left.urdf, thorlx_right.urdf, thorlx_channels.csv
#   documentation/licenses/                the FMI headers' license
file(REMOVE_RECURSE ${DIR})
file(MAKE_DIRECTORY ${DIR}/binaries/linux64 ${DIR}/resources ${DIR}/documentation/licenses)
execute_process(COMMAND ${DESCRIBE} ${SOURCE_DIR}/data/channels/thorlx_channels.csv ${DIR}/modelDescription.xml ${VERSION}
                RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "thorlx-fmu-describe failed (${rc})")
endif()
# configure_file COPYONLY follows the symlink libthorlx.so.N -> libthorlx.so.N.M.P.
get_filename_component(soname ${LIBTHORLX} NAME)
configure_file(${BINARY} ${DIR}/binaries/linux64/thorlx_leg.so COPYONLY)
configure_file(${LIBTHORLX} ${DIR}/binaries/linux64/${soname} COPYONLY)
configure_file(${SOURCE_DIR}/models/thorlx_left.urdf ${DIR}/resources/thorlx_left.urdf COPYONLY)
configure_file(${SOURCE_DIR}/models/thorlx_right.urdf ${DIR}/resources/thorlx_right.urdf COPYONLY)
configure_file(${SOURCE_DIR}/data/channels/thorlx_channels.csv ${DIR}/resources/thorlx_channels.csv COPYONLY)
configure_file(${SOURCE_DIR}/libthorlx/src/embed/fmu/fmi2/LICENSE.txt ${DIR}/documentation/licenses/fmi2_headers.txt COPYONLY)
file(REMOVE ${OUT})
execute_process(COMMAND ${CMAKE_COMMAND} -E tar cf ${OUT} --format=zip modelDescription.xml binaries resources documentation
                WORKING_DIRECTORY ${DIR} RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "zipping ${OUT} failed (${rc})")
endif()
