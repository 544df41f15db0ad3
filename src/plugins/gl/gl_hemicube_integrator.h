// The OpenGL hemicube visibility integrator: one implementation behind the seed's four names,
// opengl_hemicube_visibility[_global] and opengl_hemicube_visibility_fast[_global]. Local or
// global follows the camera; the _fast names carry the seed's own output settings (filename,
// xresolution, yresolution), which the loader gives to the film when the scene names
// film_noop, as the seed's fastHemicube.pbrt does.
//
// GL runs on the thread that renders frames in order (the integrator declares no parallel
// frames): each batch of up to `batch` frames is rendered into one target and read back once,
// and every face goes to the film as one beam sample (1 = visible, 0 = blocked).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "core/plugin/plugin.h"
#include "gl/gl_context.h"
#include "gl/gl_hemicube.h"

namespace pbrt {

class GlHemicubeIntegrator : public SurfaceIntegrator {
  public:
    struct Settings {
        GlBackend backend = GlBackend::Auto;
        bool global = false;
        int resolution = 0;    // texels per face side (the film's)
        double nearPlane = 0;  // scene units
        int batch = 64;
        bool cull = true;         // per-face meshlet culling (the same maps, faster)
        SourceLocation location;  // of the directive, for errors
    };

    // The parameter table rows shared by the four names; `fast` adds the seed's output rows.
    static std::vector<ParamSpec> commonParams(bool fast);
    // The plugin description of one of the four names.
    static PluginInfo pluginInfo(const char* name, bool fast, bool nameSaysGlobal);
    // Reads the common parameters; the face resolution is the film's. Local or global follows
    // the camera; `nameSaysGlobal` (the _global names) only decides whether a warning says that
    // the camera, not the name, chose.
    static Settings readSettings(const PluginParams& params, const CreateContext& context,
                                 bool nameSaysGlobal);

    explicit GlHemicubeIntegrator(const Settings& settings) : settings_(settings) {}
    ~GlHemicubeIntegrator() override;

    bool needsRayQueries() const override { return false; }
    FrameScheduling scheduling() const override { return {false, settings_.batch}; }
    void renderFrames(const FrameWork& work, const std::vector<FrameContext>& frames,
                      const std::vector<FilmFrame*>& films) override;

  private:
    void ensureRenderer(const Scene& scene);
    Settings settings_;
    std::unique_ptr<GlContext> context_;
    std::unique_ptr<GlHemicubeRenderer> renderer_;
};

}  // namespace pbrt
