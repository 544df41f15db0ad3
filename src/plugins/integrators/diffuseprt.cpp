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

#include "core/runtime/stats.h"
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
            {Capability::Shading, Capability::Prt},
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
            prt::RelitScene relit = prt::relightScene(scene, shading(), options_, "diffuseprt",
                                                      SourceLocation{}, diagnostics_);
            environment_ = relit.rotated;
            relit_result_ = std::move(relit.relit);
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
