// Camera "orthographic": parallel rays along the camera's +z through the screen window.
// Parameters: see info() below (the table is the only source).
#include "core/plugin/camera_util.h"
#include "core/plugin/plugin.h"

namespace pbrt {

class OrthographicCamera final : public Camera {
  public:
    static const PluginInfo& info() {
        static const PluginInfo kInfo{
            PluginCategory::Camera,
            "orthographic",
            "Orthographic projection of the screen window (camera space units).",
            {{"float", "lensradius", "0", "thin-lens radius; 0 = pinhole"},
             {"float", "focaldistance", "1e6", "distance of the plane in focus"},
             {"float", "frameaspectratio", "", "overrides the film's aspect ratio"},
             {"float", "screenwindow", "", "xmin xmax ymin ymax of the screen window"},
             {"float", "shutteropen", "0", "shutter open time (motion is not simulated)"},
             {"float", "shutterclose", "1", "shutter close time"}},
            {Capability::ImageRays},
            {}};
        return kInfo;
    }

    static std::unique_ptr<OrthographicCamera> create(const PluginParams& params,
                                                      const CreateContext& context) {
        double lensRadius = params.getFloat("lensradius");
        double focalDistance = params.getFloat("focaldistance");
        if (!(lensRadius >= 0)) params.fail("lensradius", "'float lensradius' must be >= 0");
        if (!(focalDistance > 0))
            params.fail("focaldistance", "'float focaldistance' must be positive");
        params.getFloat("shutteropen");
        params.getFloat("shutterclose");
        return std::make_unique<OrthographicCamera>(computeScreenWindow(params, context.film),
                                                    context.film, lensRadius, focalDistance);
    }

    OrthographicCamera(ScreenWindow window, ImageGeometry film, double lensRadius,
                       double focalDistance)
        : window_(window), film_(film), lensRadius_(lensRadius), focalDistance_(focalDistance) {}

    void generateRays(const FrameContext& frame, const SampleBlock& block,
                      RayBlock& out) const override {
        out.rays.resize(block.samples.size());
        out.weights.assign(block.samples.size(), 1.0f);
        for (size_t i = 0; i < block.samples.size(); ++i) {
            const CameraSample& s = block.samples[i];
            glm::dvec2 screen = window_.fromRaster(s.imageX, s.imageY, film_);
            glm::dvec3 origin(screen, 0.0), direction(0, 0, 1);
            if (lensRadius_ > 0) {
                glm::dvec2 lens = lensRadius_ * concentricSampleDisk(s.lensU, s.lensV);
                glm::dvec3 focus = origin + direction * focalDistance_;
                origin += glm::dvec3(lens, 0.0);
                direction = focus - origin;
            }
            out.rays[i] = cameraToWorldRay(frame.cameraToWorld, origin, direction);
        }
    }

  private:
    ScreenWindow window_;
    ImageGeometry film_;
    double lensRadius_, focalDistance_;
};

}  // namespace pbrt

PBRT_REGISTER_PLUGIN(pbrt::OrthographicCamera)
