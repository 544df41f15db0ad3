// End to end: perspective + visibility + image, pixel values read back from the EXR and checked
// against the geometry computed independently here.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>

#include "core/image/image_io.h"
#include "core/pipeline/render_job.h"
#include "core/plugin/loader.h"
#include "core/runtime/parallel.h"
#include "core/runtime/stats.h"
#include "core/scene/parser.h"

namespace pbrt {
namespace {

std::string tempPath(const std::string& name) {
    return ::testing::TempDir() + "/pbrt_render_" + std::to_string(getpid()) + "_" + name;
}

// Renders `scene` (text) and returns the image written.
RGBImage render(const std::string& scene, const std::string& output) {
    Diagnostics diag([](const std::string&) {});
    SceneDescription d = parseSceneString(scene, "render_test.pbrt", diag, ".");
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
    EXPECT_EQ(job.filesWritten, std::vector<std::string>{output});
    return readEXR(output);
}

// Camera at the origin looking down +z, fov 90 on a 64x48 film: the pixel centre (x, y) looks
// along (sx, sy, 1) with sx = (-1 + 2 (x + 0.5) / 64) * aspect ... computed below.
glm::dvec3 pixelDirection(int x, int y, int w, int h) {
    double aspect = static_cast<double>(w) / h;
    double sx = -aspect + 2 * aspect * (x + 0.5) / w;
    double sy = 1 - 2 * (y + 0.5) / h;
    return glm::normalize(glm::dvec3(sx, sy, 1.0));  // tan(45 deg) = 1
}

std::string sceneText(const std::string& accelerator, const std::string& output) {
    return "LookAt 0 0 0  0 0 1  0 1 0\n"
           "Camera \"perspective\" \"float fov\" 90\n"
           "Film \"image\" \"integer xresolution\" 64 \"integer yresolution\" 48 "
           "\"string filename\" \"" +
           output +
           "\"\n"
           "Sampler \"stratified\" \"integer xsamples\" 1 \"integer ysamples\" 1 "
           "\"bool jitter\" \"false\"\n"
           "SurfaceIntegrator \"visibility\"\n"
           "Accelerator \"" +
           accelerator +
           "\"\n"
           "WorldBegin\n"
           // A sphere of radius 1 centred at (1.5, 0.5, 6).
           "AttributeBegin Translate 1.5 0.5 6 Shape \"sphere\" \"float radius\" 1 AttributeEnd\n"
           // A quad at z = 4 covering x < -0.5 (a wall on the left), transformed by Rotate 0.
           "Shape \"trianglemesh\" \"integer indices\" [0 1 2 0 2 3]\n"
           "  \"point P\" [-100 -100 4  -0.5 -100 4  -0.5 100 4  -100 100 4]\n"
           "WorldEnd\n";
}

// The expected value at a pixel, or -1 where the pixel centre is too close to an edge to say.
double expected(int x, int y, int w, int h) {
    glm::dvec3 d = pixelDirection(x, y, w, h);
    // Wall: the ray reaches z = 4 at x = 4 dx/dz.
    double wallX = 4 * d.x / d.z;
    if (std::abs(wallX + 0.5) < 1e-5) return -1;
    if (wallX < -0.5) return 0;
    // Sphere: distance from its centre to the ray line.
    glm::dvec3 c(1.5, 0.5, 6);
    double along = glm::dot(c, d);
    double dist = glm::length(c - along * d);
    if (std::abs(dist - 1.0) < 1e-5) return -1;
    return dist < 1.0 ? 0 : 1;
}

class RenderTest : public ::testing::TestWithParam<const char*> {};

TEST_P(RenderTest, VisibilityImageMatchesGeometry) {
    std::string output = tempPath(std::string(GetParam()) + ".exr");
    Stats::instance().reset();
    RGBImage image = render(sceneText(GetParam(), output), output);
    ASSERT_EQ(image.width, 64);
    ASSERT_EQ(image.height, 48);
    int zeros = 0, ones = 0;
    for (int y = 0; y < 48; ++y)
        for (int x = 0; x < 64; ++x) {
            double e = expected(x, y, 64, 48);
            if (e < 0) continue;
            ASSERT_EQ(image.at(x, y).x, e) << "pixel " << x << "," << y;
            ASSERT_EQ(image.at(x, y).y, e);
            (e == 0 ? zeros : ones)++;
        }
    // Both the wall and the sphere cover a good part of the image, and sky remains.
    EXPECT_GT(zeros, 64 * 48 / 4);
    EXPECT_GT(ones, 64 * 48 / 4);
    EXPECT_EQ(Stats::instance().raysTraced.load(), 64 * 48);
    EXPECT_TRUE(Stats::instance().acceleratorBuilt.load());
    std::remove(output.c_str());
}

INSTANTIATE_TEST_SUITE_P(Accelerators, RenderTest, ::testing::Values("embree", "objectlist"));

TEST(Render, ThreadCountDoesNotChangeTheImage) {
    std::string scene =
        "LookAt 0 0 0  0 0 1  0 1 0\nCamera \"perspective\" \"float fov\" 60\n"
        "Film \"image\" \"integer xresolution\" 40 \"integer yresolution\" 40 "
        "\"string filename\" \"OUT\"\n"
        "Sampler \"random\" \"integer pixelsamples\" 8\n"
        "WorldBegin\nAttributeBegin Translate 0.3 0.2 4 Shape \"sphere\" AttributeEnd\nWorldEnd\n";
    auto run = [&](int threads, const std::string& name) {
        setThreadCount(threads);
        std::string out = tempPath(name);
        std::string text = scene;
        text.replace(text.find("OUT"), 3, out);
        RGBImage image = render(text, out);
        std::remove(out.c_str());
        return image;
    };
    RGBImage one = run(1, "t1.exr"), two = run(2, "t2.exr");
    setThreadCount(0);
    ASSERT_EQ(one.pixels.size(), two.pixels.size());
    int fractional = 0;
    for (size_t i = 0; i < one.pixels.size(); ++i) {
        EXPECT_EQ(one.pixels[i], two.pixels[i]);
        fractional += one.pixels[i].x > 0 && one.pixels[i].x < 1;
    }
    EXPECT_GT(fractional, 10);  // antialiased silhouette pixels exist
}

TEST(Render, CropWindowWritesOnlyItsPixels) {
    std::string out = tempPath("crop.exr");
    std::string scene = sceneText("embree", out);
    scene.replace(scene.find("\"string filename\""), 0, "\"float cropwindow\" [0.25 0.75 0 0.5] ");
    RGBImage image = render(scene, out);
    EXPECT_EQ(image.width, 32);
    EXPECT_EQ(image.height, 24);
    EXPECT_EQ(image.xOffset, 16);
    EXPECT_EQ(image.yOffset, 0);
    EXPECT_EQ(image.displayWidth, 64);
    for (int y = 0; y < image.height; ++y)
        for (int x = 0; x < image.width; ++x) {
            double e = expected(x + 16, y, 64, 48);
            if (e >= 0) {
                ASSERT_EQ(image.at(x, y).x, e);
            }
        }
    std::remove(out.c_str());
}

}  // namespace
}  // namespace pbrt
