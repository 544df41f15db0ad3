// Surface integrator "path": unidirectional path tracing with next-event estimation and
// multiple importance sampling at every vertex, and Russian roulette (pbrt-v2/v3's
// PathIntegrator).
// Parameters: see info() below (the table is the only source).
#include "shading/shading_integrator.h"

namespace pbrt {

class PathIntegrator final : public ShadingIntegrator {
  public:
    static const PluginInfo& info() {
        static const PluginInfo kInfo{
            PluginCategory::Integrator,
            "path",
            "Path tracing: direct lighting at every vertex (light and BSDF samples, multiple "
            "importance sampling), Russian roulette after three bounces.",
            {{"integer", "maxdepth", "5", "most bounces (1 = direct lighting only)"},
             {"float", "rrthreshold", "1",
              "Russian roulette once the path throughput's largest component is below this "
              "(after three bounces)"},
             {"string", "lightsampler", "",
              "pbrt-v4 light sampler; one light is chosen uniformly (ignored)"},
             {"bool", "regularize", "", "pbrt-v4; not simulated (ignored)"}},
            {Capability::Shading},
            {shadingRayQueries()}};
        return kInfo;
    }

    static std::unique_ptr<PathIntegrator> create(const PluginParams& params,
                                                  const CreateContext& context) {
        const int maxDepth = params.getInt("maxdepth");
        if (maxDepth < 0 || maxDepth > 100000)
            params.fail("maxdepth", "'integer maxdepth' must be between 0 and 100000, got " +
                                        std::to_string(maxDepth));
        const double threshold = params.getFloat("rrthreshold");
        if (!(threshold >= 0)) params.fail("rrthreshold", "'float rrthreshold' must be >= 0");
        for (const char* ignored : {"lightsampler", "regularize"}) params.raw().markUsed(ignored);
        return std::make_unique<PathIntegrator>(context, maxDepth, static_cast<float>(threshold));
    }

    PathIntegrator(const CreateContext& context, int maxDepth, float rrThreshold)
        : ShadingIntegrator(context), maxDepth_(maxDepth), rrThreshold_(rrThreshold) {}

  protected:
    RGB Li(const Scene& scene, const Ray& cameraRay, SampleStream& stream,
           int64_t* rays) const override {
        const ShadingScene& s = shading();
        RGB L(0.0f), beta(1.0f);
        Ray ray = cameraRay;
        bool specularBounce = false;
        for (int bounces = 0;; ++bounces) {
            SurfacePoint hit;
            const bool found = s.intersect(scene, ray, &hit, rays);
            // Emission seen directly or through specular bounces; otherwise the light sample
            // of the previous vertex has already counted it.
            if (bounces == 0 || specularBounce)
                L += beta * (found ? hit.emitted(-ray.direction) : s.escaped(ray.direction));
            if (!found || bounces >= maxDepth_) break;
            const glm::vec3 wo = -ray.direction;
            const BSDF bsdf = hit.material->bsdf({hit.uv, hit.p}, hit.ns, hit.ng);
            if (bsdf.lobeCount() == 0) break;
            if (bsdf.hasNonSpecular())
                L += beta * directFromOneLight(s, scene, hit, bsdf, wo, stream, rays);
            BSDFSample bs;
            const float uLobe = stream.get1D();
            if (!bsdf.sample(wo, uLobe, stream.get2D(), false, &bs) || isBlack(bs.f)) break;
            beta *= bs.f * std::abs(glm::dot(bs.wi, hit.ns)) / bs.pdf;
            specularBounce = bs.specular;
            ray = s.spawn(hit, bs.wi);
            if (bounces > 3 && maxComponent(beta) < rrThreshold_) {
                const float q = std::max(0.05f, 1 - maxComponent(beta));
                if (stream.get1D() < q) break;
                beta /= 1 - q;
            }
            if (!(maxComponent(beta) > 0)) break;
        }
        return L;
    }

  private:
    int maxDepth_;
    float rrThreshold_;
};

}  // namespace pbrt

PBRT_REGISTER_PLUGIN(pbrt::PathIntegrator)
