// Finding and opening plugin modules.
//
// A plugin named N of category C lives in a module file pbrt_C_N.so in one of the configured
// directories: the core's own plugin directory (<libdir>/pbrt/plugins beside libpbrt_core, in
// the build tree and after install alike), then each entry of PBRT_PLUGIN_PATH. Names are
// plain identifiers; anything else is refused before a path is even formed, so a scene can never
// make pbrt open a file of its choosing.
#pragma once

#include <map>
#include <mutex>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/plugin/plugin.h"

namespace pbrt {

// Why a module could not be found or opened; the scene loader adds the directive's location.
class PluginError : public std::runtime_error {
  public:
    using std::runtime_error::runtime_error;
};

struct ModuleEntry {
    PluginCategory category;
    std::string name;
    std::string path;
};

struct LoadedModule {
    std::string path;
    const PluginManifest* manifest = nullptr;
    const PluginInfo* info = nullptr;
};

class PluginRegistry {
  public:
    // The core's plugin directory followed by PBRT_PLUGIN_PATH (colon-separated).
    static std::vector<std::string> defaultDirectories();
    // The directory beside the core library: <libdir>/pbrt/plugins.
    static std::string builtinDirectory();

    PluginRegistry();  // defaultDirectories()
    explicit PluginRegistry(std::vector<std::string> directories);

    const std::vector<std::string>& directories() const { return directories_; }

    // [A-Za-z_][A-Za-z0-9_]*, at most 64 characters.
    static bool isValidName(std::string_view name);

    // The module's path, or "" if no directory has it. Throws PluginError for unsafe names.
    std::string findModule(PluginCategory category, const std::string& name) const;
    // Every module in the directories; earlier directories shadow later ones.
    std::vector<ModuleEntry> listModules() const;
    // Names known in a category (from the module files; nothing is opened).
    std::vector<std::string> namesIn(PluginCategory category) const;

    // Opens the module (once) and checks its manifest. Throws PluginError.
    const LoadedModule& load(PluginCategory category, const std::string& name);

  private:
    const LoadedModule& open(PluginCategory category, const std::string& name,
                             const std::string& path);
    std::vector<std::string> directories_;
    std::mutex mutex_;
    std::map<std::string, LoadedModule> loaded_;  // by path
};

}  // namespace pbrt
