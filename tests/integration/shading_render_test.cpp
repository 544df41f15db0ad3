// Whole renders through the shading integrators, checked against closed forms: white furnaces
// (the image is 1 everywhere), a closed emitting sphere (path: E / (1 - albedo); direct
// lighting: E + albedo E), and directlighting against path where there is no indirect light.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <cstdio>

#include "core/image/image_io.h"
#include "core/pipeline/render_job.h"
#include "core/plugin/loader.h"
#include "core/runtime/stats.h"
#include "core/scene/parser.h"

namespace pbrt {
namespace {

std::string tempPath(const std::string& name) {
    return ::testing::TempDir() + "/pbrt_shading_" + std::to_string(getpid()) + "_" + name;
}

struct Rendered {
    RGBImage image;
    std::vector<std::string> warnings;
};

// Renders scene text whose Film writes @OUT@; returns the image.
Rendered render(std::string text, const std::string& name) {
    const std::string out = tempPath(name + ".exr");
    for (size_t at = text.find("@OUT@"); at != std::string::npos; at = text.find("@OUT@", at))
        text.replace(at, 5, out);
    Diagnostics diag([](const std::string&) {});
    SceneDescription d = parseSceneString(text, name + ".pbrt", diag, ".");
    PluginRegistry registry;
    LoadedScene loaded = loadScene(d, registry, diag);
    RenderJob job{*loaded.scene,
                  *loaded.sampler,
                  *loaded.camera,
                  *loaded.integrator,
                  *loaded.film,
                  loaded.cameraToWorld,
                  RenderOptions{},
                  diag,
                  {}};
    job.options.quiet = true;
    loaded.renderer->render(job);
    EXPECT_EQ(job.filesWritten, std::vector<std::string>{out});
    Rendered r{readEXR(out), diag.warnings()};
    std::remove(out.c_str());
    return r;
}

std::string camera(const std::string& lookAt, int resolution, int spp) {
    return lookAt +
           "\nCamera \"perspective\" \"float fov\" 40\n"
           "Film \"image\" \"integer xresolution\" " +
           std::to_string(resolution) + " \"integer yresolution\" " + std::to_string(resolution) +
           " \"string filename\" \"@OUT@\"\n"
           "Sampler \"lowdiscrepancy\" \"integer pixelsamples\" " +
           std::to_string(spp) + "\n";
}

struct Summary {
    double mean = 0, minimum = 1e30, maximum = -1e30;
};

Summary summarize(const RGBImage& image) {
    Summary s;
    for (const glm::vec3& p : image.pixels)
        for (int c = 0; c < 3; ++c) {
            s.mean += p[c];
            s.minimum = std::min(s.minimum, static_cast<double>(p[c]));
            s.maximum = std::max(s.maximum, static_cast<double>(p[c]));
        }
    s.mean /= 3.0 * static_cast<double>(image.pixels.size());
    std::printf("image: mean %.5f min %.5f max %.5f\n", s.mean, s.minimum, s.maximum);
    return s;
}

// An albedo-1 convex object under an infinite light of radiance 1: every pixel, object or
// background, is 1 (the object reflects exactly the irradiance pi it receives).
std::string furnace(const std::string& integrator) {
    return camera("LookAt 0 0 -5  0 0 0  0 1 0", 24, 64) + "SurfaceIntegrator \"" + integrator +
           "\"\nWorldBegin\n"
           "LightSource \"infinite\" \"rgb L\" [1 1 1]\n"
           "Material \"matte\" \"rgb Kd\" [1 1 1]\n"
           "Shape \"sphere\" \"float radius\" 1.5\n"
           "WorldEnd\n";
}

TEST(ShadingRender, WhiteFurnaceDirectLighting) {
    const Rendered r = render(furnace("directlighting"), "furnace_direct");
    const Summary s = summarize(r.image);
    EXPECT_NEAR(s.mean, 1.0, 0.005);
    EXPECT_GT(s.minimum, 0.9);
    EXPECT_LT(s.maximum, 1.1);
}

TEST(ShadingRender, WhiteFurnacePath) {
    const Rendered r = render(furnace("path"), "furnace_path");
    const Summary s = summarize(r.image);
    EXPECT_NEAR(s.mean, 1.0, 0.005);
    EXPECT_GT(s.minimum, 0.9);
    EXPECT_LT(s.maximum, 1.1);
}

// Inside a closed diffuse sphere of albedo a emitting E towards its inside, radiance is
// E / (1 - a) everywhere (path tracing, all bounces); direct lighting sees E + a E.
std::string closedSphere(const std::string& integrator) {
    return camera("LookAt 0 0 0  0 0 1  0 1 0", 16, 64) + "SurfaceIntegrator \"" + integrator +
           "\" \"integer maxdepth\" 200\n"
           "WorldBegin\n"
           "Material \"matte\" \"rgb Kd\" [0.5 0.5 0.5]\n"
           "AreaLightSource \"area\" \"rgb L\" [0.5 0.5 0.5] \"bool twosided\" true\n"
           "Shape \"sphere\" \"float radius\" 2\n"
           "WorldEnd\n";
}

TEST(ShadingRender, ClosedEmittingSpherePathConverges) {
    const Rendered r = render(closedSphere("path"), "closed_path");
    const Summary s = summarize(r.image);
    EXPECT_NEAR(s.mean, 1.0, 0.01);
    EXPECT_GT(s.minimum, 0.8);
    EXPECT_LT(s.maximum, 1.2);
}

TEST(ShadingRender, ClosedEmittingSphereDirectLightingIsOneBounce) {
    const Rendered r = render(closedSphere("directlighting"), "closed_direct");
    const Summary s = summarize(r.image);
    EXPECT_NEAR(s.mean, 0.75, 0.005);
    EXPECT_GT(s.minimum, 0.7);
    EXPECT_LT(s.maximum, 0.8);
}

// A convex sphere lit by a point light and a black spherical area light, nothing else: no
// light can arrive by more than one bounce, so path tracing equals direct lighting.
std::string noIndirect(const std::string& integrator) {
    return camera("LookAt 0 0 -6  0 0 0  0 1 0", 24, 256) + "SurfaceIntegrator \"" + integrator +
           "\"\nWorldBegin\n"
           "LightSource \"point\" \"rgb I\" [40 30 20] \"point3 from\" [-3 3 -3]\n"
           "AttributeBegin\n"
           "Translate 3 2 -2\n"
           "Material \"matte\" \"rgb Kd\" [0 0 0]\n"
           "AreaLightSource \"area\" \"rgb L\" [60 60 80]\n"
           "Shape \"sphere\" \"float radius\" 0.5\n"
           "AttributeEnd\n"
           "Material \"plastic\" \"rgb Kd\" [0.5 0.4 0.3] \"rgb Ks\" [0.3 0.3 0.3] "
           "\"float roughness\" 0.05\n"
           "Shape \"sphere\" \"float radius\" 1.5\n"
           "WorldEnd\n";
}

TEST(ShadingRender, DirectLightingAgreesWithPathWithoutIndirectLight) {
    const Rendered direct = render(noIndirect("directlighting"), "noindirect_direct");
    const Rendered path = render(noIndirect("path"), "noindirect_path");
    ASSERT_EQ(direct.image.pixels.size(), path.image.pixels.size());
    // Means agree to 1%; pixels agree within the noise of 256 samples.
    const Summary a = summarize(direct.image), b = summarize(path.image);
    EXPECT_GT(a.mean, 0.05);
    EXPECT_NEAR(a.mean, b.mean, 0.01 * a.mean);
    double squared = 0;
    for (size_t i = 0; i < direct.image.pixels.size(); ++i) {
        const glm::vec3 d = direct.image.pixels[i] - path.image.pixels[i];
        squared += glm::dot(d, d) / 3.0;
    }
    const double rms = std::sqrt(squared / static_cast<double>(direct.image.pixels.size()));
    EXPECT_LT(rms, 0.1 * a.mean) << "rms " << rms;
}

}  // namespace
}  // namespace pbrt
