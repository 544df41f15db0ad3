// Surface integrator "opengl_hemicube_visibility": answers each sample from faces rendered with
// OpenGL and cached (the per-texel pipeline, writing through the hemicube_vismap film). Frame: the
// camera frame, the top face and the upper halves of the sides. Shared implementation:
// src/plugins/gl/gl_hemicube_integrator.h. Parameters: see info() below (the table is the only
// source).
#include "gl/gl_hemicube_integrator.h"

namespace pbrt {

class OpenglHemicubeVisibility final : public GlHemicubeIntegrator {
  public:
    static const PluginInfo& info() {
        static const PluginInfo kInfo{
            PluginCategory::Integrator,
            "opengl_hemicube_visibility",
            "Visibility of each hemicube texel from faces rendered with OpenGL and cached; the "
            "frame follows the camera (a local hemicube, or a cube map with "
            "hemicube_camera_global).",
            GlHemicubeIntegrator::commonParams(/*fast=*/false),
            {Capability::Visibility, Capability::Gl},
            {{PluginCategory::Camera, Capability::HemicubeRays,
              "use Camera \"hemicube_camera\" (a local hemicube) or "
              "\"hemicube_camera_global\" (a cube map): the frame follows the camera"}}};
        return kInfo;
    }

    static std::unique_ptr<OpenglHemicubeVisibility> create(const PluginParams& params,
                                                            const CreateContext& context) {
        return std::make_unique<OpenglHemicubeVisibility>(
            readSettings(params, context, /*nameSaysGlobal=*/false, /*fast=*/false));
    }

    using GlHemicubeIntegrator::GlHemicubeIntegrator;
};

}  // namespace pbrt

PBRT_REGISTER_PLUGIN(pbrt::OpenglHemicubeVisibility)
