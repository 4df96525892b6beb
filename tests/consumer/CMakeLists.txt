# A separate project that uses an installed libthorlx, as a host code would.
cmake_minimum_required(VERSION 3.22)
project(thorlx_consumer C CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(thorlx REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE thorlx::thorlx)
target_compile_definitions(consumer PRIVATE THORLX_INSTALLED_DATA="${thorlx_DATA_DIR}")

# The plugin's C ABI, exported by the same package.
add_executable(plugin_consumer c_abi_plugin_main.c)
target_link_libraries(plugin_consumer PRIVATE thorlx::thorlx_plugin)
target_compile_definitions(plugin_consumer PRIVATE THORLX_INSTALLED_DATA="${thorlx_DATA_DIR}")

# An effect plugin built out of tree with the package's function (the bundled
# example's source; any plugin source builds the same way).
thorlx_add_effect_plugin(consumer_effects "${THORLX_EXAMPLE_PLUGIN_SOURCE}")
