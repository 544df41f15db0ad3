// Camera "hemicube_camera_global": rays through the texel centres of a cube map at the camera
// position, aligned with the world axes (the seed's "postfix global", for bases such as
// wavelets that cannot be rotated per vertex): all six faces.
// Face order, axes and texel centres: src/core/hemicube/hemicube.h (docs/hemicube.md).
// Parameters: see info() below (the table is the only source).
#include "core/plugin/camera_util.h"
#include "core/plugin/plugin.h"

namespace pbrt {

class HemicubeCameraGlobal final : public Camera {
  public:
    static const PluginInfo& info() {
        static const PluginInfo kInfo{
            PluginCategory::Camera,
            "hemicube_camera_global",
            "Rays through the texel centres of all six cube-map faces at the camera position, in "
            "world axes.",
            {},
            {Capability::HemicubeRays, Capability::HemicubeGlobal},
            {{PluginCategory::Sampler, Capability::HemicubeFaces,
              "use Sampler \"hemicube_sampler\""}}};
        return kInfo;
    }

    static std::unique_ptr<HemicubeCameraGlobal> create(const PluginParams&, const CreateContext&) {
        return std::make_unique<HemicubeCameraGlobal>();
    }

    void generateRays(const FrameContext& frame, const SampleBlock& block,
                      RayBlock& out) const override {
        hemicubeRays(frame.cameraToWorld, /*global=*/true, block, out);
    }
};

}  // namespace pbrt

PBRT_REGISTER_PLUGIN(pbrt::HemicubeCameraGlobal)
