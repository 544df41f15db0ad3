// Text for `pbrt --list-plugins`, `pbrt --describe NAME` and docs/plugins.md, all generated
// from the plugins' own tables.
#pragma once

#include <string>
#include <vector>

#include "core/plugin/plugin.h"
#include "core/plugin/plugin_registry.h"

namespace pbrt {

std::string describePlugin(const PluginInfo& info);
std::string listPlugins(const std::vector<const PluginInfo*>& plugins);
std::string pluginReferenceMarkdown(const std::vector<const PluginInfo*>& plugins);

// Opens every module on the plugin path; modules that fail to load are reported in *problems.
std::vector<const PluginInfo*> loadAllPlugins(PluginRegistry& registry,
                                              std::vector<std::string>* problems);

}  // namespace pbrt
