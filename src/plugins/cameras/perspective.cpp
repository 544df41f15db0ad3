// Camera "perspective": pbrt's pinhole / thin-lens perspective camera.
// Parameters: see info() below (the table is the only source).
#include <cmath>

#include "core/plugin/camera_util.h"
#include "core/plugin/plugin.h"

namespace pbrt {

class PerspectiveCamera final : public Camera {
  public:
    static const PluginInfo& info() {
        static const PluginInfo kInfo{
            PluginCategory::Camera,
            "perspective",
            "Perspective projection; fov spans the shorter image axis, as in pbrt.",
            {{"float", "fov", "90", "field of view in degrees, across the shorter image axis"},
             {"float", "halffov", "", "half the field of view (pbrt-v1); used if fov is absent"},
             {"float", "lensradius", "0", "thin-lens radius; 0 = pinhole"},
             {"float", "focaldistance", "1e6", "distance of the plane in focus"},
             {"float", "frameaspectratio", "", "overrides the film's aspect ratio"},
             {"float", "screenwindow", "", "xmin xmax ymin ymax of the screen window"},
             {"float", "shutteropen", "0", "shutter open time (motion is not simulated)"},
             {"float", "shutterclose", "1", "shutter close time"}},
            {Capability::ImageRays},
            {}};
        return kInfo;
    }

    static std::unique_ptr<PerspectiveCamera> create(const PluginParams& params,
                                                     const CreateContext& context) {
        double fov = params.getFloat("fov");
        if (!params.has("fov") && params.has("halffov")) fov = 2 * params.getFloat("halffov");
        if (!(fov > 0 && fov < 180))
            params.fail(
                params.has("fov") ? "fov" : "halffov",
                "field of view must be between 0 and 180 degrees, got " + std::to_string(fov));
        double lensRadius = params.getFloat("lensradius");
        double focalDistance = params.getFloat("focaldistance");
        if (!(lensRadius >= 0)) params.fail("lensradius", "'float lensradius' must be >= 0");
        if (!(focalDistance > 0))
            params.fail("focaldistance", "'float focaldistance' must be positive");
        params.getFloat("shutteropen");
        params.getFloat("shutterclose");
        return std::make_unique<PerspectiveCamera>(computeScreenWindow(params, context.film),
                                                   context.film, fov, lensRadius, focalDistance);
    }

    PerspectiveCamera(ScreenWindow window, ImageGeometry film, double fov, double lensRadius,
                      double focalDistance)
        : window_(window),
          film_(film),
          tanHalfFov_(std::tan(fov * M_PI / 360.0)),
          lensRadius_(lensRadius),
          focalDistance_(focalDistance) {}

    void generateRays(const FrameContext& frame, const SampleBlock& block,
                      RayBlock& out) const override {
        out.rays.resize(block.samples.size());
        out.weights.assign(block.samples.size(), 1.0f);
        for (size_t i = 0; i < block.samples.size(); ++i) {
            const CameraSample& s = block.samples[i];
            glm::dvec2 screen = window_.fromRaster(s.imageX, s.imageY, film_);
            glm::dvec3 direction(screen.x * tanHalfFov_, screen.y * tanHalfFov_, 1.0);
            glm::dvec3 origin(0.0);
            if (lensRadius_ > 0) {
                glm::dvec2 lens = lensRadius_ * concentricSampleDisk(s.lensU, s.lensV);
                glm::dvec3 focus = direction * focalDistance_;  // direction.z == 1
                origin = glm::dvec3(lens, 0.0);
                direction = focus - origin;
            }
            out.rays[i] = cameraToWorldRay(frame.cameraToWorld, origin, direction);
        }
    }

  private:
    ScreenWindow window_;
    ImageGeometry film_;
    double tanHalfFov_, lensRadius_, focalDistance_;
};

}  // namespace pbrt

PBRT_REGISTER_PLUGIN(pbrt::PerspectiveCamera)
