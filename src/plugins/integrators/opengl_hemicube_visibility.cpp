// Surface integrator "opengl_hemicube_visibility": answers a hemicube camera's frames with faces
// rendered by OpenGL, each handed to the film whole (a beam sample). The one implementation:
// src/plugins/gl/gl_hemicube_integrator.h. Parameters: see info() (the table is the only source).
#include "gl/gl_hemicube_integrator.h"

namespace pbrt {

class OpenglHemicubeVisibility final : public GlHemicubeIntegrator {
  public:
    static const PluginInfo& info() {
        static const PluginInfo kInfo = GlHemicubeIntegrator::pluginInfo(
            "opengl_hemicube_visibility", /*fast=*/false, /*nameSaysGlobal=*/false);
        return kInfo;
    }

    static std::unique_ptr<OpenglHemicubeVisibility> create(const PluginParams& params,
                                                            const CreateContext& context) {
        return std::make_unique<OpenglHemicubeVisibility>(
            readSettings(params, context, /*nameSaysGlobal=*/false));
    }

    using GlHemicubeIntegrator::GlHemicubeIntegrator;
};

}  // namespace pbrt

PBRT_REGISTER_PLUGIN(pbrt::OpenglHemicubeVisibility)
