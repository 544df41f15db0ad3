// Camera "environment": the full sphere of directions in latitude-longitude layout (pbrt-v2).
// Raster (x, y) maps to theta = pi y / yres, phi = 2 pi x / xres and the camera-space
// direction (sin theta cos phi, cos theta, sin theta sin phi): camera +y is the image's top.
// Parameters: see info() below (the table is the only source).
#include <cmath>

#include "core/plugin/camera_util.h"
#include "core/plugin/plugin.h"

namespace pbrt {

class EnvironmentCamera final : public Camera {
  public:
    static const PluginInfo& info() {
        static const PluginInfo kInfo{
            PluginCategory::Camera,
            "environment",
            "Latitude-longitude map of all directions around the camera position (pbrt-v2).",
            {{"float", "shutteropen", "0", "shutter open time (motion is not simulated)"},
             {"float", "shutterclose", "1", "shutter close time"},
             {"float", "frameaspectratio", "", "accepted for pbrt compatibility; unused"},
             {"float", "screenwindow", "", "accepted for pbrt compatibility; unused"},
             {"string", "mapping", "equirect", "pbrt-v4 'spherical' mapping; only equirect"}},
            {Capability::ImageRays},
            {}};
        return kInfo;
    }

    static std::unique_ptr<EnvironmentCamera> create(const PluginParams& params,
                                                     const CreateContext& context) {
        for (const char* unused : {"shutteropen", "shutterclose", "frameaspectratio"})
            params.raw().markUsed(unused);
        params.raw().markUsed("screenwindow");
        std::string mapping = params.getString("mapping");
        if (mapping != "equirect")
            params.fail("mapping",
                        "camera 'environment' supports only mapping \"equirect\", "
                        "not \"" +
                            mapping + "\"");
        return std::make_unique<EnvironmentCamera>(context.film);
    }

    explicit EnvironmentCamera(ImageGeometry film) : film_(film) {}

    void generateRays(const FrameContext& frame, const SampleBlock& block,
                      RayBlock& out) const override {
        out.rays.resize(block.samples.size());
        out.weights.assign(block.samples.size(), 1.0f);
        for (size_t i = 0; i < block.samples.size(); ++i) {
            const CameraSample& s = block.samples[i];
            double theta = M_PI * s.imageY / film_.yResolution;
            double phi = 2 * M_PI * s.imageX / film_.xResolution;
            glm::dvec3 direction(std::sin(theta) * std::cos(phi), std::cos(theta),
                                 std::sin(theta) * std::sin(phi));
            out.rays[i] = cameraToWorldRay(frame.cameraToWorld, glm::dvec3(0.0), direction);
        }
    }

  private:
    ImageGeometry film_;
};

}  // namespace pbrt

PBRT_REGISTER_PLUGIN(pbrt::EnvironmentCamera)
