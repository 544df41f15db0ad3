// Camera "hemisphere_camera_global": the hemisphere about the world +y axis in latitude-longitude
// layout, as the seed defines it: for image position (x, y) on an Nx x Ny film,
//     theta = (pi/2) (y / Ny),  phi = 2 pi (x / Nx),
//     d = M [sin theta cos phi, cos theta, sin theta sin phi]
// with M the translation to the camera position only: the world axes, as the seed's "postfix
// global" asks, so every frame samples the same directions. The pole is world +y.
// Parameters: see info() below (the table is the only source).
#include <cmath>

#include "core/plugin/camera_util.h"
#include "core/plugin/plugin.h"

namespace pbrt {

class HemisphereCameraGlobal final : public Camera {
  public:
    static const PluginInfo& info() {
        static const PluginInfo kInfo{
            PluginCategory::Camera,
            "hemisphere_camera_global",
            "The hemisphere about the world +y axis at the camera position, latitude-longitude "
            "layout.",
            {},
            {Capability::ImageRays, Capability::Hemisphere, Capability::HemisphereGlobal},
            {}};
        return kInfo;
    }

    static std::unique_ptr<HemisphereCameraGlobal> create(const PluginParams&,
                                                          const CreateContext& context) {
        return std::make_unique<HemisphereCameraGlobal>(context.film);
    }

    explicit HemisphereCameraGlobal(ImageGeometry film) : film_(film) {}

    void generateRays(const FrameContext& frame, const SampleBlock& block,
                      RayBlock& out) const override {
        hemisphereRays(frame.cameraToWorld, /*global=*/true, film_, block, out);
    }

  private:
    ImageGeometry film_;
};

}  // namespace pbrt

PBRT_REGISTER_PLUGIN(pbrt::HemisphereCameraGlobal)
