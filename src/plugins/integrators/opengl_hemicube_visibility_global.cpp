// Surface integrator "opengl_hemicube_visibility_global": the name of opengl_hemicube_visibility
// for cube maps in world axes; the frame follows the camera. The one implementation:
// src/plugins/gl/gl_hemicube_integrator.h. Parameters: see info() (the table is the only source).
#include "gl/gl_hemicube_integrator.h"

namespace pbrt {

class OpenglHemicubeVisibilityGlobal final : public GlHemicubeIntegrator {
  public:
    static const PluginInfo& info() {
        static const PluginInfo kInfo = GlHemicubeIntegrator::pluginInfo(
            "opengl_hemicube_visibility_global", /*fast=*/false, /*nameSaysGlobal=*/true);
        return kInfo;
    }

    static std::unique_ptr<OpenglHemicubeVisibilityGlobal> create(const PluginParams& params,
                                                                  const CreateContext& context) {
        return std::make_unique<OpenglHemicubeVisibilityGlobal>(
            readSettings(params, context, /*nameSaysGlobal=*/true));
    }

    using GlHemicubeIntegrator::GlHemicubeIntegrator;
};

}  // namespace pbrt

PBRT_REGISTER_PLUGIN(pbrt::OpenglHemicubeVisibilityGlobal)
