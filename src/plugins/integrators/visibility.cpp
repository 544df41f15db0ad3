// Surface integrator "visibility": occlusion queries only, no shading. A sample is 1 where its
// ray escapes the scene (within maxdistance) and 0 where anything blocks it. The rays of a
// block go to the accelerator together.
// Parameters: see info() below (the table is the only source).
#include <algorithm>
#include <cmath>

#include "core/plugin/plugin.h"
#include "core/plugin/scene.h"
#include "core/runtime/stats.h"

namespace pbrt {

class VisibilityIntegrator final : public BlockIntegrator {
  public:
    static const PluginInfo& info() {
        static const PluginInfo kInfo{
            PluginCategory::Integrator,
            "visibility",
            "1 where the ray escapes, 0 where it is blocked: occlusion queries, no shading.",
            {{"float", "maxdistance", "1e30",
              "occluders farther than this along the ray are ignored (ambient occlusion "
              "radius)"}},
            {Capability::Visibility},
            {{PluginCategory::Accelerator, Capability::RayQueries,
              "use Accelerator \"embree\" or \"objectlist\""}}};
        return kInfo;
    }

    static std::unique_ptr<VisibilityIntegrator> create(const PluginParams& params,
                                                        const CreateContext&) {
        double maxDistance = params.getFloat("maxdistance");
        if (!(maxDistance > 0)) params.fail("maxdistance", "'float maxdistance' must be positive");
        return std::make_unique<VisibilityIntegrator>(
            static_cast<float>(std::min(maxDistance, 1e30)));
    }

    explicit VisibilityIntegrator(float maxDistance) : maxDistance_(maxDistance) {}

    void evaluate(const Scene& scene, const FrameContext&, const SampleBlock& block,
                  const RayBlock& rays, ValueBlock& out) const override {
        const size_t n = block.samples.size();
        thread_local std::vector<uint8_t> blocked;
        blocked.assign(n, 0);
        out.values.assign(n, glm::vec3(0.0f));
        // Usually every sample has a ray that maxdistance does not shorten: the rays go to the
        // accelerator as they are. Otherwise the traced ones are gathered first.
        bool direct = true;
        for (size_t i = 0; i < n && direct; ++i)
            direct = rays.weights[i] != 0.0f && shortened(rays.rays[i]).tMax == rays.rays[i].tMax;
        int64_t traced = 0, hits = 0;
        if (direct) {
            if (n > 0) scene.accelerator().occluded(rays.rays.data(), n, blocked.data());
            traced = static_cast<int64_t>(n);
            for (size_t i = 0; i < n; ++i) {
                hits += blocked[i];
                out.values[i] = glm::vec3(blocked[i] ? 0.0f : 1.0f);
            }
        } else {
            // Samples without a ray (weight 0) are not traced and read 0.
            thread_local std::vector<Ray> gathered;
            thread_local std::vector<uint32_t> which;
            gathered.clear();
            which.clear();
            for (size_t i = 0; i < n; ++i) {
                if (rays.weights[i] == 0.0f) continue;
                gathered.push_back(shortened(rays.rays[i]));
                which.push_back(static_cast<uint32_t>(i));
            }
            if (!gathered.empty())
                scene.accelerator().occluded(gathered.data(), gathered.size(), blocked.data());
            traced = static_cast<int64_t>(gathered.size());
            for (size_t k = 0; k < gathered.size(); ++k) {
                hits += blocked[k];
                out.values[which[k]] = glm::vec3(blocked[k] ? 0.0f : 1.0f);
            }
        }
        Stats::instance().raysTraced += traced;
        Stats::instance().raysBlocked += hits;
    }

  private:
    Ray shortened(Ray r) const {
        r.tMax = std::min(r.tMax, maxDistance_);
        return r;
    }

    float maxDistance_;
};

}  // namespace pbrt

PBRT_REGISTER_PLUGIN(pbrt::VisibilityIntegrator)
