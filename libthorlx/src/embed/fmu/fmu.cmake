# The leg as an FMI 2.0 co-simulation FMU, thorlx_leg.fmu (docs/embedding.md, "FMI 2.0 FMU").
#
#   thorlx_fmu_table     the variable table (fmu_variables.cpp): the one list that both the
#                        FMU and its modelDescription.xml come from
#   thorlx-fmu-describe  writes modelDescription.xml from that table and the channel table
#   thorlx_fmu           the FMU's binary, thorlx_leg.so: the fmi2* functions over LegInstance
#   thorlx_fmu_package   assembles build/.../fmu/thorlx_leg.fmu (a zip) from the three
#
# The binary links libthorlx.so; the package carries libthorlx.so.N beside it and the binary
# finds it there (RUNPATH $ORIGIN). Simbody and the other libraries come from Debian.
set(THORLX_FMU_SRC ${CMAKE_CURRENT_SOURCE_DIR}/src/embed/fmu)

add_library(thorlx_fmu_table STATIC ${THORLX_FMU_SRC}/fmu_variables.cpp)
target_compile_options(thorlx_fmu_table PRIVATE -Wall -Wextra)
set_target_properties(thorlx_fmu_table PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)

add_executable(thorlx-fmu-describe ${THORLX_FMU_SRC}/fmu_describe_main.cpp ${THORLX_FMU_SRC}/model_description_xml.cpp)
target_link_libraries(thorlx-fmu-describe PRIVATE thorlx thorlx_fmu_table)
target_compile_options(thorlx-fmu-describe PRIVATE -Wall -Wextra)

add_library(thorlx_fmu SHARED ${THORLX_FMU_SRC}/fmu_component.cpp ${THORLX_FMU_SRC}/fmi2_functions.cpp)
target_link_libraries(thorlx_fmu PRIVATE thorlx thorlx_fmu_table)
target_compile_options(thorlx_fmu PRIVATE -Wall -Wextra)
# FMI names the binary <modelIdentifier>.so; only the fmi2* functions are exported.
set_target_properties(thorlx_fmu PROPERTIES
  OUTPUT_NAME thorlx_leg PREFIX ""
  C_VISIBILITY_PRESET hidden CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON
  BUILD_WITH_INSTALL_RPATH ON INSTALL_RPATH "$ORIGIN"
  LINK_DEPENDS ${THORLX_FMU_SRC}/thorlx_fmu.map)
target_link_options(thorlx_fmu PRIVATE -Wl,--version-script=${THORLX_FMU_SRC}/thorlx_fmu.map)
# Every symbol resolved at link time -- except in a clang sanitizer build, where the
# sanitizer runtime lives in the executable that loads the FMU, not in the FMU.
if(NOT (THORLX_SANITIZE AND CMAKE_CXX_COMPILER_ID STREQUAL "Clang"))
  target_link_options(thorlx_fmu PRIVATE -Wl,--no-undefined)
endif()

set(THORLX_FMU_FILE ${PROJECT_BINARY_DIR}/fmu/thorlx_leg.fmu CACHE INTERNAL "the packaged FMU")
set(THORLX_FMU_DIR ${PROJECT_BINARY_DIR}/fmu/thorlx_leg CACHE INTERNAL "the FMU's unpacked tree")
add_custom_command(OUTPUT ${THORLX_FMU_FILE}
  COMMAND ${CMAKE_COMMAND}
          -DOUT=${THORLX_FMU_FILE} -DDIR=${THORLX_FMU_DIR}
          -DDESCRIBE=$<TARGET_FILE:thorlx-fmu-describe> -DVERSION=${PROJECT_VERSION}
          -DBINARY=$<TARGET_FILE:thorlx_fmu> -DLIBTHORLX=$<TARGET_SONAME_FILE:thorlx>
          -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
          -P ${THORLX_FMU_SRC}/package_fmu.cmake
  DEPENDS thorlx_fmu thorlx thorlx-fmu-describe ${THORLX_FMU_SRC}/package_fmu.cmake
          ${PROJECT_SOURCE_DIR}/models/thorlx_left.urdf ${PROJECT_SOURCE_DIR}/models/thorlx_right.urdf
          ${PROJECT_SOURCE_DIR}/data/channels/thorlx_channels.csv ${THORLX_FMU_SRC}/fmi2/LICENSE.txt
  COMMENT "Packaging the FMU thorlx_leg.fmu"
  VERBATIM)
add_custom_target(thorlx_fmu_package ALL DEPENDS ${THORLX_FMU_FILE})
install(FILES ${THORLX_FMU_FILE} DESTINATION ${CMAKE_INSTALL_DATADIR}/thorlx/fmu)
