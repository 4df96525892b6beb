#include "install_layout.h"

#include <dlfcn.h>

#include <system_error>

namespace thorlx::install {

namespace fs = std::filesystem;

fs::path libraryDirectory() {
    Dl_info info{};
    if (dladdr(reinterpret_cast<void*>(&libraryDirectory), &info) == 0 || !info.dli_fname) return {};
    std::error_code ec;
    const fs::path p = fs::canonical(info.dli_fname, ec);
    return ec ? fs::path(info.dli_fname).parent_path() : p.parent_path();
}

bool runningFromBuildTree() {
    std::error_code ec;
    const fs::path build = fs::canonical(THORLX_BUILD_LIBRARY_DIR, ec);
    return !ec && build == libraryDirectory();
}

fs::path installedDataDirectory() { return (libraryDirectory() / THORLX_LIB_TO_DATA).lexically_normal(); }

fs::path installedEffectPluginDirectory() { return libraryDirectory() / "thorlx" / "effect_plugins"; }

}  // namespace thorlx::install
