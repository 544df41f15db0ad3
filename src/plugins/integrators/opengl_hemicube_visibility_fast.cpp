// Surface integrator "opengl_hemicube_visibility_fast": opengl_hemicube_visibility with the seed's
// own output settings (filename, xresolution, yresolution), which name the vismaps when the scene's
// film is film_noop. The one implementation: src/plugins/gl/gl_hemicube_integrator.h. Parameters:
// see info() (the table is the only source).
#include "gl/gl_hemicube_integrator.h"

namespace pbrt {

class OpenglHemicubeVisibilityFast final : public GlHemicubeIntegrator {
  public:
    static const PluginInfo& info() {
        static const PluginInfo kInfo = GlHemicubeIntegrator::pluginInfo(
            "opengl_hemicube_visibility_fast", /*fast=*/true, /*nameSaysGlobal=*/false);
        return kInfo;
    }

    static std::unique_ptr<OpenglHemicubeVisibilityFast> create(const PluginParams& params,
                                                                const CreateContext& context) {
        return std::make_unique<OpenglHemicubeVisibilityFast>(
            readSettings(params, context, /*nameSaysGlobal=*/false));
    }

    using GlHemicubeIntegrator::GlHemicubeIntegrator;
};

}  // namespace pbrt

PBRT_REGISTER_PLUGIN(pbrt::OpenglHemicubeVisibilityFast)
