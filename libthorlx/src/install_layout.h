#pragma once
// Where libthorlx finds its bundled files, relative to the library itself, so an
// installed tree works wherever it is put (relocatable, no environment variable):
//   <libdir>/libthorlx.so -> <libdir>/<THORLX_LIB_TO_DATA> (share/thorlx: models/, data/)
//                            <libdir>/thorlx/effect_plugins      (effect plugins)
// A library still in its build directory uses the source tree's files instead.

#include <filesystem>

namespace thorlx::install {

/// The directory of the loaded libthorlx (of the executable, when linked statically).
std::filesystem::path libraryDirectory();
/// Whether this library is the one in its build directory (not an installed copy).
bool runningFromBuildTree();
/// The installed data root (models/, data/) beside this library.
std::filesystem::path installedDataDirectory();
/// The installed effect-plugin directory beside this library.
std::filesystem::path installedEffectPluginDirectory();

}  // namespace thorlx::install
