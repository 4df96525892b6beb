#include "sim/effect_plugin_loader.h"

#include <dlfcn.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <mutex>
#include <sstream>
#include <vector>

#include "install_layout.h"
#include "sim/element_types.h"
#include "thorlx/error.h"

namespace thorlx::sim {

namespace fs = std::filesystem;

namespace {

std::vector<fs::path> searchDirectories(const ModelDescription& model) {
    std::vector<fs::path> dirs;
    if (const char* env = std::getenv("THORLX_EFFECT_PLUGIN_PATH")) {
        std::istringstream is(env);
        for (std::string d; std::getline(is, d, ':');)
            if (!d.empty()) dirs.push_back(d);
    }
    dirs.push_back(fs::absolute(model.file).parent_path());
    if (install::runningFromBuildTree()) dirs.push_back(THORLX_EFFECT_PLUGIN_BUILD_DIR);
    else dirs.push_back(install::installedEffectPluginDirectory());
    return dirs;
}

fs::path findLibrary(const ModelDescription& model, const EffectPluginReference& ref, std::string& looked) {
    if (ref.library.find('/') != std::string::npos) {
        fs::path p = ref.library;
        if (p.is_relative()) p = fs::absolute(model.file).parent_path() / p;
        looked = p.string();
        return fs::exists(p) ? fs::canonical(p) : fs::path();
    }
    for (const fs::path& d : searchDirectories(model)) {
        const fs::path p = d / ("lib" + ref.library + ".so");
        looked += (looked.empty() ? "" : ", ") + p.string();
        if (fs::exists(p)) return fs::canonical(p);
    }
    return {};
}

struct LoadedPlugin {
    void* handle = nullptr;
    ElementTypeRegistry registry;
};

// One registry per library file for the whole process.
std::mutex g_mutex;
std::map<std::string, std::unique_ptr<LoadedPlugin>> g_loaded;

const ElementTypeRegistry& load(const fs::path& file, const std::string& where) {
    std::lock_guard<std::mutex> lock(g_mutex);
    auto it = g_loaded.find(file.string());
    if (it != g_loaded.end()) return it->second->registry;
    void* h = dlopen(file.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (!h) throw Error(where + "cannot load '" + file.string() + "': " + dlerror());
    using AbiFn = int (*)();
    using RegisterFn = void (*)(ElementTypeRegistry&);
    auto abi = reinterpret_cast<AbiFn>(dlsym(h, "thorlx_effect_plugin_abi_version"));
    auto reg = reinterpret_cast<RegisterFn>(dlsym(h, "thorlx_register_effects"));
    if (!abi || !reg) {
        dlclose(h);
        throw Error(where + "'" + file.string() +
                    "' is not a libthorlx effect plugin (it lacks thorlx_effect_plugin_abi_version or "
                    "thorlx_register_effects: define them with THORLX_EFFECT_PLUGIN)");
    }
    if (abi() != THORLX_EFFECT_PLUGIN_ABI_VERSION) {
        const int v = abi();
        dlclose(h);
        throw Error(where + "'" + file.string() + "' was built for effect plugin ABI " + std::to_string(v) +
                    ", this libthorlx has ABI " + std::to_string(THORLX_EFFECT_PLUGIN_ABI_VERSION) +
                    ": rebuild the plugin against these headers");
    }
    auto p = std::make_unique<LoadedPlugin>();
    p->handle = h;
    try {
        reg(p->registry);
    } catch (const std::exception& e) {
        throw Error(where + "'" + file.string() + "' failed to register its effects: " + e.what());
    } catch (...) {
        throw Error(where + "'" + file.string() + "' threw something that is not a std::exception while registering its effects");
    }
    for (const ElementType& t : p->registry.types()) {
        if (!t.build && !t.reading && !t.sensor_law && !t.set_up && !t.mass_scale && !t.root_axis && !t.root_pivot &&
            !t.joint_axis)
            throw Error(where + "effect type '" + t.type +
                        "' sets none of the hooks (build, reading, sensor_law, set_up, mass_scale, root_axis, root_pivot, joint_axis)");
        if (t.inertia_scale && !t.mass_scale)
            throw Error(where + "effect type '" + t.type + "' sets inertia_scale without mass_scale (it is used only beside it)");
    }
    return g_loaded.emplace(file.string(), std::move(p)).first->second->registry;
}

}  // namespace

std::map<std::string, const ElementType*> loadEffectPlugins(const ModelDescription& model) {
    std::map<std::string, const ElementType*> types;
    std::map<std::string, std::string> owner;
    for (const EffectPluginReference& ref : model.effect_plugins) {
        const std::string where = model.file + ":" + std::to_string(ref.line) + ": plugin '" + ref.name + "': ";
        std::string looked;
        const fs::path file = findLibrary(model, ref, looked);
        if (file.empty()) {
            // The variable was THORLX_PLUGIN_PATH before "plugin" alone came to mean the C-ABI plugin only.
            const std::string old_name = std::getenv("THORLX_PLUGIN_PATH")
                                             ? "; THORLX_PLUGIN_PATH is set, but that is the old name: libthorlx "
                                               "reads THORLX_EFFECT_PLUGIN_PATH"
                                             : "";
            throw Error(where + "library '" + ref.library + "' not found (looked for " + looked +
                        "; set THORLX_EFFECT_PLUGIN_PATH to add directories" + old_name + ")");
        }
        for (const ElementType& t : load(file, where).types()) {
            if (builtinElementTypes().find(t.type))
                throw Error(where + "effect type '" + t.type + "' is a built-in type: give it another name");
            if (owner.count(t.type))
                throw Error(where + "effect type '" + t.type + "' is also registered by plugin '" + owner[t.type] + "'");
            owner[t.type] = ref.name;
            types[t.type] = &t;
        }
    }
    return types;
}

}  // namespace thorlx::sim
