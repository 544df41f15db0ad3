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
            "Visibility of each hemicube texel from faces rendered with OpenGL and cached (world "
            "axes, all six faces; seed B.3).",
            GlHemicubeIntegrator::commonParams(/*fast=*/false),
            {Capability::Visibility, Capability::Gl},
            {{PluginCategory::Camera, Capability::HemicubeGlobal,
              "use Camera \"hemicube_camera_global\" (or the integrator without _global)"}}};
        return kInfo;
    }

    static std::unique_ptr<OpenglHemicubeVisibilityGlobal> create(const PluginParams& params,
                                                                  const CreateContext& context) {
        return std::make_unique<OpenglHemicubeVisibilityGlobal>(
            readSettings(params, context, /*global=*/true, /*fast=*/false));
    }

    using GlHemicubeIntegrator::GlHemicubeIntegrator;
};

}  // namespace pbrt

PBRT_REGISTER_PLUGIN(pbrt::OpenglHemicubeVisibilityGlobal)
