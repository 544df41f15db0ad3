// Camera "hemisphere_camera": the hemisphere above the camera in latitude-longitude layout, as
// the seed defines it: for image position (x, y) on an Nx x Ny film,
//     theta = (pi/2) (y / Ny),  phi = 2 pi (x / Nx),
//     d = M [sin theta cos phi, cos theta, sin theta sin phi]
// with M camera-to-world. The pole is the camera's +y axis (its up vector): a modified
// environment camera. The sequence renderer therefore points the up vector, not the view, at
// the vertex normal for this camera ("axis-up").
// Parameters: see info() below (the table is the only source).
#include <cmath>

#include "core/plugin/camera_util.h"
#include "core/plugin/plugin.h"

namespace pbrt {

class HemisphereCamera final : public Camera {
  public:
    static const PluginInfo& info() {
        static const PluginInfo kInfo{
            PluginCategory::Camera,
            "hemisphere_camera",
            "The hemisphere about the camera's up (+y) axis in latitude-longitude layout: theta "
            "from the pole down the rows, phi around the columns.",
            {},
            {Capability::ImageRays, Capability::Hemisphere, Capability::AxisUp},
            {}};
        return kInfo;
    }

    static std::unique_ptr<HemisphereCamera> create(const PluginParams&,
                                                    const CreateContext& context) {
        return std::make_unique<HemisphereCamera>(context.film);
    }

    explicit HemisphereCamera(ImageGeometry film) : film_(film) {}

    void generateRays(const FrameContext& frame, const SampleBlock& block,
                      RayBlock& out) const override {
        hemisphereRays(frame.cameraToWorld, /*global=*/false, film_, block, out);
    }

  private:
    ImageGeometry film_;
};

}  // namespace pbrt

PBRT_REGISTER_PLUGIN(pbrt::HemisphereCamera)
