// Tests of the GL mesh image renderer (src/plugins/gl/gl_mesh_image.h), the rasterizer of the
// opengl_prt integrator: every pixel of a GL image of per-vertex colours is compared with a
// software reference made in this file from the perspective camera plugin's own rays
// (pbrt_camera_perspective.so, loaded as pbrt loads it): for each pixel centre, the nearest hit
// among all triangles in double precision and the colour interpolated at its barycentric
// coordinates. The scene has triangles at different depths, one occluding others, a triangle
// crossing the frustum's sides and one with a vertex behind the eye; the views are non-square
// (landscape and portrait), with non-default fovs, a frame aspect ratio, an off-centre screen
// window and cameras turned by LookAt, so an axis flip, a transposition or an aspect error
// fails (checked directly: the mirrored images do fail the comparison). Runs on EGL and OSMesa;
// skipped, saying why, where a back end cannot start (a failure under PBRT_REQUIRE_ALL).
#include "gl/gl_mesh_image.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>

#include "core/plugin/plugin_registry.h"
#include "gl/gl_context.h"
#include "support/prerequisites.h"

namespace pbrt {
namespace {

Param floatParam(const std::string& name, std::vector<double> values) {
    Param p;
    p.type = ParamType::Float;
    p.typeName = "float";
    p.name = name;
    p.numbers = std::move(values);
    return p;
}

// The scene's geometry and one colour per vertex.
struct ColouredScene {
    Geometry geometry;
    std::vector<std::vector<glm::vec3>> colours;
};

void addMesh(ColouredScene& scene, std::vector<glm::vec3> positions, std::vector<uint32_t> indices,
             std::vector<glm::vec3> colours) {
    TriangleMesh mesh;
    mesh.origin.type = "trianglemesh";
    mesh.positions = std::move(positions);
    mesh.indices = std::move(indices);
    mesh.sourceVertexCount = mesh.positions.size();
    scene.geometry.meshes.push_back(std::move(mesh));
    scene.colours.push_back(std::move(colours));
}

// World space, around the origin; the cameras look at it from -z.
ColouredScene testScene() {
    ColouredScene s;
    // 0: the background, far and large: it crosses the sides of every view.
    addMesh(s, {{-9, -6, 3}, {7, -5, 3.5f}, {-2, 9, 2.5f}}, {0, 1, 2},
            {{0.9f, 0.1f, 0.2f}, {0.1f, 0.8f, 0.3f}, {0.2f, 0.3f, 0.95f}});
    // 1: a tilted quad in the middle, in front of the background.
    addMesh(s, {{-1.5f, -1, 0.2f}, {1.5f, -1.2f, -0.3f}, {1.4f, 1.3f, 0.1f}, {-1.2f, 1.1f, 0.5f}},
            {0, 1, 2, 0, 2, 3}, {{1, 1, 0}, {0, 1, 1}, {1, 0, 1}, {0.5f, 0.25f, 0.125f}});
    // 2: a small triangle in front of the quad, occluding part of it.
    addMesh(s, {{0.3f, 0.2f, -2}, {1.9f, 0.5f, -1.8f}, {0.9f, 1.7f, -2.2f}}, {0, 1, 2},
            {{0.05f, 0.6f, 0.6f}, {0.7f, 0.7f, 0.1f}, {0.3f, 0.05f, 0.5f}});
    // 3: a long triangle reaching from the lower left to behind the eye (z = -12).
    addMesh(s, {{-3, -2.6f, -0.5f}, {-1.4f, -3, 0.5f}, {-4, -5, -12}}, {0, 1, 2},
            {{0.4f, 0.9f, 0.4f}, {0.8f, 0.4f, 0.1f}, {0.1f, 0.2f, 0.3f}});
    return s;
}

// The perspective camera plugin, created from a Camera directive's parameters as pbrt does.
class PerspectivePlugin {
  public:
    PerspectivePlugin() : registry_({PBRT_BUILTIN_PLUGIN_DIR}) {
        module_ = &registry_.load(PluginCategory::Camera, "perspective");
    }
    std::unique_ptr<Camera> create(const ParamSet& params, const ImageGeometry& film,
                                   const Mat4& cameraToWorld) {
        PluginParams pluginParams(params, *module_->info, SourceLocation{});
        CreateContext context{diagnostics_, description_, film, cameraToWorld};
        std::unique_ptr<Plugin> plugin = module_->manifest->create(pluginParams, context);
        Camera* camera = dynamic_cast<Camera*>(plugin.get());
        if (!camera) return nullptr;
        plugin.release();
        return std::unique_ptr<Camera>(camera);
    }

  private:
    PluginRegistry registry_;
    const LoadedModule* module_ = nullptr;
    Diagnostics diagnostics_;
    SceneDescription description_;
};

// One ray per pixel centre from the plugin, raster order (pixel (x, y) at y * width + x).
std::vector<Ray> pixelCentreRays(const Camera& camera, const Mat4& cameraToWorld, int width,
                                 int height) {
    SampleBlock block;
    block.x0 = block.y0 = 0;
    block.x1 = width;
    block.y1 = height;
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x) {
            CameraSample s;
            s.imageX = static_cast<float>(x + 0.5);
            s.imageY = static_cast<float>(y + 0.5);
            block.samples.push_back(s);
        }
    FrameContext frame;
    frame.cameraToWorld = cameraToWorld;
    RayBlock rays;
    camera.generateRays(frame, block, rays);
    return rays.rays;
}

struct ReferencePixel {
    int triangle = -1;  // global triangle index of the nearest hit, -1 for none
    glm::dvec3 colour{0.0};
};

// Nearest hit over every triangle (Moller-Trumbore in double), colour interpolated
// barycentrically.
ReferencePixel trace(const ColouredScene& scene, const Ray& ray) {
    const glm::dvec3 o(ray.origin), d(ray.direction);
    ReferencePixel out;
    double nearest = std::numeric_limits<double>::infinity();
    int global = 0;
    for (size_t m = 0; m < scene.geometry.meshes.size(); ++m) {
        const TriangleMesh& mesh = scene.geometry.meshes[m];
        for (size_t t = 0; t < mesh.triangleCount(); ++t, ++global) {
            const uint32_t i0 = mesh.indices[3 * t], i1 = mesh.indices[3 * t + 1],
                           i2 = mesh.indices[3 * t + 2];
            const glm::dvec3 p0(mesh.positions[i0]), p1(mesh.positions[i1]), p2(mesh.positions[i2]);
            const glm::dvec3 e1 = p1 - p0, e2 = p2 - p0, pv = glm::cross(d, e2);
            const double det = glm::dot(e1, pv);
            if (det == 0) continue;
            const glm::dvec3 tv = o - p0;
            const double b1 = glm::dot(tv, pv) / det;
            if (b1 < 0 || b1 > 1) continue;
            const glm::dvec3 qv = glm::cross(tv, e1);
            const double b2 = glm::dot(d, qv) / det;
            if (b2 < 0 || b1 + b2 > 1) continue;
            const double tHit = glm::dot(e2, qv) / det;
            if (!(tHit > 0) || tHit >= nearest) continue;
            nearest = tHit;
            out.triangle = global;
            const std::vector<glm::vec3>& c = scene.colours[m];
            out.colour =
                (1 - b1 - b2) * glm::dvec3(c[i0]) + b1 * glm::dvec3(c[i1]) + b2 * glm::dvec3(c[i2]);
        }
    }
    return out;
}

struct Comparison {
    int interior = 0;          // pixels whose 3x3 neighbourhood sees one triangle (or none)
    int alphaWrong = 0;        // interior pixels whose coverage differs
    int colourWrong = 0;       // interior covered pixels off by more than the tolerance
    int edgeAlphaDiffers = 0;  // pixels near an edge whose coverage differs (allowed)
    double maxDifference = 0;  // over interior covered pixels, per channel
    std::vector<int> interiorPerTriangle;
    std::string firstProblem;
};

constexpr double kColourTolerance = 1e-4;

Comparison compare(const std::vector<glm::vec4>& image, const std::vector<ReferencePixel>& ref,
                   int width, int height, int triangles) {
    Comparison c;
    c.interiorPerTriangle.assign(static_cast<size_t>(triangles), 0);
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x) {
            const ReferencePixel& r = ref[static_cast<size_t>(y) * width + x];
            const glm::vec4& g = image[static_cast<size_t>(y) * width + x];
            bool interior = true;
            for (int dy = -1; dy <= 1; ++dy)
                for (int dx = -1; dx <= 1; ++dx) {
                    const int nx = std::clamp(x + dx, 0, width - 1),
                              ny = std::clamp(y + dy, 0, height - 1);
                    interior &= ref[static_cast<size_t>(ny) * width + nx].triangle == r.triangle;
                }
            const bool covered = r.triangle >= 0;
            const bool glCovered = g.a == 1.0f;
            if (!(g.a == 0.0f || g.a == 1.0f) && c.firstProblem.empty())
                c.firstProblem = "pixel (" + std::to_string(x) + ", " + std::to_string(y) +
                                 ") alpha " + std::to_string(g.a);
            if (!interior) {
                c.edgeAlphaDiffers += covered != glCovered;
                continue;
            }
            ++c.interior;
            if (covered != glCovered) {
                ++c.alphaWrong;
                if (c.firstProblem.empty())
                    c.firstProblem = "pixel (" + std::to_string(x) + ", " + std::to_string(y) +
                                     ") coverage: GL " + (glCovered ? "1" : "0") + ", rays " +
                                     (covered ? "1" : "0");
                continue;
            }
            if (!covered) {
                if ((g.r != 0 || g.g != 0 || g.b != 0) && c.firstProblem.empty())
                    c.firstProblem = "uncovered pixel (" + std::to_string(x) + ", " +
                                     std::to_string(y) + ") is not black";
                continue;
            }
            ++c.interiorPerTriangle[static_cast<size_t>(r.triangle)];
            double diff = 0;
            for (int k = 0; k < 3; ++k) diff = std::max(diff, std::abs(double(g[k]) - r.colour[k]));
            c.maxDifference = std::max(c.maxDifference, diff);
            if (diff > kColourTolerance) {
                ++c.colourWrong;
                if (c.firstProblem.empty()) {
                    char text[200];
                    std::snprintf(text, sizeof(text),
                                  "pixel (%d, %d) triangle %d: GL (%.6f %.6f %.6f), rays (%.6f "
                                  "%.6f %.6f)",
                                  x, y, r.triangle, g.r, g.g, g.b, r.colour.x, r.colour.y,
                                  r.colour.z);
                    c.firstProblem = text;
                }
            }
        }
    return c;
}

// The image mirrored left-right or upside down.
std::vector<glm::vec4> mirrored(const std::vector<glm::vec4>& image, int width, int height,
                                bool flipX) {
    std::vector<glm::vec4> out(image.size());
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x)
            out[static_cast<size_t>(y) * width + x] =
                flipX ? image[static_cast<size_t>(y) * width + (width - 1 - x)]
                      : image[static_cast<size_t>(height - 1 - y) * width + x];
    return out;
}

struct ViewCase {
    const char* name;
    int width, height;
    std::vector<Param> params;  // the Camera directive's
    glm::dvec3 eye, look, up;
    bool reversedDepth = true;
    bool seesEveryTriangle = true;  // false where the window leaves a triangle out
};

std::vector<ViewCase> viewCases() {
    return {
        {"Landscape64x48Fov50LookAt",
         64,
         48,
         {floatParam("fov", {50})},
         {1, 1.5, -6},
         {0.1, 0.05, 0},
         {0.15, 1, 0.1}},
        {"Square40DefaultFov", 40, 40, {}, {-0.5, 0.4, -4}, {0, 0, 0}, {0, 1, 0}},
        {"Portrait48x64Fov65Rolled",
         48,
         64,
         {floatParam("fov", {65})},
         {0.8, -0.7, -5},
         {0, 0.2, 0},
         {0.5, 1, 0}},
        {"FrameAspect2Fov60",
         60,
         40,
         {floatParam("fov", {60}), floatParam("frameaspectratio", {2.0})},
         {0.5, 1, -6},
         {0, 0, 0},
         {0, 1, 0}},
        {"OffCentreScreenWindow",
         56,
         44,
         {floatParam("fov", {55}), floatParam("screenwindow", {-1.2, 0.9, -0.6, 1.0})},
         {1, 1.5, -6},
         {0.1, 0.05, 0},
         {0.15, 1, 0.1},
         true,
         false},  // the long triangle lies below the window
        {"StandardDepth64x48",
         64,
         48,
         {floatParam("fov", {50})},
         {1, 1.5, -6},
         {0.1, 0.05, 0},
         {0.15, 1, 0.1},
         false},
    };
}

class GlMeshImageTest : public ::testing::TestWithParam<GlBackend> {
  protected:
    void SetUp() override {
        std::string report;
        context_ = GlContext::create(GetParam(), &report);
        if (!context_)
            PBRT_SKIP_OR_FAIL("no " << glBackendName(GetParam())
                                    << " GL context could be made here, so the GL mesh image is "
                                       "not tested on it:\n"
                                    << report);
    }
    void TearDown() override { context_.reset(); }
    std::unique_ptr<GlContext> context_;
};

TEST_P(GlMeshImageTest, MatchesThePerspectiveCamerasRaysAtEveryPixel) {
    const ColouredScene scene = testScene();
    const int triangles = static_cast<int>(scene.geometry.triangleCount());
    PerspectivePlugin plugin;
    double maxDifference = 0;
    for (const ViewCase& v : viewCases()) {
        SCOPED_TRACE(v.name);
        ParamSet params;
        for (const Param& p : v.params) params.add(p);
        Mat4 worldToCamera, cameraToWorld;
        ASSERT_TRUE(lookAtMatrix(v.eye, v.look, v.up, &worldToCamera, &cameraToWorld));
        ImageGeometry film;
        film.xResolution = v.width;
        film.yResolution = v.height;
        film.x1 = v.width;
        film.y1 = v.height;

        std::unique_ptr<Camera> camera = plugin.create(params, film, cameraToWorld);
        ASSERT_TRUE(camera);
        const std::vector<Ray> rays = pixelCentreRays(*camera, cameraToWorld, v.width, v.height);
        ASSERT_EQ(rays.size(), static_cast<size_t>(v.width) * v.height);

        // The view helper agrees with the plugin's rays.
        const PerspectiveView view = perspectiveViewFromParams(params, film, cameraToWorld);
        EXPECT_EQ(view.width, v.width);
        EXPECT_EQ(view.height, v.height);
        double directionError = 0;
        for (int y = 0; y < v.height; ++y)
            for (int x = 0; x < v.width; ++x) {
                const glm::dvec3 d = glm::normalize(
                    transformVector(cameraToWorld, view.cameraDirection(x + 0.5, y + 0.5)));
                const Ray& ray = rays[static_cast<size_t>(y) * v.width + x];
                directionError =
                    std::max(directionError, glm::length(d - glm::dvec3(ray.direction)));
            }
        EXPECT_LT(directionError, 1e-6);

        std::vector<ReferencePixel> reference;
        reference.reserve(rays.size());
        for (const Ray& ray : rays) reference.push_back(trace(scene, ray));

        GlMeshImageRenderer::Options options;
        options.reversedDepth = v.reversedDepth;
        GlMeshImageRenderer renderer(*context_, options);
        renderer.upload(scene.geometry);
        EXPECT_EQ(renderer.triangleCount(), static_cast<size_t>(triangles));
        const std::vector<glm::vec4> image = renderer.render(scene.colours, view);
        ASSERT_EQ(image.size(), rays.size());
        EXPECT_EQ(renderer.lastReversedDepth(), v.reversedDepth && context_->atLeast(4, 5));
        EXPECT_GT(renderer.lastFar(), 0);
        EXPECT_GT(renderer.lastNear(), 0);
        EXPECT_LT(renderer.lastNear(), renderer.lastFar());

        const Comparison c = compare(image, reference, v.width, v.height, triangles);
        EXPECT_EQ(c.alphaWrong, 0) << c.firstProblem;
        EXPECT_EQ(c.colourWrong, 0) << c.firstProblem;
        EXPECT_TRUE(c.firstProblem.empty()) << c.firstProblem;
        EXPECT_LE(c.maxDifference, kColourTolerance);
        // Most pixels are compared, and every triangle is seen in its interior.
        EXPECT_GT(c.interior, v.width * v.height / 2);
        int seen = 0;
        for (int t = 0; t < triangles; ++t)
            seen += c.interiorPerTriangle[static_cast<size_t>(t)] >= 8;
        EXPECT_GE(seen, 4);
        for (int t = 0; t < triangles && v.seesEveryTriangle; ++t)
            EXPECT_GE(c.interiorPerTriangle[static_cast<size_t>(t)], 8) << "triangle " << t;
        // Coverage may differ only along edges, and not along many of them.
        EXPECT_LT(c.edgeAlphaDiffers, (v.width + v.height) / 2);
        maxDifference = std::max(maxDifference, c.maxDifference);
        std::cout << "[ " << glBackendName(GetParam()) << " ] " << v.name << " " << v.width << "x"
                  << v.height << ": " << c.interior << " interior pixels, max |GL - rays| "
                  << c.maxDifference << ", coverage differs at " << c.edgeAlphaDiffers
                  << " edge pixels; near " << renderer.lastNear() << ", far " << renderer.lastFar()
                  << (renderer.lastReversedDepth() ? " (reversed)" : "") << "\n";

        // The comparison sees an axis flip: the mirrored images fail it.
        for (bool flipX : {true, false}) {
            const Comparison flipped = compare(mirrored(image, v.width, v.height, flipX), reference,
                                               v.width, v.height, triangles);
            EXPECT_GT(flipped.alphaWrong + flipped.colourWrong, c.interior / 10)
                << (flipX ? "mirrored left-right" : "upside down");
        }
    }
    RecordProperty("max_difference", std::to_string(maxDifference));
}

TEST_P(GlMeshImageTest, OcclusionIsByDepthNotByOrder) {
    // Two overlapping squares facing the camera, the far one drawn last: the near one wins
    // either way round, and the far one shows where the near one does not cover.
    for (bool nearFirst : {true, false}) {
        SCOPED_TRACE(nearFirst ? "near mesh first" : "far mesh first");
        ColouredScene s;
        auto square = [&](float z, float x0, float x1, const glm::vec3& colour) {
            addMesh(s, {{x0, -1, z}, {x1, -1, z}, {x1, 1, z}, {x0, 1, z}}, {0, 1, 2, 0, 2, 3},
                    {colour, colour, colour, colour});
        };
        const glm::vec3 nearColour(0.25f, 0.5f, 0.75f), farColour(0.9f, 0.2f, 0.1f);
        if (nearFirst) {
            square(2, -1.5f, 0.5f, nearColour);
            square(4, -0.5f, 3.5f, farColour);
        } else {
            square(4, -0.5f, 3.5f, farColour);
            square(2, -1.5f, 0.5f, nearColour);
        }
        PerspectiveView view;  // identity camera at the origin looking down +z, fov 90
        view.width = 32;
        view.height = 32;
        GlMeshImageRenderer renderer(*context_);
        renderer.upload(s.geometry);
        const std::vector<glm::vec4> image = renderer.render(s.colours, view);
        // Raster x grows with camera x: on row 16, column 6 (camera x/z = -0.59) sees only the
        // near square, column 18 (0.16) both (the near one wins), column 26 (0.69) only the far
        // one.
        auto expectColour = [&](int x, const glm::vec3& want) {
            const glm::vec4 got = image[16 * 32 + x];
            EXPECT_NEAR(got.r, want.r, 1e-6) << "column " << x;
            EXPECT_NEAR(got.g, want.g, 1e-6) << "column " << x;
            EXPECT_NEAR(got.b, want.b, 1e-6) << "column " << x;
            EXPECT_EQ(got.a, 1.0f) << "column " << x;
        };
        expectColour(6, nearColour);
        expectColour(18, nearColour);
        expectColour(26, farColour);
        EXPECT_EQ(image[0], glm::vec4(0.0f));  // top-left corner: nothing
    }
}

TEST_P(GlMeshImageTest, RowZeroIsTheTopOfTheImage) {
    // A triangle above the view axis (camera +y) covers only the top rows.
    ColouredScene s;
    const glm::vec3 colour(0.5f, 0.25f, 1.0f);
    addMesh(s, {{-5, 0.5f, 3}, {5, 0.5f, 3}, {0, 10, 3}}, {0, 1, 2}, {colour, colour, colour});
    PerspectiveView view;
    view.width = 20;
    view.height = 10;  // landscape: the window is [-2, 2] x [-1, 1]
    GlMeshImageRenderer renderer(*context_);
    renderer.upload(s.geometry);
    const std::vector<glm::vec4> image = renderer.render(s.colours, view);
    EXPECT_EQ(image[0 * 20 + 10].a, 1.0f);  // top row, centre
    EXPECT_EQ(image[9 * 20 + 10].a, 0.0f);  // bottom row
}

TEST_P(GlMeshImageTest, RejectsMismatchedColoursAndEmptyFilms) {
    const ColouredScene scene = testScene();
    GlMeshImageRenderer renderer(*context_);
    renderer.upload(scene.geometry);
    PerspectiveView view;
    view.width = 8;
    view.height = 8;
    std::vector<std::vector<glm::vec3>> colours = scene.colours;
    colours.pop_back();
    EXPECT_THROW(renderer.render(colours, view), GlError);
    colours = scene.colours;
    colours[1].pop_back();
    EXPECT_THROW(renderer.render(colours, view), GlError);
    view.width = 0;
    EXPECT_THROW(renderer.render(scene.colours, view), GlError);
    // An empty scene renders nothing.
    renderer.upload(Geometry{});
    view.width = 8;
    const std::vector<glm::vec4> image = renderer.render({}, view);
    for (const glm::vec4& p : image) EXPECT_EQ(p, glm::vec4(0.0f));
}

INSTANTIATE_TEST_SUITE_P(Backends, GlMeshImageTest,
                         ::testing::Values(GlBackend::Egl, GlBackend::OSMesa),
                         [](const ::testing::TestParamInfo<GlBackend>& info) {
                             return std::string(info.param == GlBackend::Egl ? "Egl" : "OSMesa");
                         });

// ---------------------------------------------------------------------------------------------
// The view helper alone (no GL).

TEST(PerspectiveViewFromParams, FollowsTheCamerasScreenWindowAndFovRules) {
    ImageGeometry film;
    film.xResolution = 64;
    film.yResolution = 48;
    ParamSet none;
    PerspectiveView v = perspectiveViewFromParams(none, film, Mat4(1.0));
    EXPECT_EQ(v.fovDegrees, 90);
    EXPECT_DOUBLE_EQ(v.screenWindow[0], -64.0 / 48);
    EXPECT_DOUBLE_EQ(v.screenWindow[1], 64.0 / 48);
    EXPECT_EQ(v.screenWindow[2], -1);
    EXPECT_EQ(v.screenWindow[3], 1);

    ParamSet half;
    half.add(floatParam("halffov", {20}));
    EXPECT_EQ(perspectiveViewFromParams(half, film, Mat4(1.0)).fovDegrees, 40);

    film.xResolution = 30;
    film.yResolution = 60;  // portrait: [-1, 1] across, [-2, 2] up
    v = perspectiveViewFromParams(none, film, Mat4(1.0));
    EXPECT_EQ(v.screenWindow[0], -1);
    EXPECT_EQ(v.screenWindow[1], 1);
    EXPECT_EQ(v.screenWindow[2], -2);
    EXPECT_EQ(v.screenWindow[3], 2);

    ParamSet bad;
    bad.add(floatParam("fov", {180}));
    EXPECT_THROW(perspectiveViewFromParams(bad, film, Mat4(1.0)), SceneError);
    ParamSet badWindow;
    badWindow.add(floatParam("screenwindow", {0, 0, -1, 1}));
    EXPECT_THROW(perspectiveViewFromParams(badWindow, film, Mat4(1.0)), SceneError);

    CameraSpec spec;
    spec.params.add(floatParam("fov", {30}));
    spec.cameraToWorld = translateMatrix({1, 2, 3});
    v = perspectiveViewFromCamera(spec, film);
    EXPECT_EQ(v.fovDegrees, 30);
    EXPECT_EQ(v.cameraToWorld, spec.cameraToWorld);
}

}  // namespace
}  // namespace pbrt
