#include "core/plugin/plugin_registry.h"

#include <dirent.h>
#include <dlfcn.h>
#include <sys/stat.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>

#include "core/runtime/stats.h"
#include "core/runtime/suggest.h"

namespace pbrt {

namespace {
std::string parentDirectory(const std::string& path) {
    size_t slash = path.find_last_of('/');
    if (slash == std::string::npos) return ".";
    if (slash == 0) return "/";
    return path.substr(0, slash);
}

bool isRegularFile(const std::string& path) {
    struct stat st;
    return ::stat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode);
}

std::string moduleFileName(PluginCategory category, const std::string& name) {
    return std::string("pbrt_") + categoryName(category) + "_" + name + ".so";
}
}  // namespace

std::string PluginRegistry::builtinDirectory() {
    Dl_info info;
    if (dladdr(reinterpret_cast<void*>(&PluginRegistry::builtinDirectory), &info) == 0 ||
        !info.dli_fname)
        return std::string();
    char resolved[4096];
    std::string library = info.dli_fname;
    if (realpath(library.c_str(), resolved)) library = resolved;
    return parentDirectory(library) + "/" + PBRT_PLUGIN_SUBDIR;
}

std::vector<std::string> PluginRegistry::defaultDirectories() {
    std::vector<std::string> dirs;
    std::string builtin = builtinDirectory();
    if (!builtin.empty()) dirs.push_back(builtin);
    if (const char* env = std::getenv("PBRT_PLUGIN_PATH")) {
        std::string list = env;
        size_t start = 0;
        while (start <= list.size()) {
            size_t end = list.find(':', start);
            if (end == std::string::npos) end = list.size();
            std::string dir = list.substr(start, end - start);
            if (!dir.empty() && std::find(dirs.begin(), dirs.end(), dir) == dirs.end())
                dirs.push_back(dir);
            start = end + 1;
        }
    }
    return dirs;
}

PluginRegistry::PluginRegistry() : PluginRegistry(defaultDirectories()) {}

PluginRegistry::PluginRegistry(std::vector<std::string> directories)
    : directories_(std::move(directories)) {}

bool PluginRegistry::isValidName(std::string_view name) {
    if (name.empty() || name.size() > 64) return false;
    auto alpha = [](char c) {
        return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_';
    };
    // A leading digit is allowed (pbrt-v2's "02sequence" sampler): digits are no path.
    for (char c : name)
        if (!alpha(c) && !(c >= '0' && c <= '9')) return false;
    return true;
}

std::string PluginRegistry::findModule(PluginCategory category, const std::string& name) const {
    if (!isValidName(name))
        throw PluginError("'" + name + "' is not a valid plugin name: plugin names are plain " +
                          "identifiers (letters, digits, '_'), never paths");
    std::string file = moduleFileName(category, name);
    for (const std::string& dir : directories_) {
        std::string path = dir + "/" + file;
        if (isRegularFile(path)) return path;
    }
    return std::string();
}

std::vector<ModuleEntry> PluginRegistry::listModules() const {
    std::vector<ModuleEntry> out;
    for (const std::string& dir : directories_) {
        DIR* d = opendir(dir.c_str());
        if (!d) continue;
        std::vector<std::string> files;
        while (dirent* e = readdir(d)) files.emplace_back(e->d_name);
        closedir(d);
        std::sort(files.begin(), files.end());
        for (const std::string& f : files) {
            if (f.size() < 9 || f.compare(0, 5, "pbrt_") != 0 ||
                f.compare(f.size() - 3, 3, ".so") != 0)
                continue;
            std::string stem = f.substr(5, f.size() - 8);
            size_t underscore = stem.find('_');
            if (underscore == std::string::npos) continue;
            auto category = parseCategory(stem.substr(0, underscore));
            std::string name = stem.substr(underscore + 1);
            if (!category || !isValidName(name)) continue;
            bool shadowed = std::any_of(out.begin(), out.end(), [&](const ModuleEntry& m) {
                return m.category == *category && m.name == name;
            });
            if (!shadowed) out.push_back({*category, name, dir + "/" + f});
        }
    }
    return out;
}

std::vector<std::string> PluginRegistry::namesIn(PluginCategory category) const {
    std::vector<std::string> names;
    for (const ModuleEntry& m : listModules())
        if (m.category == category) names.push_back(m.name);
    return names;
}

const LoadedModule& PluginRegistry::load(PluginCategory category, const std::string& name) {
    std::string path = findModule(category, name);
    if (path.empty()) {
        std::string message = "unknown " + std::string(categoryNoun(category)) + " '" + name + "'";
        std::vector<std::string> close = closestNames(name, namesIn(category));
        if (!close.empty())
            message += "; did you mean " + quotedList(close) + "?";
        else {
            std::vector<std::string> all = namesIn(category);
            if (!all.empty()) message += "; known: " + quotedList(all, " and ");
        }
        throw PluginError(message);
    }
    return open(category, name, path);
}

const LoadedModule& PluginRegistry::open(PluginCategory category, const std::string& name,
                                         const std::string& path) {
    std::lock_guard<std::mutex> lock(mutex_);
    auto it = loaded_.find(path);
    if (it != loaded_.end()) return it->second;

    // Modules stay loaded for the life of the process: objects they create may outlive any
    // registry, and unloading buys nothing for a command-line renderer.
    void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (!handle) throw PluginError("cannot load plugin module '" + path + "': " + dlerror());
    using ManifestFunction = const PluginManifest* (*)();
    auto manifestFunction =
        reinterpret_cast<ManifestFunction>(dlsym(handle, PBRT_PLUGIN_MANIFEST_SYMBOL));
    if (!manifestFunction)
        throw PluginError("'" + path + "' is not a pbrt plugin (no " + PBRT_PLUGIN_MANIFEST_SYMBOL +
                          " symbol)");
    const PluginManifest* manifest = manifestFunction();
    if (!manifest) throw PluginError("'" + path + "' returned no plugin manifest");
    const char* pluginVersion = manifest->coreVersion ? manifest->coreVersion : "(none)";
    if (manifest->abiVersion != PBRT_PLUGIN_ABI ||
        std::strcmp(pluginVersion, PBRT_VERSION_STRING) != 0) {
        throw PluginError("plugin '" + name + "' (" + path + ") was built against pbrt core " +
                          pluginVersion + " (plugin ABI " + std::to_string(manifest->abiVersion) +
                          "), but this pbrt is core " + PBRT_VERSION_STRING + " (plugin ABI " +
                          std::to_string(PBRT_PLUGIN_ABI) + "); rebuild the plugin against it");
    }
    const PluginInfo& info = manifest->info();
    if (info.category != category || info.name != name)
        throw PluginError("module '" + path + "' declares " + categoryNoun(info.category) + " '" +
                          info.name + "', not " + categoryNoun(category) + " '" + name + "'");
    Stats::instance().addPluginLoaded(name);
    LoadedModule& entry = loaded_[path];
    entry.path = path;
    entry.manifest = manifest;
    entry.info = &info;
    return entry;
}

}  // namespace pbrt
