// Surface integrator "whitted": Whitted-style ray tracing: one light sample per light at each
// hit (no BSDF sampling), plus specular reflection and refraction up to maxdepth (pbrt's
// WhittedIntegrator).
// Parameters: see info() below (the table is the only source).
#include "shading/shading_integrator.h"

namespace pbrt {

class WhittedIntegrator final : public ShadingIntegrator {
  public:
    static const PluginInfo& info() {
        static const PluginInfo kInfo{
            PluginCategory::Integrator,
            "whitted",
            "Whitted ray tracing: one shadow ray per light per hit, specular reflection and "
            "refraction up to maxdepth.",
            {{"integer", "maxdepth", "5",
              "specular bounces follow while depth + 1 < maxdepth (pbrt)"}},
            {Capability::Shading},
            {shadingRayQueries()}};
        return kInfo;
    }

    static std::unique_ptr<WhittedIntegrator> create(const PluginParams& params,
                                                     const CreateContext& context) {
        const int maxDepth = params.getInt("maxdepth");
        if (maxDepth < 0 || maxDepth > 1000)
            params.fail("maxdepth", "'integer maxdepth' must be between 0 and 1000, got " +
                                        std::to_string(maxDepth));
        return std::make_unique<WhittedIntegrator>(context, maxDepth);
    }

    WhittedIntegrator(const CreateContext& context, int maxDepth)
        : ShadingIntegrator(context), maxDepth_(maxDepth) {}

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
            if (bsdf.hasNonSpecular()) {
                for (const Light* light : s.lights()) {
                    LightSample ls;
                    if (!light->sample(hit.p, stream.get2D(), &ls) || !(ls.pdf > 0)) continue;
                    const RGB f = bsdf.f(wo, ls.wi) * std::abs(glm::dot(ls.wi, hit.ns));
                    if (isBlack(f) || isBlack(ls.radiance)) continue;
                    if (s.unoccluded(scene, hit, ls, rays)) L += beta * f * ls.radiance / ls.pdf;
                }
            }
            if (!bsdf.hasSpecular() || depth + 1 >= maxDepth_) break;  // as pbrt
            if (!followSpecular(s, hit, bsdf, wo, stream, &beta, &ray)) break;
        }
        return L;
    }

  private:
    int maxDepth_;
};

}  // namespace pbrt

PBRT_REGISTER_PLUGIN(pbrt::WhittedIntegrator)
