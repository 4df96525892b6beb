# Command-line tools: thin wrappers over the library.
foreach(app thorlx-sim thorlx-compare thorlx-synth thorlx-calibrate thorlx-diagnose thorlx-monitor)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${app}/main.cpp)
    add_executable(${app} ${app}/main.cpp)
    target_link_libraries(${app} PRIVATE thorlx::thorlx nlohmann_json::nlohmann_json)
    target_include_directories(${app} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
    install(TARGETS ${app} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  endif()
endforeach()

# The embedding example: a C host (C99, no C++) that loads the plugin with dlopen.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/thorlx-host-example/host.c AND TARGET thorlx_plugin)
  add_executable(thorlx-host-example thorlx-host-example/host.c)
  set_target_properties(thorlx-host-example PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
  target_include_directories(thorlx-host-example PRIVATE ${PROJECT_SOURCE_DIR}/libthorlx/include)
  target_link_libraries(thorlx-host-example PRIVATE ${CMAKE_DL_LIBS} m)
  target_compile_options(thorlx-host-example PRIVATE -Wall -Wextra -pedantic)
  target_compile_definitions(thorlx-host-example PRIVATE THORLX_PLUGIN_BUILD_PATH="$<TARGET_FILE:thorlx_plugin>")
  add_dependencies(thorlx-host-example thorlx_plugin)
  # clang links a C program with the C half of its sanitizer runtimes; the C++ plugin
  # it loads needs the C++ half (UBSan's vptr check) from the executable too.
  if(THORLX_SANITIZE AND CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    set_target_properties(thorlx-host-example PROPERTIES LINKER_LANGUAGE CXX)
  endif()
  install(TARGETS thorlx-host-example RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
