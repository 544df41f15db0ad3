// Surface integrator "opengl_hemicube_visibility_fast": sidesteps the film: with a 1x1
// hemicube_sampler and film_noop it writes each frame's vismap (filename, xresolution, yresolution)
// directly from the GL readback. Frame: the camera frame, the top face and the upper halves of the
// sides. Shared implementation: src/plugins/gl/gl_hemicube_integrator.h. Parameters: see info()
// below (the table is the only source).
#include "gl/gl_hemicube_integrator.h"

namespace pbrt {

class OpenglHemicubeVisibilityFast final : public GlHemicubeIntegrator {
  public:
    static const PluginInfo& info() {
        static const PluginInfo kInfo{
            PluginCategory::Integrator,
            "opengl_hemicube_visibility_fast",
            "Renders hemicube faces with OpenGL and writes each frame's vismap itself; the frame "
            "follows the camera (a local hemicube, or a cube map with hemicube_camera_global).",
            GlHemicubeIntegrator::commonParams(/*fast=*/true),
            {Capability::Visibility, Capability::Gl},
            {{PluginCategory::Camera, Capability::HemicubeRays,
              "use Camera \"hemicube_camera\" (a local hemicube) or "
              "\"hemicube_camera_global\" (a cube map): the frame follows the camera"},
             {PluginCategory::Film, Capability::NoOutput,
              "use Film \"film_noop\": this integrator writes the vismaps itself"}}};
        return kInfo;
    }

    static std::unique_ptr<OpenglHemicubeVisibilityFast> create(const PluginParams& params,
                                                                const CreateContext& context) {
        return std::make_unique<OpenglHemicubeVisibilityFast>(
            readSettings(params, context, /*nameSaysGlobal=*/false, /*fast=*/true));
    }

    using GlHemicubeIntegrator::GlHemicubeIntegrator;
};

}  // namespace pbrt

PBRT_REGISTER_PLUGIN(pbrt::OpenglHemicubeVisibilityFast)
