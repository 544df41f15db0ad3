// The loader: turns a SceneDescription into plugins and a Scene, ready to render.
//
// For each category it resolves the plugin name (the scene's, or the default), maps pbrt names
// this build does not implement to a stand-in with a warning, checks every parameter against
// the plugin's table (wrong type and missing required ones are errors, unknown ones warnings),
// checks that the chosen plugins can work together (each conflict in one sentence that says
// what to use instead), and only then creates them. A hemicube camera's default sampler is
// hemicube_sampler. A whole-face integrator (one that hands the
// film beam samples) uses no sampler; with film_noop, one with the seed's output settings has
// its frames written by a hemicube_vismap film made from those settings. Only the modules the scene
// needs are opened.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "core/plugin/plugin.h"
#include "core/plugin/plugin_registry.h"
#include "core/plugin/scene.h"

namespace pbrt {

struct ResolvedPlugin {
    PluginCategory category;
    std::string name;                  // the module's name (after stand-in mapping)
    std::string writtenName;           // as written in the scene ("" if defaulted)
    const PluginSpec* spec = nullptr;  // the directive, or nullptr if defaulted
    const LoadedModule* module = nullptr;
};

struct LoadedScene {
    std::vector<ResolvedPlugin> resolved;  // in the order they were loaded
    std::unique_ptr<Film> film;
    std::unique_ptr<Sampler> sampler;
    std::unique_ptr<Camera> camera;
    std::unique_ptr<SurfaceIntegrator> integrator;
    std::unique_ptr<Renderer> renderer;
    std::unique_ptr<Scene> scene;
    Mat4 cameraToWorld{1.0};
    // The film the loader made from an integrator's own output settings, where the scene names
    // film_noop (see film_noop's reference); resolved[0].spec points here.
    std::unique_ptr<PluginSpec> filmStandIn;

    const ResolvedPlugin* find(PluginCategory category) const;
};

// The defaults used when a scene names no plugin of a category.
const char* defaultPluginName(PluginCategory category);

// Which pbrt the scene was written for, from what it uses: 4 for pbrt-v4 names (film "rgb",
// materials "diffuse", "coateddiffuse", "conductor", "dielectric", ..., AreaLightSource
// "diffuse", ColorSpace, Option), 3 for the Integrator directive of pbrt-v3, else 2 (v1/v2).
// Where the versions differ (the default integrator, image-texture orientation, roughness
// remapping) the scene's own version is followed.
int guessPbrtVersion(const SceneDescription& description);

// Throws SceneError (with the directive's location) for any problem.
LoadedScene loadScene(const SceneDescription& description, PluginRegistry& registry,
                      Diagnostics& diagnostics);

// Checks a parameter set against a table: errors for wrong types and missing required
// parameters, warnings for parameters the table does not know. Exposed for tests.
void checkParameters(const ParamSet& params, const PluginInfo& info,
                     const SourceLocation& directive, Diagnostics& diagnostics);

// Each requirement of each plugin that the chosen one of its category does not provide, as a
// formatted error. Empty when the combination works. Exposed for tests.
std::vector<std::string> compatibilityConflicts(const std::vector<ResolvedPlugin>& plugins);

}  // namespace pbrt
