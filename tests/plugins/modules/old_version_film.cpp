// A module that claims to be built against another core version and ABI: the loader must
// refuse it with both versions named, without calling anything else in it.
#include "core/plugin/plugin.h"

namespace {
const pbrt::PluginInfo& neverCalled() {
    __builtin_trap();
}
}  // namespace

PBRT_PLUGIN_EXPORT const pbrt::PluginManifest* pbrt_plugin_manifest() {
    static const pbrt::PluginManifest manifest = {PBRT_PLUGIN_ABI + 7, "0.0.1-old", &neverCalled,
                                                  nullptr};
    return &manifest;
}
