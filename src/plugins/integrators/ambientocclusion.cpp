// Surface integrator "ambientocclusion": at the first surface a camera ray hits, the
// cosine-weighted fraction of the hemisphere (about the geometric normal, on the viewer's side)
// that is unoccluded within maxdistance. 0 where the ray escapes. No lights or materials are
// used (pbrt-v3/v4's AOIntegrator).
// Parameters: see info() below (the table is the only source).
#include "shading/shading_integrator.h"

namespace pbrt {

class AmbientOcclusionIntegrator final : public ShadingIntegrator {
  public:
    static const PluginInfo& info() {
        static const PluginInfo kInfo{
            PluginCategory::Integrator,
            "ambientocclusion",
            "Cosine-weighted unoccluded fraction of the hemisphere at the first hit (0 where "
            "the ray escapes).",
            {{"integer", "nsamples", "64", "occlusion rays per camera sample"},
             {"float", "maxdistance", "1e30", "occluders farther than this are ignored"},
             {"bool", "cossample", "true",
              "cosine-weighted directions (false: uniform, weighted by the cosine)"}},
            {Capability::AmbientOcclusion},
            {shadingRayQueries()}};
        return kInfo;
    }

    static std::unique_ptr<AmbientOcclusionIntegrator> create(const PluginParams& params,
                                                              const CreateContext& context) {
        const int n = params.getInt("nsamples");
        if (n < 1 || n > 1 << 20)
            params.fail("nsamples", "'integer nsamples' must be between 1 and 1048576, got " +
                                        std::to_string(n));
        const double maxDistance = params.getFloat("maxdistance");
        if (!(maxDistance > 0)) params.fail("maxdistance", "'float maxdistance' must be positive");
        return std::make_unique<AmbientOcclusionIntegrator>(
            context, n, static_cast<float>(std::min(maxDistance, 1e30)),
            params.getBool("cossample"));
    }

    AmbientOcclusionIntegrator(const CreateContext& context, int samples, float maxDistance,
                               bool cosineSampling)
        : ShadingIntegrator(context, /*withMaterialsAndLights=*/false),
          samples_(samples),
          maxDistance_(maxDistance),
          cosineSampling_(cosineSampling) {}

  protected:
    RGB Li(const Scene& scene, const Ray& ray, SampleStream& stream, int64_t* rays) const override {
        const ShadingScene& s = shading();
        SurfacePoint hit;
        if (!s.intersect(scene, ray, &hit, rays)) return RGB(0.0f);
        // About the geometric normal, on the viewer's side (as pbrt-v3/v4).
        glm::vec3 n = hit.ng;
        if (glm::dot(n, ray.direction) > 0) n = -n;
        const ShadingFrame frame(n);
        float sum = 0;
        for (int k = 0; k < samples_; ++k) {
            const glm::vec2 u = stream.get2D();
            glm::vec3 local = cosineSampling_ ? cosineHemisphere(u) : uniformHemisphere(u);
            const float weight = cosineSampling_ ? 1.0f : 2 * local.z;  // cos / (pi pdf)
            const glm::vec3 w = frame.toWorld(local);
            if (glm::dot(w, hit.ng) * glm::dot(n, hit.ng) <= 0) continue;  // below the surface
            Ray occlusion = s.spawn(hit, w);
            occlusion.tMax = maxDistance_;
            uint8_t blocked = 0;
            scene.accelerator().occluded(&occlusion, 1, &blocked);
            ++*rays;
            if (!blocked) sum += weight;
        }
        return RGB(sum / static_cast<float>(samples_));
    }

  private:
    int samples_;
    float maxDistance_;
    bool cosineSampling_;
};

}  // namespace pbrt

PBRT_REGISTER_PLUGIN(pbrt::AmbientOcclusionIntegrator)
