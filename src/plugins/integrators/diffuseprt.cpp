// Surface integrator "diffuseprt": pbrt-v2's diffuse precomputed radiance transfer, per vertex.
// Before the first frame, every vertex of every mesh gets a visibility hemicube (spherical
// harmonics) or cube map (Haar wavelets) traced with the accelerator, turned into transfer
// (src/prt/transfer.h, as pbrt-prt does with a sequence's vismaps) and relit by the scene's
// infinite light projected into the same basis. Camera rays then take the radiance of the
// surface they hit, interpolated from its triangle's vertices; escaping rays see the
// environment. opengl_prt renders the same vertex radiance by rasterization.
// Parameters: see info() below (the table is the only source).
#include <cmath>
#include <mutex>

#include "core/stats.h"
#include "prt/vertex_radiance.h"
#include "shading/shading_integrator.h"

namespace pbrt {

class DiffusePrtIntegrator final : public ShadingIntegrator {
  public:
    static const PluginInfo& info() {
        static const PluginInfo kInfo{
            PluginCategory::Integrator,
            "diffuseprt",
            "Diffuse precomputed radiance transfer per vertex (spherical harmonics or Haar "
            "wavelets), relit by the scene's environment; ray traced.",
            prt::relightParamSpecs(),
            {"shading", "prt"},
            {shadingRayQueries()}};
        return kInfo;
    }

    static std::unique_ptr<DiffusePrtIntegrator> create(const PluginParams& params,
                                                        const CreateContext& context) {
        return std::make_unique<DiffusePrtIntegrator>(context, prt::relightOptions(params));
    }

    DiffusePrtIntegrator(const CreateContext& context, prt::RelightOptions options)
        : ShadingIntegrator(context), options_(options), diagnostics_(context.diagnostics) {}

    void preprocess(const Scene& scene, const FrameContext& frame) override {
        ShadingIntegrator::preprocess(scene, frame);
        std::call_once(relit_, [&] {
            std::optional<prt::Environment> env = prt::environmentOf(shading());
            if (!env) {
                diagnostics_.warning(SourceLocation{},
                                     "diffuseprt relights by the scene's infinite light, and it "
                                     "has none: the surfaces are black");
                env = prt::Environment{};
                env->scale = glm::dvec3(0.0);
            }
            if (shading().lights().size() > shading().infiniteLights().size())
                diagnostics_.warningOnce("prt-lights", SourceLocation{},
                                         "diffuseprt: only the infinite light is part of the "
                                         "transfer; the scene's other lights are left out");
            environment_ = *env;
            environment_.lightToWorld = options_.rotation * env->lightToWorld;
            relit_result_ = prt::relightVertices(scene, shading(), *env, options_);
            Stats::instance().setValue("prt_vertices_flipped",
                                       std::to_string(relit_result_.verticesFlipped));
            if (relit_result_.verticesFlipped > 0)
                diagnostics_.warning(
                    SourceLocation{},
                    "diffuseprt: " + std::to_string(relit_result_.verticesFlipped) + " of " +
                        std::to_string(relit_result_.vertices) +
                        " vertex normals saw under half of the sky, and less than their other "
                        "side does, and were turned ('string orientation' \"file\" keeps them as "
                        "the mesh gives them)");
            if (relit_result_.materialsWithoutDiffuse)
                diagnostics_.warningOnce("prt-material", SourceLocation{},
                                         "diffuseprt: a material with no diffuse part is "
                                         "relit as a diffuse reflectance of 0.5");
            Stats& stats = Stats::instance();
            stats.setValue("prt_vertices", std::to_string(relit_result_.vertices));
            stats.setValue("prt_transfer_values_per_vertex",
                           std::to_string(relit_result_.transferValuesPerVertex));
            char seconds[32];
            std::snprintf(seconds, sizeof seconds, "%.6f", relit_result_.transferSeconds);
            stats.setValue("prt_transfer_seconds", seconds);
        });
    }

  protected:
    RGB Li(const Scene& scene, const Ray& ray, SampleStream&, int64_t* rays) const override {
        SurfacePoint hit;
        if (!shading().intersect(scene, ray, &hit, rays))
            return RGB(prt::environmentRadiance(environment_, glm::dvec3(ray.direction)));
        return RGB(prt::radianceAt(relit_result_, scene.geometry(), hit, ray)) +
               hit.emitted(-ray.direction);
    }

  private:
    prt::RelightOptions options_;
    Diagnostics& diagnostics_;
    std::once_flag relit_;
    prt::Environment environment_;
    prt::RelightResult relit_result_;
};

}  // namespace pbrt

PBRT_REGISTER_PLUGIN(pbrt::DiffusePrtIntegrator)
