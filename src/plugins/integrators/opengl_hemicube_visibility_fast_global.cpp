// Surface integrator "opengl_hemicube_visibility_fast_global": sidesteps the film: with a 1x1
// hemicube_sampler and film_noop it writes each frame's vismap (filename, xresolution, yresolution)
// directly from the GL readback. Frame: world axes, all six faces. Shared implementation:
// src/plugins/gl/gl_hemicube_integrator.h. Parameters: see info() below (the table is the only
// source).
#include "gl/gl_hemicube_integrator.h"

namespace pbrt {

class OpenglHemicubeVisibilityFastGlobal final : public GlHemicubeIntegrator {
  public:
    static const PluginInfo& info() {
        static const PluginInfo kInfo{
            PluginCategory::Integrator,
            "opengl_hemicube_visibility_fast_global",
            "The same as opengl_hemicube_visibility_fast (the name for a cube map in world axes "
            "with hemicube_camera_global); the frame follows the camera.",
            GlHemicubeIntegrator::commonParams(/*fast=*/true),
            {Capability::Visibility, Capability::Gl},
            {{PluginCategory::Camera, Capability::HemicubeRays,
              "use Camera \"hemicube_camera\" (a local hemicube) or "
              "\"hemicube_camera_global\" (a cube map): the frame follows the camera"},
             {PluginCategory::Film, Capability::NoOutput,
              "use Film \"film_noop\": this integrator writes the vismaps itself"}}};
        return kInfo;
    }

    static std::unique_ptr<OpenglHemicubeVisibilityFastGlobal> create(
        const PluginParams& params, const CreateContext& context) {
        return std::make_unique<OpenglHemicubeVisibilityFastGlobal>(
            readSettings(params, context, /*nameSaysGlobal=*/true, /*fast=*/true));
    }

    using GlHemicubeIntegrator::GlHemicubeIntegrator;
};

}  // namespace pbrt

PBRT_REGISTER_PLUGIN(pbrt::OpenglHemicubeVisibilityFastGlobal)
