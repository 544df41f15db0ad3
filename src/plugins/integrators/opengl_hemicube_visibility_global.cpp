// Surface integrator "opengl_hemicube_visibility_global": answers each sample from faces rendered
// with OpenGL and cached (the per-texel pipeline, writing through the hemicube_vismap film). Frame:
// world axes, all six faces. Shared implementation: src/plugins/gl/gl_hemicube_integrator.h.
// Parameters: see info() below (the table is the only source).
#include "gl/gl_hemicube_integrator.h"

namespace pbrt {

class OpenglHemicubeVisibilityGlobal final : public GlHemicubeIntegrator {
  public:
    static const PluginInfo& info() {
        static const PluginInfo kInfo{
            PluginCategory::Integrator,
            "opengl_hemicube_visibility_global",
            "The same as opengl_hemicube_visibility (the name for a cube map in world axes with "
            "hemicube_camera_global); the frame follows the camera.",
            GlHemicubeIntegrator::commonParams(/*fast=*/false),
            {Capability::Visibility, Capability::Gl},
            {{PluginCategory::Camera, Capability::HemicubeRays,
              "use Camera \"hemicube_camera\" (a local hemicube) or "
              "\"hemicube_camera_global\" (a cube map): the frame follows the camera"}}};
        return kInfo;
    }

    static std::unique_ptr<OpenglHemicubeVisibilityGlobal> create(const PluginParams& params,
                                                                  const CreateContext& context) {
        return std::make_unique<OpenglHemicubeVisibilityGlobal>(
            readSettings(params, context, /*nameSaysGlobal=*/true, /*fast=*/false));
    }

    using GlHemicubeIntegrator::GlHemicubeIntegrator;
};

}  // namespace pbrt

PBRT_REGISTER_PLUGIN(pbrt::OpenglHemicubeVisibilityGlobal)
