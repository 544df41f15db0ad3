#include "shading/shading_integrator.h"

#include <cmath>

#include "core/runtime/stats.h"

namespace pbrt {

Requirement shadingRayQueries() {
    return {PluginCategory::Accelerator, Capability::RayQueries,
            "use Accelerator \"embree\" or \"objectlist\""};
}

namespace {

// Whether a shape emits (AreaLightSource before it), in the world or in an object.
bool anyShapeEmits(const SceneDescription& scene) {
    for (const ShapeDesc& shape : scene.shapes)
        if (shape.areaLight >= 0) return true;
    for (const auto& object : scene.objects)
        for (const ShapeDesc& shape : object.second)
            if (shape.areaLight >= 0) return true;
    return false;
}

constexpr const char* kNoLights = "the scene has no light sources: the image is black";

}  // namespace

ShadingIntegrator::ShadingIntegrator(const CreateContext& context, bool withMaterialsAndLights)
    : shading_(std::make_unique<ShadingScene>(context.scene, context.diagnostics,
                                              withMaterialsAndLights)),
      diagnostics_(context.diagnostics),
      integratorLocation_(context.scene.surfaceIntegrator.location.valid()
                              ? context.scene.surfaceIntegrator.location
                              : context.scene.worldBegin),
      withMaterialsAndLights_(withMaterialsAndLights) {
    // Said while the scene loads, so that pbrt --check counts it; an emitter whose shapes hold
    // no geometry is only found when the lights are bound (below), with the same warning once.
    if (withMaterialsAndLights_ && shading_->lights().empty() && !anyShapeEmits(context.scene))
        diagnostics_.warningOnce("no-lights", integratorLocation_, kNoLights);
}

void ShadingIntegrator::preprocess(const Scene& scene, const FrameContext&) {
    std::call_once(bound_, [&] {
        shading_->bind(scene.geometry(), diagnostics_);
        if (withMaterialsAndLights_ && shading_->lights().empty())
            diagnostics_.warningOnce("no-lights", integratorLocation_, kNoLights);
    });
}

void ShadingIntegrator::evaluate(const Scene& scene, const FrameContext& frame,
                                 const SampleBlock& block, const RayBlock& rays,
                                 ValueBlock& out) const {
    const size_t n = block.samples.size();
    out.values.assign(n, glm::vec3(0.0f));
    int64_t traced = 0, dropped = 0;
    for (size_t i = 0; i < n; ++i) {
        const float weight = rays.weights[i];
        if (weight == 0.0f) continue;
        SampleStream stream(block, block.samples[i], frame.index);
        Ray ray = rays.rays[i];
        const float len = glm::length(ray.direction);
        if (!(len > 0) || !std::isfinite(len)) continue;
        ray.direction /= len;
        if (ray.tMax < kRayUnbounded) ray.tMax *= len;
        const RGB L = Li(scene, ray, stream, &traced) * weight;
        if (std::isfinite(L.r) && std::isfinite(L.g) && std::isfinite(L.b) && L.r >= 0 &&
            L.g >= 0 && L.b >= 0) {
            out.values[i] = L;
        } else {
            ++dropped;
        }
    }
    Stats& stats = Stats::instance();
    stats.raysTraced += traced;
    if (dropped) stats.shadingSamplesDropped += dropped;
}

RGB estimateDirect(const ShadingScene& shading, const Scene& scene, const SurfacePoint& at,
                   const BSDF& bsdf, const glm::vec3& wo, const Light& light, SampleStream& stream,
                   int64_t* rays) {
    const glm::vec2 uLight = stream.get2D();
    const float uLobe = stream.get1D();
    const glm::vec2 uBsdf = stream.get2D();
    RGB L(0.0f);
    const glm::vec3& ns = bsdf.shadingNormal();

    LightSample ls;
    if (light.sample(at.p, uLight, &ls) && ls.pdf > 0 && !isBlack(ls.radiance)) {
        const RGB f = bsdf.f(wo, ls.wi) * std::abs(glm::dot(ls.wi, ns));
        if (!isBlack(f) && shading.unoccluded(scene, at, ls, rays)) {
            if (light.isDelta()) {
                L += f * ls.radiance / ls.pdf;
            } else {
                const float bsdfPdf = bsdf.pdf(wo, ls.wi);
                L += f * ls.radiance * (powerHeuristic(ls.pdf, bsdfPdf) / ls.pdf);
            }
        }
    }
    if (light.isDelta()) return L;

    BSDFSample bs;
    if (!bsdf.sample(wo, uLobe, uBsdf, /*nonSpecularOnly=*/true, &bs) || !(bs.pdf > 0)) return L;
    const RGB f = bs.f * std::abs(glm::dot(bs.wi, ns));
    if (isBlack(f)) return L;
    SurfacePoint hit;
    RGB Li(0.0f);
    float lightPdf = 0;
    if (shading.intersect(scene, shading.spawn(at, bs.wi), &hit, rays)) {
        if (hit.areaLight == &light) {
            Li = hit.emitted(-bs.wi);
            lightPdf = light.pdfHit(at.p, hit.p, hit.ng);
        }
    } else if (light.isInfinite()) {
        Li = light.escaped(bs.wi);
        lightPdf = light.pdfEscaped(at.p, bs.wi);
    }
    if (!isBlack(Li) && lightPdf > 0) L += f * Li * (powerHeuristic(bs.pdf, lightPdf) / bs.pdf);
    return L;
}

RGB directFromAllLights(const ShadingScene& shading, const Scene& scene, const SurfacePoint& at,
                        const BSDF& bsdf, const glm::vec3& wo, SampleStream& stream,
                        int64_t* rays) {
    RGB L(0.0f);
    for (const Light* light : shading.lights()) {
        const int n = light->sampleCount();
        RGB sum(0.0f);
        for (int k = 0; k < n; ++k)
            sum += estimateDirect(shading, scene, at, bsdf, wo, *light, stream, rays);
        L += sum / static_cast<float>(n);
    }
    return L;
}

RGB directFromOneLight(const ShadingScene& shading, const Scene& scene, const SurfacePoint& at,
                       const BSDF& bsdf, const glm::vec3& wo, SampleStream& stream, int64_t* rays) {
    const auto& lights = shading.lights();
    if (lights.empty()) return RGB(0.0f);
    const int count = static_cast<int>(lights.size());
    const int pick =
        std::min(static_cast<int>(stream.get1D() * static_cast<float>(count)), count - 1);
    return estimateDirect(shading, scene, at, bsdf, wo, *lights[static_cast<size_t>(pick)], stream,
                          rays) *
           static_cast<float>(count);
}

bool followSpecular(const ShadingScene& shading, const SurfacePoint& hit, const BSDF& bsdf,
                    const glm::vec3& wo, SampleStream& stream, RGB* beta, Ray* ray) {
    BSDFSample bs;
    const float uLobe = stream.get1D();
    if (!bsdf.sample(wo, uLobe, stream.get2D(), false, &bs) || !bs.specular) return false;
    *beta *= bs.f * std::abs(glm::dot(bs.wi, hit.ns)) / bs.pdf;
    if (isBlack(*beta)) return false;
    *ray = shading.spawn(hit, bs.wi);
    return true;
}

}  // namespace pbrt
