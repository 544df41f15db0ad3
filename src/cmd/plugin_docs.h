// Text for `pbrt --list-plugins`, `pbrt --describe NAME` and docs/plugins.md, all generated
// from the plugins' own tables.
#pragma once

#include <string>
#include <vector>

#include "core/plugin/plugin.h"
#include "core/plugin/plugin_registry.h"

namespace pbrt {

std::string describePlugin(const PluginInfo& info);
// Every plugin, pixel filter, light, material, texture and shape, a line each.
std::string listPlugins(const std::vector<const PluginInfo*>& plugins);
// describePlugin of everything named `name` (a plugin, or a pixel filter, light, material,
// texture or shape of the core), or "" when nothing is; and every name that can be described.
std::string describeAnything(const std::vector<const PluginInfo*>& plugins,
                             const std::string& name);
std::vector<std::string> describableNames(const std::vector<const PluginInfo*>& plugins);
std::string pluginReferenceMarkdown(const std::vector<const PluginInfo*>& plugins);

// Opens every module on the plugin path; modules that fail to load are reported in *problems.
std::vector<const PluginInfo*> loadAllPlugins(PluginRegistry& registry,
                                              std::vector<std::string>* problems);

}  // namespace pbrt
