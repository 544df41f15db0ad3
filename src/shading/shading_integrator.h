// The base of the integrators that shade (directlighting, path, whitted, ambientocclusion):
// builds the ShadingScene when the integrator is created, binds it to the geometry before the
// first frame, and turns each camera ray into radiance through Li(). A sample whose estimate
// is not finite is dropped (counted in Stats as shading_samples_dropped), never written.
#pragma once

#include <memory>
#include <mutex>

#include "core/plugin/plugin.h"
#include "core/plugin/sampling.h"
#include "shading/shading_scene.h"

namespace pbrt {

class ShadingIntegrator : public BlockIntegrator {
  public:
    // withMaterialsAndLights: see ShadingScene (false for ambient occlusion).
    explicit ShadingIntegrator(const CreateContext& context, bool withMaterialsAndLights = true);

    void preprocess(const Scene& scene, const FrameContext& frame) override;
    void evaluate(const Scene& scene, const FrameContext& frame, const SampleBlock& block,
                  const RayBlock& rays, ValueBlock& out) const override;

  protected:
    // Radiance arriving along the camera ray. rays counts the rays traced.
    virtual RGB Li(const Scene& scene, const Ray& ray, SampleStream& stream,
                   int64_t* rays) const = 0;
    const ShadingScene& shading() const { return *shading_; }

  private:
    std::unique_ptr<ShadingScene> shading_;
    Diagnostics& diagnostics_;
    SourceLocation integratorLocation_;  // where the scene-wide warnings point
    std::once_flag bound_;
    bool withMaterialsAndLights_;
};

// Direct lighting at a surface point from one light: one light sample and (for lights that
// rays can hit) one BSDF sample, combined by multiple importance sampling (power heuristic).
RGB estimateDirect(const ShadingScene& shading, const Scene& scene, const SurfacePoint& at,
                   const BSDF& bsdf, const glm::vec3& wo, const Light& light, SampleStream& stream,
                   int64_t* rays);
// The sum over all lights, each with its sampleCount() samples (pbrt's "all" strategy).
RGB directFromAllLights(const ShadingScene& shading, const Scene& scene, const SurfacePoint& at,
                        const BSDF& bsdf, const glm::vec3& wo, SampleStream& stream, int64_t* rays);
// One light chosen uniformly, its estimate divided by the chance of choosing it ("one").
RGB directFromOneLight(const ShadingScene& shading, const Scene& scene, const SurfacePoint& at,
                       const BSDF& bsdf, const glm::vec3& wo, SampleStream& stream, int64_t* rays);

// The next ray of a specular chain (directlighting, whitted): samples the BSDF and, if it
// chose a specular lobe (glass picks reflection or refraction by Fresnel), multiplies beta by
// its weight and sets *ray to continue from the hit. False where the chain ends.
bool followSpecular(const ShadingScene& shading, const SurfacePoint& hit, const BSDF& bsdf,
                    const glm::vec3& wo, SampleStream& stream, RGB* beta, Ray* ray);

// The parameter every shading integrator has: the accelerator must answer ray queries.
Requirement shadingRayQueries();

}  // namespace pbrt
