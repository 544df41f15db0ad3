// Surface integrator "directlighting": light arriving straight from the light sources, with
// shadows, plus perfect specular reflection and refraction up to maxdepth (pbrt-v2's
// DirectLightingIntegrator). Each light sample is combined with a BSDF sample by multiple
// importance sampling.
// Parameters: see info() below (the table is the only source).
#include "shading/shading_integrator.h"

namespace pbrt {

class DirectLightingIntegrator final : public ShadingIntegrator {
  public:
    static const PluginInfo& info() {
        static const PluginInfo kInfo{
            PluginCategory::Integrator,
            "directlighting",
            "Direct lighting with shadows (light and BSDF samples, multiple importance "
            "sampling), plus specular reflection and refraction up to maxdepth.",
            {{"integer", "maxdepth", "5",
              "specular bounces follow while depth + 1 < maxdepth (pbrt)"},
             {"string", "strategy", "all",
              "'all': every light, each with its nsamples samples; 'one': one light chosen at "
              "random per sample"}},
            {Capability::Shading},
            {shadingRayQueries()}};
        return kInfo;
    }

    static std::unique_ptr<DirectLightingIntegrator> create(const PluginParams& params,
                                                            const CreateContext& context) {
        const int maxDepth = params.getInt("maxdepth");
        if (maxDepth < 0 || maxDepth > 1000)
            params.fail("maxdepth", "'integer maxdepth' must be between 0 and 1000, got " +
                                        std::to_string(maxDepth));
        const std::string strategy = params.getString("strategy");
        if (strategy != "all" && strategy != "one")
            params.fail("strategy",
                        "'string strategy' must be 'all' or 'one', not '" + strategy + "'");
        return std::make_unique<DirectLightingIntegrator>(context, maxDepth, strategy == "all");
    }

    DirectLightingIntegrator(const CreateContext& context, int maxDepth, bool allLights)
        : ShadingIntegrator(context), maxDepth_(maxDepth), allLights_(allLights) {}

  protected:
    RGB Li(const Scene& scene, const Ray& cameraRay, SampleStream& stream,
           int64_t* rays) const override {
        const ShadingScene& s = shading();
        RGB L(0.0f), beta(1.0f);
        Ray ray = cameraRay;
        for (int depth = 0;; ++depth) {
            SurfacePoint hit;
            if (!s.intersect(scene, ray, &hit, rays)) {
                L += beta * s.escaped(ray.direction);
                break;
            }
            const glm::vec3 wo = -ray.direction;
            L += beta * hit.emitted(wo);
            const BSDF bsdf = hit.material->bsdf({hit.uv, hit.p}, hit.ns, hit.ng);
            if (bsdf.hasNonSpecular())
                L +=
                    beta * (allLights_ ? directFromAllLights(s, scene, hit, bsdf, wo, stream, rays)
                                       : directFromOneLight(s, scene, hit, bsdf, wo, stream, rays));
            if (!bsdf.hasSpecular() || depth + 1 >= maxDepth_) break;  // as pbrt
            if (!followSpecular(s, hit, bsdf, wo, stream, &beta, &ray)) break;
        }
        return L;
    }

  private:
    int maxDepth_;
    bool allLights_;
};

}  // namespace pbrt

PBRT_REGISTER_PLUGIN(pbrt::DirectLightingIntegrator)
