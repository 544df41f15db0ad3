// Precomputed radiance transfer rendered whole: diffuseprt and opengl_prt against closed forms,
// against each other, and against directlighting on pbrt-v2's prt-teapot.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <cstdio>

#include "core/image/image_io.h"
#include "core/pipeline/render_job.h"
#include "core/plugin/loader.h"
#include "core/scene/parser.h"

namespace pbrt {
namespace {

std::string tempPath(const std::string& name) {
    return ::testing::TempDir() + "/pbrt_prt_" + std::to_string(getpid()) + "_" + name + ".exr";
}

// Renders a description; the film writes `name`. Returns the image.
RGBImage renderDescription(SceneDescription d, const std::string& name) {
    const std::string out = tempPath(name);
    Param file;
    file.type = ParamType::String;
    file.typeName = "string";
    file.name = "filename";
    file.strings = {out};
    d.film.params.add(file);
    Diagnostics diag([](const std::string&) {});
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
    RGBImage image = readEXR(out);
    std::remove(out.c_str());
    return image;
}

SceneDescription parse(const std::string& text, const std::string& dir = ".") {
    Diagnostics diag([](const std::string&) {});
    return parseSceneString(text, "prt_render_test.pbrt", diag, dir);
}

// Pixel-centre samples (one per pixel, no jitter): both back ends see the same rays.
const char* kCentres =
    "Sampler \"stratified\" \"bool jitter\" \"false\" \"integer xsamples\" 1 "
    "\"integer ysamples\" 1\n";

std::string convexScene(const std::string& integrator) {
    return std::string("LookAt 0 0 -5  0 0 0  0 1 0\nCamera \"perspective\" \"float fov\" 30\n") +
           "Film \"image\" \"integer xresolution\" 24 \"integer yresolution\" 24\n" + kCentres +
           "SurfaceIntegrator " + integrator +
           "\nWorldBegin\nLightSource \"infinite\" \"rgb L\" [2 2 2]\n"
           "Material \"matte\" \"rgb Kd\" [0.5 0.5 0.5]\n"
           "Shape \"sphere\" \"float radius\" 1\nWorldEnd\n";
}

// An unoccluded convex object under a constant sky L: radiance a L exactly, whatever the
// order (the cosine weights sum to 1; only the constant band of the sky is nonzero).
TEST(PrtRender, ConvexObjectUnderAConstantSkyIsExact) {
    for (const char* integrator : {"\"diffuseprt\" \"integer lmax\" 1 \"integer resolution\" 8",
                                   "\"diffuseprt\" \"integer lmax\" 5 \"integer resolution\" 8"}) {
        const RGBImage image = renderDescription(parse(convexScene(integrator)), "convex");
        int sphere = 0, sky = 0;
        for (const glm::vec3& p : image.pixels) {
            if (p.r == 2.0f) {
                ++sky;
                continue;
            }
            ++sphere;
            EXPECT_NEAR(p.r, 1.0f, 1e-5f) << integrator;
            EXPECT_NEAR(p.b, 1.0f, 1e-5f) << integrator;
        }
        EXPECT_GT(sphere, 100) << integrator;
        EXPECT_GT(sky, 100) << integrator;
    }
    // Haar on a cube map: exact but for the texel-centre cosine (1.3e-3 at R 16).
    const RGBImage haar = renderDescription(
        parse(convexScene("\"diffuseprt\" \"string basis\" \"haar\" \"integer resolution\" 16 "
                          "\"integer wavelets\" 1536")),
        "convex_haar");
    for (const glm::vec3& p : haar.pixels) {
        if (p.r != 2.0f) {
            EXPECT_NEAR(p.r, 1.0f, 2e-3f);
        }
    }
}

std::string sharedTeapot() {
    return std::string(PBRT_SHARED_SCENES_DIR) + "/pbrt-v2/prt-teapot.pbrt";
}

SceneDescription teapot(int size, int spp) {
    Diagnostics diag([](const std::string&) {});
    SceneDescription d = parseSceneFiles({sharedTeapot()}, diag);
    auto integer = [](const std::string& name, int v) {
        Param p;
        p.type = ParamType::Integer;
        p.typeName = "integer";
        p.name = name;
        p.numbers = {static_cast<double>(v)};
        return p;
    };
    d.film.params.add(integer("xresolution", size));
    d.film.params.add(integer("yresolution", size));
    d.sampler.params.add(integer("pixelsamples", spp));
    return d;
}

double relativeRmse(const RGBImage& reference, const RGBImage& image) {
    double squared = 0, sum = 0;
    for (size_t i = 0; i < reference.pixels.size(); ++i)
        for (int c = 0; c < 3; ++c) {
            const double d = static_cast<double>(image.pixels[i][c]) - reference.pixels[i][c];
            squared += d * d;
            sum += reference.pixels[i][c];
        }
    const double n = 3.0 * static_cast<double>(reference.pixels.size());
    return std::sqrt(squared / n) / (sum / n);
}

// prt-teapot as pbrt-v2 wrote it (diffuseprt, lmax 10, nsamples 512) against directlighting
// with the same environment light, sampler and pixels: the error is the per-vertex transfer's.
TEST(PrtRender, TeapotAgreesWithDirectLightingAndImprovesWithOrder) {
    SceneDescription reference = teapot(48, 4);
    reference.surfaceIntegrator.name = "directlighting";
    reference.surfaceIntegrator.params = ParamSet{};
    const RGBImage ref = renderDescription(reference, "teapot_reference");
    const RGBImage asWritten = renderDescription(teapot(48, 4), "teapot_prt");
    const double errorWritten = relativeRmse(ref, asWritten);
    std::printf("prt-teapot: relative RMSE of diffuseprt lmax 10 against directlighting %.4f\n",
                errorWritten);
    EXPECT_LT(errorWritten, 0.03);
    SceneDescription low = teapot(48, 4);
    Param lmax;
    lmax.type = ParamType::Integer;
    lmax.typeName = "integer";
    lmax.name = "lmax";
    lmax.numbers = {1};
    low.surfaceIntegrator.params.add(lmax);
    const double errorLow = relativeRmse(ref, renderDescription(low, "teapot_prt_low"));
    std::printf("prt-teapot: lmax 1 %.4f\n", errorLow);
    EXPECT_GT(errorLow, 1.5 * errorWritten);
}

// The hardware renderer draws what the ray tracer traces: the same per-vertex radiance, the
// same pixels (pixel-centre samples), so the images agree but for float rounding.
TEST(PrtRender, HardwareAndSoftwareAgree) {
    SceneDescription sw = teapot(40, 1);
    sw.sampler.name = "stratified";
    sw.sampler.params = parse(std::string(kCentres) + "WorldBegin\nWorldEnd\n").sampler.params;
    SceneDescription gl = sw;
    gl.surfaceIntegrator.name = "opengl_prt";
    // One GL texel a pixel, its centre the pixel's: the same points as the ray tracer's.
    Param one;
    one.type = ParamType::Integer;
    one.typeName = "integer";
    one.name = "supersample";
    one.numbers = {1};
    gl.surfaceIntegrator.params.add(one);
    const RGBImage software = renderDescription(sw, "teapot_sw");
    // Headless GL is part of the project's machines: no context here is a failure, not a skip.
    const RGBImage hardware = renderDescription(gl, "teapot_gl");
    ASSERT_EQ(software.pixels.size(), hardware.pixels.size());
    double largest = 0;
    size_t differing = 0;
    for (size_t i = 0; i < software.pixels.size(); ++i) {
        const glm::vec3 d = glm::abs(software.pixels[i] - hardware.pixels[i]);
        const double m = std::max(d.r, std::max(d.g, d.b));
        largest = std::max(largest, m);
        differing += m > 1e-4;
    }
    std::printf("prt-teapot 40x40: GL against ray traced: max |d| %.3g, %zu pixels over 1e-4\n",
                largest, differing);
    // A pixel whose centre lies on a silhouette edge may see either surface.
    EXPECT_LE(differing, software.pixels.size() / 200);
}

}  // namespace
}  // namespace pbrt
