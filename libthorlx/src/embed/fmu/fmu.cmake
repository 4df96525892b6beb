# The leg as an FMI 2.0 co-simulation FMU, thorlx_leg.fmu (docs/embedding.md, "FMI 2.0 FMU").
#
#   thorlx_fmu_table     the variable table (fmu_variables.cpp): the one list that both the
#                        FMU and its modelDescription.xml come from
#   thorlx-fmu-describe  writes modelDescription.xml from that table and the channel table
set(THORLX_FMU_SRC ${CMAKE_CURRENT_SOURCE_DIR}/src/embed/fmu)

add_library(thorlx_fmu_table STATIC ${THORLX_FMU_SRC}/fmu_variables.cpp)
target_compile_options(thorlx_fmu_table PRIVATE -Wall -Wextra)
set_target_properties(thorlx_fmu_table PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)

add_executable(thorlx-fmu-describe ${THORLX_FMU_SRC}/fmu_describe_main.cpp ${THORLX_FMU_SRC}/model_description_xml.cpp)
target_link_libraries(thorlx-fmu-describe PRIVATE thorlx thorlx_fmu_table)
target_compile_options(thorlx-fmu-describe PRIVATE -Wall -Wextra)

