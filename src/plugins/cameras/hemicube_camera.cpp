// Camera "hemicube_camera": rays through the texel centres of the hemicube above the camera
// position, in the camera frame: +Z (the top face) is the view direction, the side faces are
// computed above the horizon only (the hemicube sampler yields just those texels).
// Face order, axes and texel centres: src/core/hemicube/hemicube.h (docs/hemicube.md).
// Parameters: see info() below (the table is the only source).
#include "core/plugin/camera_util.h"
#include "core/plugin/plugin.h"

namespace pbrt {

class HemicubeCamera final : public Camera {
  public:
    static const PluginInfo& info() {
        static const PluginInfo kInfo{
            PluginCategory::Camera,
            "hemicube_camera",
            "Rays through the texel centres of the hemicube above the camera, in the camera frame "
            "(view = top face).",
            {},
            {Capability::HemicubeRays, Capability::HemicubeLocal, Capability::AxisView},
            {{PluginCategory::Sampler, Capability::HemicubeFaces,
              "use Sampler \"hemicube_sampler\""}}};
        return kInfo;
    }

    static std::unique_ptr<HemicubeCamera> create(const PluginParams&, const CreateContext&) {
        return std::make_unique<HemicubeCamera>();
    }

    void generateRays(const FrameContext& frame, const SampleBlock& block,
                      RayBlock& out) const override {
        hemicubeRays(frame.cameraToWorld, /*global=*/false, block, out);
    }
};

}  // namespace pbrt

PBRT_REGISTER_PLUGIN(pbrt::HemicubeCamera)
