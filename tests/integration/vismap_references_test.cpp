// Visibility maps rendered in-process through the real plugins (hemicube and hemisphere cameras,
// hemicube sampler, visibility integrator, vismap films, both accelerators), checked against
// exact closures, closed-form references with a boundary-texel error bound computed here from
// the geometry, an independent per-texel ray/triangle test, invariances, the run statistics and
// frame ranges.
//
// The boundary-texel bound. A texel of the map holds the value of the ray through its centre; the
// closed form is the exact integral of the visible directions. Writing w_t for a texel's weight
// (its exact cosine weight, or its solid angle) and f_t for the weighted fraction of the texel
// that is visible, the map's fraction minus the closed form is sum_t w_t (v_t - f_t). Where the
// whole texel lies on one side of the occluder's boundary, f_t is 0 or 1 and the centre ray
// agrees (checked texel by texel below), so
//     |map - closed form| <= sum of w_t over the texels the boundary passes through.
// Which texels those are is decided from the geometry, conservatively: the texel (a convex cone
// of directions, spanned by its four corner directions) is wholly inside a convex region of
// directions when its four corners are, and wholly outside when all four corners lie outside one
// of the half-spaces bounding it (or, for a cap, when the texel's angular distance from the axis
// exceeds the cap's radius). Corners within kMargin (radians) of a boundary count as on it, which
// covers the float rounding of rays and vertices and the finite extent of the "infinite" walls.
#include <gtest/gtest.h>

#include "direction_regions.h"

#include <unistd.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <glm/geometric.hpp>

#include "core/hemicube/hemicube.h"
#include "core/pipeline/render_job.h"
#include "core/plugin/loader.h"
#include "core/runtime/parallel.h"
#include "core/runtime/stats.h"
#include "core/scene/parser.h"
#include "core/vismap/vismap.h"
#include "core/vismap/vismap_stats.h"
#include "support/references.h"

namespace pbrt {
namespace {

namespace fs = std::filesystem;
using reference::UnoccludedFraction;

constexpr double kPi = 3.14159265358979323846;
// Angular margin (radians) within which a texel corner counts as on an occluder's boundary.
constexpr double kMargin = 1e-6;
// Slack for the summation of the weights (all sums are of at most 6 * 128^2 doubles).
constexpr double kSumSlack = 1e-9;

// ---------------------------------------------------------------------------------------------
// Rendering helpers.

std::string num(double v) {
    char buffer[40];
    std::snprintf(buffer, sizeof buffer, "%.17g", v);
    return buffer;
}

// Short, for names.
std::string shortNum(double v) {
    char buffer[40];
    std::snprintf(buffer, sizeof buffer, "%.4g", v);
    return buffer;
}

std::string vec(const Vec3& v) {
    return num(v.x) + " " + num(v.y) + " " + num(v.z);
}

// A fresh, empty directory under the test temporary directory.
std::string freshDirectory(std::string name) {
    static int counter = 0;
    for (char& c : name)
        if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
    fs::path dir = fs::path(::testing::TempDir()) / ("pbrt_vismapref_" + std::to_string(getpid()) +
                                                     "_" + name + "_" + std::to_string(counter++));
    fs::remove_all(dir);
    fs::create_directories(dir);
    return dir.string();
}

struct Rendered {
    std::vector<std::string> files;  // job.filesWritten, in frame order
    std::vector<std::string> warnings;
    std::vector<std::pair<int64_t, std::string>> failedFrames;
};

// Renders scene text in-process. Every "@OUT@" in the text becomes <dir>/map.vismap. Includes
// resolve against the source tree's scenes/ directory.
Rendered renderScene(std::string text, const std::string& dir, RenderOptions options = {}) {
    const std::string out = dir + "/map.vismap";
    for (size_t at = text.find("@OUT@"); at != std::string::npos; at = text.find("@OUT@", at))
        text.replace(at, 5, out);
    Diagnostics diag([](const std::string&) {});
    SceneDescription description = parseSceneString(text, "vismap_references_test.pbrt", diag,
                                                    std::string(PBRT_SOURCE_DIR) + "/scenes");
    PluginRegistry registry;
    LoadedScene loaded = loadScene(description, registry, diag);
    RenderJob job{*loaded.scene,
                  *loaded.sampler,
                  *loaded.camera,
                  *loaded.integrator,
                  *loaded.film,
                  loaded.cameraToWorld,
                  options,
                  diag,
                  {}};
    job.options.quiet = true;
    loaded.renderer->render(job);
    EXPECT_TRUE(job.failedFrames.empty()) << job.failedFrames.size() << " frames failed";
    return {job.filesWritten, diag.warnings(), job.failedFrames};
}

std::vector<Vismap> readMaps(const std::vector<std::string>& files) {
    std::vector<Vismap> maps;
    for (const std::string& f : files) maps.push_back(readVismapFile(f));
    return maps;
}

std::string fileBytes(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

// A hemicube scene: `preamble` (LookAt and/or Renderer directives) comes first, so that a LookAt
// sets the camera; `world` goes between WorldBegin and WorldEnd.
// `accelerator` "gl" means the OpenGL integrator (local or global to match the camera) instead
// of ray tracing, so the same references check the hardware path.
std::string hemicubeScene(const std::string& accelerator, const std::string& camera, int resolution,
                          const std::string& preamble, const std::string& world) {
    const std::string r = std::to_string(resolution);
    const bool gl = accelerator == "gl";
    const std::string integrator =
        !gl ? "visibility"
            : (camera == "hemicube_camera_global" ? "opengl_hemicube_visibility_global"
                                                  : "opengl_hemicube_visibility");
    return preamble + "Camera \"" + camera +
           "\"\n"
           "Film \"hemicube_vismap\" \"string filename\" \"@OUT@\" \"integer xresolution\" " +
           r + " \"integer yresolution\" " + r +
           "\n"
           "Sampler \"hemicube_sampler\"\n"
           "SurfaceIntegrator \"" +
           integrator +
           "\"\n"
           "Accelerator \"" +
           (gl ? std::string("objectlist") : accelerator) + "\"\nWorldBegin\n" + world +
           "WorldEnd\n";
}

std::string lookAt(const Vec3& eye, const Vec3& view, const Vec3& up) {
    return "LookAt " + vec(eye) + "  " + vec(eye + view) + "  " + vec(up) + "\n";
}

std::string triangleShape(const std::vector<Vec3>& points, const std::vector<int>& indices) {
    std::string s = "Shape \"trianglemesh\" \"integer indices\" [";
    for (int i : indices) s += " " + std::to_string(i);
    s += " ] \"point P\" [";
    for (const Vec3& p : points) s += " " + vec(p);
    return s + " ]\n";
}

// A quad a, b, c, d as two triangles.
std::string quadShape(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
    return triangleShape({a, b, c, d}, {0, 1, 2, 0, 2, 3});
}

std::string sequenceRenderer(const std::vector<Vec3>& positions, const std::vector<Vec3>& views,
                             const std::vector<Vec3>& ups) {
    auto list = [](const std::vector<Vec3>& vs) {
        std::string s = "[";
        for (const Vec3& v : vs) s += " " + vec(v);
        return s + " ]";
    };
    return "Renderer \"sequence_renderer\" \"point3 positions\" " + list(positions) +
           " \"vector3 views\" " + list(views) + " \"vector3 ups\" " + list(ups) + "\n";
}

std::string joined(const std::vector<std::string>& lines) {
    std::string s;
    for (const std::string& l : lines) s += l + "\n";
    return s;
}

using testing::angleBetween;
using testing::Cover;
using testing::Occluder;
using testing::texelCorners;

using testing::evaluate;
using testing::Evaluation;
using testing::expectWithinBound;

// Every texel a local map computes (above the horizon), or every texel of a global map, equals
// `value`; below-horizon texels of a local map are 0.
void expectAllTexels(const Vismap& map, int value, const std::string& what) {
    const int R = static_cast<int>(map.header.width);
    const bool local = map.header.frameType == VismapFrameType::Local;
    int64_t wrong = 0;
    for (int f = 0; f < static_cast<int>(map.faces.size()); ++f)
        for (int j = 0; j < R; ++j)
            for (int i = 0; i < R; ++i) {
                const CubeFace face = *cubeFaceFromIndex(f);
                const int want = (!local || aboveHorizon(face, i, j, R)) ? value : 0;
                wrong += map.at(f, i, j) != want;
            }
    EXPECT_EQ(wrong, 0) << what << ": " << wrong << " texels differ from " << value;
}

// The accelerator is the parameter: "embree" or "objectlist".
class VismapAccelerated : public ::testing::TestWithParam<const char*> {
  protected:
    std::string accel() const { return GetParam(); }
};
class VismapClosures : public VismapAccelerated {};
class VismapReferences : public VismapAccelerated {};
class VismapAsymmetric : public VismapAccelerated {};
class VismapInvariance : public VismapAccelerated {};
class VismapHemisphere : public VismapAccelerated {};

// The frame a camera at `position` looking along `view` with `up` renders in: its own axes
// (local), or the world axes at its position (global).
HemicubeFrame frameFor(const Vec3& position, const Vec3& view, const Vec3& up, bool local = true) {
    std::optional<HemicubeFrame> frame =
        local ? HemicubeFrame::fromView(position, view, up) : HemicubeFrame::global(position);
    EXPECT_TRUE(frame.has_value());
    return frame.value_or(HemicubeFrame{});
}

// One printed line per case and resolution: the numbers of the accuracy table.
void report(const std::string& accelerator, const std::string& name, int R, const Evaluation& e) {
    std::printf(
        "[ vismap   ] %-10s %-26s R=%-4d cos err %.3e <= %.3e   solid err %.3e <= %.3e   "
        "boundary texels %lld\n",
        accelerator.c_str(), name.c_str(), R, e.cosineError(), e.cosineBound, e.solidError(),
        e.solidBound, static_cast<long long>(e.mixed));
}

// The camera is at `position` looking along `view` (the normal) with `up`; a local frame uses
// "hemicube_camera", a global one "hemicube_camera_global".
struct Placement {
    Vec3 position, view, up;
    bool local = true;
};

// Renders one reference case at each resolution and checks it: every texel not on the boundary
// equals the occluder's classification (0 texels may differ); |map - closed form| <=
// boundary-texel bound + kSumSlack for both weights; the bound shrinks with R (bound(2R) <
// 0.75 bound(R): it is O(1/R) for a boundary curve of fixed length).

void checkReference(const std::string& accelerator, const std::string& name,
                    const Placement& placement, const std::string& world, const Occluder& occluder,
                    const UnoccludedFraction& expected, const std::vector<int>& resolutions) {
    SCOPED_TRACE(name);
    const HemicubeFrame frame =
        frameFor(placement.position, placement.view, placement.up, placement.local);
    const char* camera = placement.local ? "hemicube_camera" : "hemicube_camera_global";
    double previousCosine = 0, previousSolid = 0;
    for (int R : resolutions) {
        SCOPED_TRACE("R = " + std::to_string(R));
        std::string dir = freshDirectory(name);
        Rendered r = renderScene(
            hemicubeScene(accelerator, camera, R,
                          lookAt(placement.position, placement.view, placement.up), world),
            dir);
        EXPECT_TRUE(r.warnings.empty()) << joined(r.warnings);
        ASSERT_EQ(r.files.size(), 1u);
        Vismap map = readVismapFile(r.files[0]);
        ASSERT_EQ(map.header.frameType,
                  frame.local ? VismapFrameType::Local : VismapFrameType::Global);
        Evaluation e = evaluate(map, frame, occluder, expected);
        report(accelerator, name, R, e);
        // Ray tracing and rasterization alike decide every texel off the boundary exactly.
        expectWithinBound(accelerator, e);
        if (previousCosine > 0) {
            EXPECT_LT(e.cosineBound, 0.75 * previousCosine);
            EXPECT_LT(e.solidBound, 0.75 * previousSolid);
        }
        previousCosine = e.cosineBound;
        previousSolid = e.solidBound;
        fs::remove_all(dir);
    }
}

// ---------------------------------------------------------------------------------------------
// 1. Exact closures.

// A vertex inside a closed mesh sees nothing: every texel is 0 (bound: exact, 0 texels may
// differ). The unit cube of scenes/geometry/box.pbrt, from its centre and from off-centre interior
// points, with axis-aligned and generic views, local and global frames. From the centre with
// axis-aligned views, the texel-centre rays on a face's diagonal (i == j or i == R-1-j) pass
// exactly through the shared edges of the cube's triangles: nothing may leak through them.
TEST_P(VismapClosures, InsideClosedMeshIsZero) {
    const std::vector<Vec3> positions = {
        {0.5, 0.5, 0.5}, {0.5, 0.5, 0.5}, {0.5, 0.5, 0.5}, {0.1, 0.8, 0.35}, {0.97, 0.02, 0.5}};
    const std::vector<Vec3> views = {
        {0, 0, 1}, {1, 0, 0}, {0.3, -0.4, 0.8}, {-1, 2, 0.5}, {0, 0, -1}};
    const std::vector<Vec3> ups = {{0, 1, 0}, {0, 0, 1}, {0, 0, 1}, {1, 0, 0}, {0, 1, 0}};
    for (const char* camera : {"hemicube_camera", "hemicube_camera_global"}) {
        SCOPED_TRACE(camera);
        std::string dir = freshDirectory("inside");
        Rendered r =
            renderScene(hemicubeScene(accel(), camera, 16, sequenceRenderer(positions, views, ups),
                                      "Include \"geometry/box.pbrt\"\n"),
                        dir);
        EXPECT_TRUE(r.warnings.empty()) << joined(r.warnings);
        ASSERT_EQ(r.files.size(), positions.size());
        for (const Vismap& map : readMaps(r.files)) {
            expectAllTexels(
                map, 0, std::string(camera) + " frame " + std::to_string(map.header.frameIndex));
            VisibleFractions v = visibleFractions(map);
            EXPECT_EQ(v.visible, 0.0);
            EXPECT_EQ(v.cosineWeighted, 0.0);
        }
        fs::remove_all(dir);
    }
}

// The irregular octahedron used below, wound inwards (clockwise seen from outside), so that
// orientation "auto" must flip its normals (its signed volume is negative).
std::string inwardOctahedron() {
    const Vec3 c(0.25, -0.5, 0.125);
    std::vector<Vec3> p = {c + Vec3(2, 0, 0),     c + Vec3(-1.5, 0, 0), c + Vec3(0, 1, 0),
                           c + Vec3(0, -0.75, 0), c + Vec3(0, 0, 0.5),  c + Vec3(0, 0, -1.25)};
    // Outward (counter-clockwise) would be e.g. (+x, +y, +z); these are the reverse.
    std::vector<int> idx = {0, 4, 2, 2, 4, 1, 1, 4, 3, 3, 4, 0, 0, 2, 5, 2, 1, 5, 1, 3, 5, 3, 0, 5};
    return triangleShape(p, idx);
}

// Every vertex of a convex mesh sees everything above its horizon (local frame, orientation
// "auto", the default normal offset): every above-horizon texel is 1 (exact). And with the
// normals pointing inwards, every vertex sits 2^-20 (times the scene's extent) inside the closed
// mesh: all 0 (exact).
TEST_P(VismapClosures, ConvexMeshVerticesSeeEverything) {
    struct Run {
        const char* name;
        std::string world;
        size_t vertices;
        const char* orientation;
        int want;
    };
    // The box's file winding is outward, the octahedron's inward: "auto" points both outwards,
    // "flip" of the box and "file" of the octahedron inwards.
    const std::string box = "Include \"geometry/box.pbrt\"\n";
    for (const Run& run : {Run{"box", box, 8, "auto", 1}, Run{"box", box, 8, "flip", 0},
                           Run{"octahedron", inwardOctahedron(), 6, "auto", 1},
                           Run{"octahedron", inwardOctahedron(), 6, "file", 0}}) {
        SCOPED_TRACE(std::string(run.name) + " " + run.orientation);
        std::string dir = freshDirectory(run.name);
        Rendered r = renderScene(hemicubeScene(accel(), "hemicube_camera", 16,
                                               "Renderer \"sequence_renderer\" \"integer "
                                               "meshshape\" 0 \"string orientation\" \"" +
                                                   std::string(run.orientation) + "\"\n",
                                               run.world),
                                 dir);
        EXPECT_TRUE(r.warnings.empty()) << joined(r.warnings);
        ASSERT_EQ(r.files.size(), run.vertices);
        for (const Vismap& map : readMaps(r.files)) {
            expectAllTexels(map, run.want, "frame " + std::to_string(map.header.frameIndex));
            VisibleFractions v = visibleFractions(map);
            EXPECT_NEAR(v.visible, run.want, 1e-12);
            EXPECT_NEAR(v.cosineWeighted, run.want, 1e-12);
        }
        fs::remove_all(dir);
    }
}

// ---------------------------------------------------------------------------------------------
// 2. Closed-form references (tests/support/references.h), each within its boundary-texel bound.

// A coaxial disk of radius r at height h (the exact quadric) blocks the cap of half-angle
// atan(r / h) about the normal. R = 16, 32, 64, 128.
TEST_P(VismapReferences, CoaxialDisk) {
    const Placement placement{{0, 0, 0}, {0, 0, 1}, {0, 1, 0}};
    struct Disk {
        double r, h;
    };
    for (Disk d : {Disk{1, 1}, Disk{0.5, 2}, Disk{3, 1}, Disk{0.2, 0.3}}) {
        std::string world =
            "Shape \"disk\" \"float height\" " + num(d.h) + " \"float radius\" " + num(d.r) + "\n";
        checkReference(accel(), "disk r/h=" + shortNum(d.r / d.h), placement, world,
                       Occluder::makeCap({0, 0, 1}, std::atan2(d.r, d.h)),
                       reference::coaxialDisk(d.r, d.h), {16, 32, 64, 128});
    }
}

// A sphere of radius r at distance d straight above blocks the cap of half-angle asin(r / d).
// The normal is a generic direction (so the cap crosses faces at no special place); local and
// global frames. R = 16, 32, 64.
TEST_P(VismapReferences, SphereAbove) {
    const Vec3 position(0.375, -0.25, 0.5), up(0, 0, 1);
    const Vec3 normal = glm::normalize(Vec3(1, 2, 2));
    struct Ball {
        double r, d;
    };
    for (bool local : {true, false}) {
        const Placement placement{position, normal, up, local};
        for (Ball b : {Ball{1, 2}, Ball{0.5, 3}, Ball{2, 2.5}}) {
            const Vec3 centre = position + b.d * normal;
            std::string world = "AttributeBegin Translate " + vec(centre) +
                                " Shape \"sphere\" \"float radius\" " + num(b.r) +
                                " AttributeEnd\n";
            checkReference(
                accel(),
                std::string(local ? "sphere" : "sphere global") + " r/d=" + shortNum(b.r / b.d),
                placement, world, Occluder::makeCap(normal, std::asin(b.r / b.d)),
                reference::sphereAbove(b.r, b.d), {16, 32, 64});
        }
    }
}

// A V-groove of opening angle b: two quads of extent L = 4096 meeting on the y axis, the vertex
// 2^-10 above the crease along the bisector (+z), normal = bisector. From any point on the
// bisector the visible directions are exactly those with dot(d, m1) > 0 and dot(d, m2) > 0, m the
// walls' inward normals (the finite extent only matters within 2^-10 / L < kMargin of the walls'
// planes). R = 16, 32, 64.
TEST_P(VismapReferences, VGroove) {
    const double eps = 1.0 / 1024, L = 4096;
    const Placement placement{{0, 0, eps}, {0, 0, 1}, {0, 1, 0}};
    for (double degrees : {45.0, 90.0, 135.0}) {
        const double b = degrees * kPi / 180, s = std::sin(b / 2), c = std::cos(b / 2);
        const Vec3 w1(s, 0, c), w2(-s, 0, c), a(0, -L, 0), e(0, L, 0);
        std::string world =
            quadShape(a, e, e + L * w1, a + L * w1) + quadShape(e, a, a + L * w2, e + L * w2);
        checkReference(accel(), "vgroove " + shortNum(degrees) + "deg", placement, world,
                       Occluder::makeRegion({{-c, 0, s}, {c, 0, s}}, /*blocked=*/false),
                       reference::vGroove(b), {16, 32, 64});
    }
}

// An inside cube corner: three quads [0, L]^2 on the coordinate planes, the vertex 2^-10 (1,1,1)
// from the corner, normal (1,1,1)/sqrt(3): the visible directions are the open octant.
TEST_P(VismapReferences, InsideCubeCorner) {
    const double eps = 1.0 / 1024, L = 4096;
    const Placement placement{{eps, eps, eps}, {1, 1, 1}, {0, 0, 1}};
    const Vec3 o(0, 0, 0), x(L, 0, 0), y(0, L, 0), z(0, 0, L);
    std::string world =
        quadShape(o, y, y + z, z) + quadShape(o, z, z + x, x) + quadShape(o, x, x + y, y);
    checkReference(accel(), "cube corner", placement, world,
                   Occluder::makeRegion({{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}, /*blocked=*/false),
                   reference::insideCubeCorner(), {16, 32, 64});
}

// The asymmetric low wall: the plane x = d from z = -h to h (below the horizon too, so rays
// grazing the horizon meet it) and y in [-L, L], L = 4096. It blocks {x > 0, z < (h/d) x} of the
// upper hemisphere. The finite extent lets through only directions with x < (d/L)|y| and
// z < (h/L)|y|, all within the two texels touching the lune's tips (0, +-1, 0) (as 2/R > d/L and
// 2/R > h/L), which the classification marks as boundary texels (their corner is on both planes).
TEST_P(VismapReferences, LowWall) {
    const Placement placement{{0, 0, 0}, {0, 0, 1}, {0, 1, 0}};
    const double L = 4096;
    struct Wall {
        double d, h;
    };
    for (Wall w : {Wall{1, 0.5}, Wall{2, 3}}) {
        std::string world =
            quadShape({w.d, -L, -w.h}, {w.d, L, -w.h}, {w.d, L, w.h}, {w.d, -L, w.h});
        checkReference(accel(), "lowWall h/d=" + shortNum(w.h / w.d), placement, world,
                       Occluder::makeRegion({{1, 0, 0}, {w.h / w.d, 0, -1}}, /*blocked=*/true),
                       reference::lowWall(w.d, w.h), {16, 32, 64});
    }
}

// ---------------------------------------------------------------------------------------------
// 3. Asymmetric occluder, texel by texel.

// Whether the ray o + t d (t > 0) hits triangle (a, b, c), and its angular distance from the
// triangle's edges where it crosses the triangle's plane (infinite when it does not cross it).
struct TriangleTest {
    bool hit = false;
    double edgeDistance = 0;
};
TriangleTest rayTriangle(const Vec3& o, const Vec3& d, const Vec3& a, const Vec3& b,
                         const Vec3& c) {
    TriangleTest r;
    const Vec3 n = glm::cross(b - a, c - a);
    const double denominator = glm::dot(n, d);
    if (denominator == 0) return {false, 1e300};
    const double t = glm::dot(n, a - o) / denominator;
    if (!(t > 0)) return {false, 1e300};
    const Vec3 q = o + t * d;
    // Inside when q is on the inner side of every edge (same orientation as n).
    const Vec3 v[3] = {a, b, c};
    bool inside = true;
    double distance = 1e300;
    for (int k = 0; k < 3; ++k) {
        const Vec3 p0 = v[k], p1 = v[(k + 1) % 3];
        if (glm::dot(glm::cross(p1 - p0, q - p0), n) < 0) inside = false;
        const Vec3 e = p1 - p0;
        const double u = std::clamp(glm::dot(q - p0, e) / glm::dot(e, e), 0.0, 1.0);
        distance = std::min(distance, glm::length(q - (p0 + u * e)));
    }
    r.hit = inside;
    r.edgeDistance = distance / t;  // angular, for a unit d
    return r;
}

// A scalene triangle low on the frame's +X side, partly below the horizon: any mirrored, rotated
// or transposed face, or a wrong frame, moves its texels. Each texel of +X whose centre ray
// passes farther than 1e-6 (radians) from the triangle's edges must equal an independent
// double-precision ray/triangle test with the float vertices and origin the renderer uses; every
// texel of the other faces must be 1 (0 texels may differ). Local frames (axis-aligned and a
// generic one) and a global frame (where the frame is the world axes and -Z must be all 1 too).
TEST_P(VismapAsymmetric, TriangleTexelByTexel) {
    struct Setup {
        const char* name;
        Vec3 position, view, up;
        bool local;
    };
    const int R = 32;
    for (const Setup& s : {Setup{"local axes", {0, 0, 0}, {0, 0, 1}, {0, 1, 0}, true},
                           Setup{"local generic", {1.25, -0.5, 2}, {-1, 2, 0.5}, {0, 0, 1}, true},
                           Setup{"global", {1.25, -0.5, 2}, {-1, 2, 0.5}, {0, 0, 1}, false}}) {
        SCOPED_TRACE(s.name);
        const HemicubeFrame frame = frameFor(s.position, s.view, s.up, s.local);
        // In frame coordinates: x = 2, a scalene triangle reaching below the horizon (z < 0).
        const Vec3 local[3] = {{2, -1.2, -0.1}, {2, 1.5, 0.25}, {2, 0.4, 1.1}};
        Vec3 world[3];
        for (int k = 0; k < 3; ++k)
            world[k] = Vec3(glm::vec3(frame.origin + frame.toWorld(local[k])));
        const Vec3 origin = Vec3(glm::vec3(frame.origin));
        std::string dir = freshDirectory("asym");
        Rendered r = renderScene(
            hemicubeScene(accel(), s.local ? "hemicube_camera" : "hemicube_camera_global", R,
                          lookAt(s.position, s.view, s.up),
                          triangleShape({world[0], world[1], world[2]}, {0, 1, 2})),
            dir);
        EXPECT_TRUE(r.warnings.empty()) << joined(r.warnings);
        ASSERT_EQ(r.files.size(), 1u);
        const Vismap map = readVismapFile(r.files[0]);
        int blocked = 0, checked = 0, skipped = 0, wrong = 0;
        // The +X face's expected values (-1: not checked), to show that a face read back
        // bottom-up, mirrored, transposed or rotated would fail this test.
        std::vector<int> expectedPosX(static_cast<size_t>(R) * R, -1);
        for (int f = 0; f < static_cast<int>(map.faces.size()); ++f) {
            const CubeFace face = *cubeFaceFromIndex(f);
            const TexelRange range = s.local ? localTexelRange(face, R) : fullTexelRange(R);
            for (int j = range.j0; j < range.j1; ++j)
                for (int i = range.i0; i < range.i1; ++i) {
                    int want = 1;
                    if (face == CubeFace::PosX) {
                        TriangleTest t = rayTriangle(origin, frame.texelDirection(face, i, j, R),
                                                     world[0], world[1], world[2]);
                        if (t.edgeDistance < 1e-6) {
                            ++skipped;
                            continue;
                        }
                        want = t.hit ? 0 : 1;
                        blocked += t.hit;
                        expectedPosX[texelIndex(i, j, R)] = want;
                    }
                    ++checked;
                    if (map.at(f, i, j) != want && wrong++ < 5)
                        ADD_FAILURE() << cubeFaceName(face) << " texel (" << i << ", " << j
                                      << ") is " << int(map.at(f, i, j)) << ", expected " << want;
                }
        }
        EXPECT_EQ(wrong, 0);
        // The triangle covers a good, non-symmetric part of +X (over 5% of the face).
        EXPECT_GT(blocked, R * R / 20);
        EXPECT_LT(skipped, 3);
        EXPECT_EQ(checked + skipped, s.local ? localTexelCount(R) : globalTexelCount(R));
        const std::vector<std::function<std::pair<int, int>(int, int)>> wrongOrientations = {
            [R](int i, int j) { return std::make_pair(i, R - 1 - j); },           // bottom-up
            [R](int i, int j) { return std::make_pair(R - 1 - i, j); },           // mirrored
            [](int i, int j) { return std::make_pair(j, i); },                    // transposed
            [R](int i, int j) { return std::make_pair(j, R - 1 - i); },           // rotated 90
            [R](int i, int j) { return std::make_pair(R - 1 - i, R - 1 - j); }};  // rotated 180
        for (size_t k = 0; k < wrongOrientations.size(); ++k) {
            int caught = 0;
            for (int j = 0; j < R; ++j)
                for (int i = 0; i < R; ++i) {
                    const int want = expectedPosX[texelIndex(i, j, R)];
                    if (want < 0) continue;
                    std::pair<int, int> from = wrongOrientations[k](i, j);
                    caught += map.at(0, from.first, from.second) != want;
                }
            EXPECT_GT(caught, R) << "wrong orientation " << k << " would go unnoticed";
        }
        fs::remove_all(dir);
    }
}

// ---------------------------------------------------------------------------------------------
// 4. Invariances.

// Some asymmetric clutter around the origin: a scalene triangle, a sphere, a tilted quad and a
// box, for the invariance tests. All coordinates are multiplied by `scale`.
std::string clutter(double scale) {
    auto p = [scale](double x, double y, double z) { return Vec3(x, y, z) * scale; };
    std::string world =
        triangleShape({p(2, -0.3, -0.1), p(2, 0.9, 0.05), p(2, 0.2, 0.6)}, {0, 1, 2}) +
        "AttributeBegin Translate " + vec(p(-0.75, 0.5, 1.5)) +
        " Shape \"sphere\" \"float radius\" " + num(0.625 * scale) + " AttributeEnd\n" +
        quadShape(p(-3, -2, 0.25), p(-1, -2.5, 0.75), p(-0.5, -1, 2.5), p(-2.5, -0.5, 1.75));
    // A box [0.5, 1.25] x [0.25, 0.75] x [-0.5, 0.125] (outward winding), whose vertices are the
    // frames of the scaled meshshape runs: shape 0 when placed first.
    const double x0 = 0.5, x1 = 1.25, y0 = 0.25, y1 = 0.75, z0 = -0.5, z1 = 0.125;
    std::string box = triangleShape({p(x0, y0, z0), p(x1, y0, z0), p(x1, y1, z0), p(x0, y1, z0),
                                     p(x0, y0, z1), p(x1, y0, z1), p(x1, y1, z1), p(x0, y1, z1)},
                                    {0, 2, 1, 0, 3, 2, 4, 5, 6, 4, 6, 7, 0, 1, 5, 0, 5, 4,
                                     2, 3, 7, 2, 7, 6, 1, 2, 6, 1, 6, 5, 0, 4, 7, 0, 7, 3});
    return box + world;
}

// (a) Rotating the frame by 90 degrees about the view (view +z; up +y, then up +x) permutes the
// texels: every texel of the first map equals the texel of the second that contains the same
// world direction (bit-identical: the rays are the same floats, as the frames' products are
// exact). Checked on all 3 R^2 computed texels.
TEST_P(VismapInvariance, RotationAboutViewPermutesTexels) {
    const int R = 32;
    const Vec3 view(0, 0, 1), upA(0, 1, 0), upB(1, 0, 0);
    const HemicubeFrame a = frameFor({0, 0, 0}, view, upA), b = frameFor({0, 0, 0}, view, upB);
    std::string dirA = freshDirectory("rotA"), dirB = freshDirectory("rotB");
    Rendered ra = renderScene(
        hemicubeScene(accel(), "hemicube_camera", R, lookAt({0, 0, 0}, view, upA), clutter(1)),
        dirA);
    Rendered rb = renderScene(
        hemicubeScene(accel(), "hemicube_camera", R, lookAt({0, 0, 0}, view, upB), clutter(1)),
        dirB);
    ASSERT_EQ(ra.files.size(), 1u);
    ASSERT_EQ(rb.files.size(), 1u);
    const Vismap ma = readVismapFile(ra.files[0]), mb = readVismapFile(rb.files[0]);
    int64_t compared = 0, zeros = 0, wrong = 0;
    for (int f = 0; f < kLocalFaceCount; ++f) {
        const CubeFace face = *cubeFaceFromIndex(f);
        const TexelRange range = localTexelRange(face, R);
        for (int j = range.j0; j < range.j1; ++j)
            for (int i = range.i0; i < range.i1; ++i) {
                const Vec3 world = a.toWorld(texelCenterDirection(face, i, j, R));
                std::optional<CubeTexel> t = directionToTexel(b.toFrame(world), R);
                ASSERT_TRUE(t.has_value());
                ASSERT_TRUE(aboveHorizon(t->face, t->i, t->j, R));
                ++compared;
                zeros += ma.at(f, i, j) == 0;
                if (ma.at(f, i, j) != mb.at(cubeFaceIndex(t->face), t->i, t->j) && wrong++ < 5)
                    ADD_FAILURE() << cubeFaceName(face) << " (" << i << ", " << j << ") vs "
                                  << cubeFaceName(t->face) << " (" << t->i << ", " << t->j << ")";
            }
    }
    EXPECT_EQ(wrong, 0);
    EXPECT_EQ(compared, localTexelCount(R));
    EXPECT_GT(zeros, R * R / 4);  // the clutter is seen
    // The rotation is not the identity on the faces: the +X face of one is the +Y face of the
    // other, and the maps differ as stored.
    EXPECT_NE(ma.faces, mb.faces);
    fs::remove_all(dirA);
    fs::remove_all(dirB);
}

// (b) Scaling the whole scene (geometry, and so the vertex positions of a meshshape sequence) by
// 2, 4 and 0.5 changes no texel of any face (bit-identical), and each header position is exactly
// the scale times the unscaled one. Local frames at the 8 vertices of the box.
TEST_P(VismapInvariance, ScalingByPowersOfTwo) {
    const int R = 32;
    auto run = [&](double scale, const std::string& dir) {
        Rendered r =
            renderScene(hemicubeScene(accel(), "hemicube_camera", R,
                                      "Renderer \"sequence_renderer\" \"integer meshshape\" 0\n",
                                      clutter(scale)),
                        dir);
        EXPECT_TRUE(r.warnings.empty()) << joined(r.warnings);
        return readMaps(r.files);
    };
    std::string baseDir = freshDirectory("scale1");
    const std::vector<Vismap> base = run(1, baseDir);
    ASSERT_EQ(base.size(), 8u);
    int64_t zeros = 0;
    for (const Vismap& m : base)
        for (const auto& face : m.faces) zeros += std::count(face.begin(), face.end(), 0);
    EXPECT_GT(zeros, 8 * 2 * R * R + R * R);  // beyond the below-horizon halves, something is hit
    for (double scale : {2.0, 4.0, 0.5}) {
        SCOPED_TRACE("scale " + num(scale));
        std::string dir = freshDirectory("scale");
        const std::vector<Vismap> scaled = run(scale, dir);
        ASSERT_EQ(scaled.size(), base.size());
        for (size_t k = 0; k < base.size(); ++k) {
            EXPECT_EQ(scaled[k].faces, base[k].faces) << "frame " << k;
            EXPECT_EQ(scaled[k].header.frameIndex, base[k].header.frameIndex);
        }
        fs::remove_all(dir);
    }
    fs::remove_all(baseDir);
}

// (c) The thread count changes no byte of any file (local and global frames).
TEST_P(VismapInvariance, ThreadCountGivesIdenticalFiles) {
    for (const char* camera : {"hemicube_camera", "hemicube_camera_global"}) {
        SCOPED_TRACE(camera);
        const std::string scene =
            hemicubeScene(accel(), camera, 32,
                          "Renderer \"sequence_renderer\" \"integer meshshape\" 0\n", clutter(1));
        std::vector<std::string> bytes[2];
        std::vector<std::string> dirs;
        for (int threads : {1, 2}) {
            setThreadCount(threads);
            dirs.push_back(freshDirectory("threads"));
            Rendered r = renderScene(scene, dirs.back());
            for (const std::string& f : r.files) bytes[threads - 1].push_back(fileBytes(f));
        }
        setThreadCount(0);
        ASSERT_EQ(bytes[0].size(), 8u);
        ASSERT_EQ(bytes[1].size(), bytes[0].size());
        for (size_t k = 0; k < bytes[0].size(); ++k)
            EXPECT_TRUE(bytes[0][k] == bytes[1][k]) << "frame " << k;
        for (const std::string& d : dirs) fs::remove_all(d);
    }
}

// (d) A global frame is the world axes: changing the camera's view and up at a fixed position
// changes no texel of any face (bit-identical).
TEST_P(VismapInvariance, GlobalFacesIgnoreViewAndUp) {
    const Vec3 p(0.3, 0.7, 0.1);
    const std::vector<Vec3> views = {
        {0, 0, 1}, {1, 0, 0}, {-0.3, 0.5, 0.8}, {2, -1, -3}, {0, -1, 0}};
    const std::vector<Vec3> ups = {{0, 1, 0}, {0, 0, 1}, {1, 0, 0}, {0, 1, 0}, {0.6, 0, 0.8}};
    std::string dir = freshDirectory("global");
    Rendered r = renderScene(
        hemicubeScene(accel(), "hemicube_camera_global", 32,
                      sequenceRenderer(std::vector<Vec3>(5, p), views, ups), clutter(1)),
        dir);
    EXPECT_TRUE(r.warnings.empty()) << joined(r.warnings);
    const std::vector<Vismap> maps = readMaps(r.files);
    ASSERT_EQ(maps.size(), 5u);
    int64_t zeros = 0;
    for (const auto& face : maps[0].faces) zeros += std::count(face.begin(), face.end(), 0);
    EXPECT_GT(zeros, 32 * 32 / 2);
    for (size_t k = 1; k < maps.size(); ++k) {
        EXPECT_EQ(maps[k].faces, maps[0].faces) << "frame " << k;
    }
    fs::remove_all(dir);
}

// A frame's header records exactly the camera placement it was given: the position bit for bit,
// and the view and up normalized (for a sequence's placements, and for a still LookAt camera),
// and scaling the scene by a power of two scales the header position exactly and leaves view and
// up unchanged (exact equality throughout).
TEST_P(VismapInvariance, HeaderRecordsThePlacementExactly) {
    const Vec3 p(0.3, 0.7, 0.1);
    const std::vector<Vec3> views = {{0, 0, 1}, {-0.3, 0.5, 0.8}, {2, -1, -3}};
    const std::vector<Vec3> ups = {{0, 1, 0}, {1, 0, 0}, {0, 1, 0}};
    for (double scale : {1.0, 2.0, 0.5}) {
        SCOPED_TRACE("scale " + num(scale));
        std::vector<Vec3> positions(views.size(), scale * p);
        std::string dir = freshDirectory("header");
        Rendered r =
            renderScene(hemicubeScene(accel(), "hemicube_camera", 16,
                                      sequenceRenderer(positions, views, ups), clutter(scale)),
                        dir);
        const std::vector<Vismap> maps = readMaps(r.files);
        ASSERT_EQ(maps.size(), views.size());
        for (size_t k = 0; k < maps.size(); ++k) {
            const HemicubeFrame f = frameFor(positions[k], views[k], ups[k]);
            EXPECT_EQ(maps[k].header.position, positions[k]) << "frame " << k;
            EXPECT_EQ(maps[k].header.view, f.z) << "frame " << k;
            EXPECT_EQ(maps[k].header.up, f.y) << "frame " << k;
        }
        fs::remove_all(dir);
        // The still renderer from a LookAt camera.
        for (size_t k = 0; k < views.size(); ++k) {
            std::string still = freshDirectory("header");
            Rendered one =
                renderScene(hemicubeScene(accel(), "hemicube_camera", 16,
                                          lookAt(positions[k], views[k], ups[k]), clutter(scale)),
                            still);
            ASSERT_EQ(one.files.size(), 1u);
            EXPECT_EQ(readVismapFile(one.files[0]).header.position, positions[k]) << "still " << k;
            fs::remove_all(still);
        }
    }
}

// ---------------------------------------------------------------------------------------------
// 5. The hemisphere camera with the vismap film.

std::string hemisphereScene(const std::string& accelerator, int width, int height,
                            const std::string& world,
                            const std::string& camera = "LookAt 0 0 0  0 0 1  0 1 0\n") {
    return camera +
           "Camera \"hemisphere_camera\"\n"
           "Film \"vismap\" \"string filename\" \"@OUT@\" \"integer xresolution\" " +
           std::to_string(width) + " \"integer yresolution\" " + std::to_string(height) +
           "\n"
           "Sampler \"stratified\" \"integer xsamples\" 1 \"integer ysamples\" 1 "
           "\"bool jitter\" \"false\"\n"
           "SurfaceIntegrator \"visibility\"\n"
           "Accelerator \"" +
           accelerator + "\"\nWorldBegin\n" + world + "WorldEnd\n";
}

// Unoccluded (the only shape lies below the camera's horizon, the pole being camera +y): the
// visible and cosine fractions are 1 within 1e-12 and every pixel is 1.
TEST_P(VismapHemisphere, UnoccludedIsOne) {
    std::string dir = freshDirectory("hemi1");
    Rendered r = renderScene(
        hemisphereScene(accel(), 64, 16,
                        triangleShape({{-5, -1, -5}, {5, -1, -5}, {0, -1, 5}}, {0, 1, 2})),
        dir);
    EXPECT_TRUE(r.warnings.empty()) << joined(r.warnings);
    ASSERT_EQ(r.files.size(), 1u);
    const Vismap map = readVismapFile(r.files[0]);
    ASSERT_EQ(map.header.frameType, VismapFrameType::Image);
    EXPECT_EQ(std::count(map.faces[0].begin(), map.faces[0].end(), 0), 0);
    VisibleFractions v = visibleFractions(map);
    EXPECT_NEAR(v.visible, 1.0, 1e-12);
    EXPECT_NEAR(v.cosineWeighted, 1.0, 1e-12);
    fs::remove_all(dir);
}

// A disk of radius r at height h about the pole (camera +y): it blocks theta < alpha =
// atan(r / h). Pixel row y spans theta in [pi/2 y/H, pi/2 (y+1)/H] over all phi and holds the
// centre ray's value, so only the rows whose theta range contains alpha (within kMargin) can be
// partly covered: |map - closed form| <= their weight (cosine sin^2 theta1 - sin^2 theta0, solid
// angle cos theta0 - cos theta1, both normalized), every other row is all 0 (theta1 < alpha) or
// all 1. The bound shrinks with the image height.
TEST_P(VismapHemisphere, CoaxialDisk) {
    struct Disk {
        double r, h;
    };
    for (Disk d : {Disk{1, 1}, Disk{0.5, 2}, Disk{3, 1}}) {
        const double alpha = std::atan2(d.r, d.h);
        const UnoccludedFraction expected = reference::coaxialDisk(d.r, d.h);
        double previousBound = 0;
        for (int H : {16, 32, 64}) {
            const int W = 4 * H;
            SCOPED_TRACE("r/h " + shortNum(d.r / d.h) + " H " + std::to_string(H));
            std::string dir = freshDirectory("hemidisk");
            // Rotate -90 about x takes the disk's object z (its axis) to world +y.
            Rendered r = renderScene(
                hemisphereScene(accel(), W, H,
                                "AttributeBegin Rotate -90 1 0 0 Shape \"disk\" \"float height\" " +
                                    num(d.h) + " \"float radius\" " + num(d.r) + " AttributeEnd\n"),
                dir);
            EXPECT_TRUE(r.warnings.empty()) << joined(r.warnings);
            ASSERT_EQ(r.files.size(), 1u);
            const Vismap map = readVismapFile(r.files[0]);
            double cosineBound = 0, solidBound = 0;
            int wrong = 0;
            for (int y = 0; y < H; ++y) {
                const double t0 = (kPi / 2) * y / H, t1 = (kPi / 2) * (y + 1) / H;
                if (t0 - kMargin <= alpha && alpha <= t1 + kMargin) {
                    cosineBound += std::pow(std::sin(t1), 2) - std::pow(std::sin(t0), 2);
                    solidBound += std::cos(t0) - std::cos(t1);
                }
                // Every pixel holds its centre ray's value (blocked when theta_c < alpha),
                // except within kMargin of the disk's rim.
                const double centre = (kPi / 2) * (y + 0.5) / H;
                if (std::abs(centre - alpha) < kMargin) continue;
                const int want = centre < alpha ? 0 : 1;
                for (int x = 0; x < W; ++x) wrong += map.at(0, x, y) != want;
            }
            EXPECT_EQ(wrong, 0);
            VisibleFractions v = visibleFractions(map);
            std::printf(
                "[ vismap   ] %-10s hemisphere disk r/h=%-7s H=%-4d cos err %.3e <= %.3e   solid "
                "err %.3e <= %.3e\n",
                accel().c_str(), shortNum(d.r / d.h).c_str(), H,
                std::abs(v.cosineWeighted - expected.cosineWeighted), cosineBound,
                std::abs(v.visible - expected.unweighted), solidBound);
            EXPECT_LE(std::abs(v.cosineWeighted - expected.cosineWeighted),
                      cosineBound + kSumSlack);
            EXPECT_LE(std::abs(v.visible - expected.unweighted), solidBound + kSumSlack);
            if (previousBound > 0) {
                EXPECT_LT(cosineBound, 0.75 * previousBound);
            }
            previousBound = cosineBound;
            fs::remove_all(dir);
        }
    }
}

// A scalene triangle seen by a hemisphere camera in a generic frame: every pixel whose centre ray
// (theta = pi/2 (y + 0.5)/H, phi = 2 pi (x + 0.5)/W, d = M [sin theta cos phi, cos theta,
// sin theta sin phi], M the camera frame) passes farther than 1e-6 from the triangle's edges
// equals an independent ray/triangle test (0 pixels may differ). A shifted, mirrored or rotated
// theta or phi moves the triangle's pixels.
TEST_P(VismapHemisphere, TriangleTexelByTexel) {
    const Vec3 position(0.5, -1.25, 2), view(1, 1, -0.5), up(-0.25, 1, 0.75);
    const HemicubeFrame frame = frameFor(position, view, up);
    auto direction = [&frame](double thetaDegrees, double phiDegrees) {
        const double t = thetaDegrees * kPi / 180, p = phiDegrees * kPi / 180;
        return frame.toWorld(
            Vec3(std::sin(t) * std::cos(p), std::cos(t), std::sin(t) * std::sin(p)));
    };
    Vec3 world[3] = {position + 3.0 * direction(30, 40), position + 2.5 * direction(70, 60),
                     position + 4.0 * direction(45, 110)};
    for (Vec3& v : world) v = Vec3(glm::vec3(v));
    const Vec3 origin = Vec3(glm::vec3(position));
    const int W = 96, H = 24;
    std::string dir = freshDirectory("hemitri");
    Rendered r = renderScene(
        hemisphereScene(accel(), W, H, triangleShape({world[0], world[1], world[2]}, {0, 1, 2}),
                        lookAt(position, view, up)),
        dir);
    EXPECT_TRUE(r.warnings.empty()) << joined(r.warnings);
    ASSERT_EQ(r.files.size(), 1u);
    const Vismap map = readVismapFile(r.files[0]);
    int blocked = 0, skipped = 0, wrong = 0;
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) {
            const Vec3 d = glm::normalize(direction(90.0 * (y + 0.5) / H, 360.0 * (x + 0.5) / W));
            TriangleTest t = rayTriangle(origin, d, world[0], world[1], world[2]);
            if (t.edgeDistance < 1e-6) {
                ++skipped;
                continue;
            }
            blocked += t.hit;
            if (map.at(0, x, y) != (t.hit ? 0 : 1) && wrong++ < 5)
                ADD_FAILURE() << "pixel (" << x << ", " << y << ") is " << int(map.at(0, x, y));
        }
    EXPECT_EQ(wrong, 0);
    EXPECT_GT(blocked, W * H / 30);
    EXPECT_LT(skipped, 3);
    fs::remove_all(dir);
}

// ---------------------------------------------------------------------------------------------
// 6. What a run reports.

// A local run computes 5 faces and 3 R^2 texels per frame (one ray each), a global run 6 faces
// and 6 R^2 texels (exact counts).
TEST(VismapStats, FacesAndTexelsPerFrame) {
    const int R = 16;
    const std::vector<Vec3> positions = {{0, 0, 0}, {0.25, 0.5, -1}, {3, 2, 1}};
    const std::vector<Vec3> views = {{0, 0, 1}, {1, 1, 0}, {0, -1, 0}};
    const std::vector<Vec3> ups = {{0, 1, 0}, {0, 0, 1}, {1, 0, 0}};
    struct Expect {
        const char* camera;
        int64_t faces, texels;
    };
    for (Expect e : {Expect{"hemicube_camera", 5, localTexelCount(R)},
                     Expect{"hemicube_camera_global", 6, globalTexelCount(R)}}) {
        SCOPED_TRACE(e.camera);
        std::string dir = freshDirectory("stats");
        Stats::instance().reset();
        Rendered r = renderScene(hemicubeScene("embree", e.camera, R,
                                               sequenceRenderer(positions, views, ups), clutter(1)),
                                 dir);
        ASSERT_EQ(r.files.size(), positions.size());
        const int64_t frames = static_cast<int64_t>(positions.size());
        EXPECT_EQ(Stats::instance().frames.load(), frames);
        EXPECT_EQ(Stats::instance().facesRendered.load(), e.faces * frames);
        EXPECT_EQ(Stats::instance().texelsComputed.load(), e.texels * frames);
        EXPECT_EQ(Stats::instance().raysTraced.load(), e.texels * frames);
        EXPECT_TRUE(Stats::instance().acceleratorBuilt.load());
        fs::remove_all(dir);
    }
}

// ---------------------------------------------------------------------------------------------
// 7. Frame ranges (--frames A:B is RenderOptions::frameBegin/frameEnd).

// Rendering frames [2, 5) of the box's 8 vertices writes exactly base.2, base.3, base.4, and each
// is byte-identical to the same frame of a full run.
TEST(VismapFrames, RangeMatchesTheFullRun) {
    const std::string scene =
        hemicubeScene("embree", "hemicube_camera", 16,
                      "Renderer \"sequence_renderer\" \"integer meshshape\" 0\n", clutter(1));
    std::string fullDir = freshDirectory("full"), partDir = freshDirectory("part");
    Rendered full = renderScene(scene, fullDir);
    RenderOptions options;
    options.frameBegin = 2;
    options.frameEnd = 5;
    Rendered part = renderScene(scene, partDir, options);
    ASSERT_EQ(full.files.size(), 8u);
    ASSERT_EQ(part.files.size(), 3u);
    size_t onDisk = 0;
    for (const auto& entry : fs::directory_iterator(partDir)) onDisk += entry.is_regular_file();
    EXPECT_EQ(onDisk, 3u);
    for (int k = 0; k < 3; ++k) {
        const std::string name = "map." + std::to_string(k + 2) + ".vismap";
        EXPECT_EQ(fs::path(part.files[k]).filename().string(), name);
        EXPECT_EQ(fs::path(full.files[k + 2]).filename().string(), name);
        EXPECT_TRUE(fileBytes(part.files[k]) == fileBytes(full.files[k + 2])) << name;
        EXPECT_EQ(readVismapFile(part.files[k]).header.frameIndex, k + 2);
    }
    fs::remove_all(fullDir);
    fs::remove_all(partDir);
}

// ---------------------------------------------------------------------------------------------
// 7. The exact (beam-traced) integrator: the closed forms through the real plugin and files,
// and, texel by texel, the point-sampled back ends against it.

// exact_visibility with the fast integrators' setup (1x1 hemicube sampler, film_noop).
std::string exactScene(const std::string& camera, int resolution, const std::string& preamble,
                       const std::string& world) {
    const std::string r = std::to_string(resolution);
    return preamble + "Camera \"" + camera +
           "\"\nFilm \"film_noop\"\n"
           "Sampler \"hemicube_sampler\" \"integer xresolution\" 1 \"integer yresolution\" 1\n"
           "SurfaceIntegrator \"exact_visibility\" \"string filename\" \"@OUT@\" "
           "\"integer xresolution\" " +
           r + " \"integer yresolution\" " + r + "\nWorldBegin\n" + world + "WorldEnd\n";
}

// The vismaps an integrator wrote itself into `dir` (they are not the film's, so not in the
// job's list), in frame order.
std::vector<std::string> integratorFiles(const std::string& dir) {
    std::vector<std::pair<int64_t, std::string>> found;
    for (const fs::directory_entry& e : fs::directory_iterator(dir))
        if (e.path().extension() == ".vismap")
            found.emplace_back(readVismapFile(e.path().string()).header.frameIndex,
                               e.path().string());
    std::sort(found.begin(), found.end());
    std::vector<std::string> files;
    for (const auto& f : found) files.push_back(f.second);
    return files;
}

// How far the cosine-weighted fraction summed from a local map's coverage texels (each the
// covered fraction of its texel's solid angle, times the texel's cosine weight) can be from the
// true one. A texel with coverage 0 or 1 is exact. For a partly covered texel of solid angle W
// with covered solid angle s, both its term and the true cosine integral over the covered part
// lie between s cmin / pi and s cmax / pi (the least and greatest cosine over the texel), so
// they differ by at most W (cmax - cmin) / pi; the cosine is 1-Lipschitz in the angle, and the
// texel's angular diameter is the largest angle between two of its corners (a convex spherical
// quadrilateral), which bounds cmax - cmin. Plus the float rounding of every coverage (2^-24 of
// each term).
double cosineFromCoverageBound(const Vismap& map) {
    const int R = static_cast<int>(map.header.width);
    double bound = 0;
    for (int f = 0; f < kLocalFaceCount; ++f) {
        const CubeFace face = *cubeFaceFromIndex(f);
        const TexelRange range = localTexelRange(face, R);
        for (int j = range.j0; j < range.j1; ++j)
            for (int i = range.i0; i < range.i1; ++i) {
                const double c = map.coverage[f][static_cast<size_t>(j) * R + i];
                bound += 0x1p-24 * texelCosineWeight(face, i, j, R);
                if (c == 0 || c == 1) continue;
                const std::array<Vec3, 4> corners =
                    testing::texelCorners(HemicubeFrame{}, face, i, j, R);
                double diameter = 0;
                for (int a = 0; a < 4; ++a)
                    for (int b = a + 1; b < 4; ++b)
                        diameter = std::max(diameter, angleBetween(corners[a], corners[b]));
                bound += texelSolidAngle(i, j, R) * diameter / kPi;
            }
    }
    return bound;
}

// The closed forms, from the files: the exact fractions in the header to 1e-12 (quadrics, whose
// outline is a 4096-gon of the true solid angle or area) or 1e-9 (the 2^16-unit low wall); the
// solid-angle fraction of the float coverage texels (vismap_stats) to that plus their float
// rounding (2^-24 of the sum); the cosine-weighted one to cosineFromCoverageBound.
TEST(VismapExact, ClosedFormsFromTheFiles) {
    struct Case {
        std::string name, world;
        UnoccludedFraction want;
        double tolerance;
    };
    std::vector<Case> cases;
    for (double h : {0.5, 1.0, 2.0})
        cases.push_back({"disk h " + shortNum(h),
                         "AttributeBegin Translate 0 0 " + num(h) +
                             " Shape \"disk\" \"float radius\" 1 AttributeEnd\n",
                         reference::coaxialDisk(1, h), 1e-12});
    for (double d : {1.0, 3.0})
        cases.push_back({"sphere d " + shortNum(d),
                         "AttributeBegin Translate 0 0 " + num(d) +
                             " Shape \"sphere\" \"float radius\" 0.5 AttributeEnd\n",
                         reference::sphereAbove(0.5, d), 1e-12});
    const double L = 65536;
    cases.push_back(
        {"low wall",
         quadShape(Vec3(1, -L, -0.75), Vec3(1, L, -0.75), Vec3(1, L, 0.75), Vec3(1, -L, 0.75)),
         reference::lowWall(1, 0.75), 1e-9});
    std::map<std::string, double> previousBound;
    for (int R : {2, 10, 64}) {
        for (const Case& c : cases) {
            SCOPED_TRACE(c.name + " R " + std::to_string(R));
            std::string dir = freshDirectory("exact_" + c.name);
            Rendered r = renderScene(
                exactScene("hemicube_camera", R,
                           lookAt(Vec3(0.0), Vec3(0, 0, 1), Vec3(std::cos(0.4), std::sin(0.4), 0)),
                           c.world),
                dir);
            EXPECT_TRUE(r.warnings.empty()) << joined(r.warnings);
            const std::vector<std::string> files = integratorFiles(dir);
            ASSERT_EQ(files.size(), 1u);
            const Vismap map = readVismapFile(files[0]);
            EXPECT_EQ(map.header.texelEncoding, VismapTexelEncoding::CoverageFloat);
            EXPECT_NEAR(map.header.exactCosineWeighted, c.want.cosineWeighted, c.tolerance);
            EXPECT_NEAR(map.header.exactVisible, c.want.unweighted, c.tolerance);
            const VisibleFractions fromTexels = visibleFractions(map);
            EXPECT_NEAR(fromTexels.visible, c.want.unweighted, c.tolerance + 0x1p-24 + 1e-15);
            // The texels hold fractions of solid angle: the cosine-weighted fraction summed
            // from them carries the cosine's variation within each texel, and only the
            // header's is exact.
            const double cosineBound = cosineFromCoverageBound(map);
            EXPECT_NEAR(fromTexels.cosineWeighted, c.want.cosineWeighted,
                        cosineBound + c.tolerance);
            // The bound says something: it falls as 1/R^2 (R texels on the outline, each of
            // solid angle ~1/R^2 and diameter ~1/R), so from R = 10 to 64 by more than 16.
            if (R == 64) {
                EXPECT_LT(cosineBound, previousBound[c.name] / 16);
            }
            previousBound[c.name] = cosineBound;
            std::printf("[ exact    ] %-10s R=%-3d cosine from texels err %.2e <= %.2e\n",
                        c.name.c_str(), R,
                        std::abs(fromTexels.cosineWeighted - c.want.cosineWeighted), cosineBound);
            fs::remove_all(dir);
        }
    }
}

class VismapExactCrossCheck : public VismapAccelerated {};

// Every texel the exact map finds wholly visible (or wholly covered) is visible (blocked) in the
// point-sampled map, and the point-sampled fractions lie within the weight of the exact map's
// partly covered texels (the boundary-texel bound, now computed from the exact map itself).
// The clutter of the invariance tests, seen from three frames, local and global.
TEST_P(VismapExactCrossCheck, PointSampledMapsLieWithinTheBoundaryBound) {
    const std::vector<Vec3> positions = {{0, 0, 0}, {0.25, -0.5, 0.5}, {-0.2, 0.1, -0.3}};
    const std::vector<Vec3> views = {{0, 0, 1}, {0.3, 0.2, 0.9}, {-1, 0.5, 0.25}};
    const std::vector<Vec3> ups = {{0, 1, 0}, {1, 0, 0}, {0, 0, 1}};
    const std::string preamble = sequenceRenderer(positions, views, ups);
    for (const char* camera : {"hemicube_camera", "hemicube_camera_global"}) {
        for (int R : {16, 48}) {
            SCOPED_TRACE(std::string(camera) + " R " + std::to_string(R));
            std::string dirExact = freshDirectory("exact_cross"),
                        dirPoint = freshDirectory("point");
            renderScene(exactScene(camera, R, preamble, clutter(1)), dirExact);
            Rendered point =
                renderScene(hemicubeScene(accel(), camera, R, preamble, clutter(1)), dirPoint);
            const std::vector<std::string> exactFiles = integratorFiles(dirExact);
            ASSERT_EQ(exactFiles.size(), positions.size());
            ASSERT_EQ(point.files.size(), positions.size());
            for (size_t k = 0; k < positions.size(); ++k) {
                const Vismap e = readVismapFile(exactFiles[k]);
                const Vismap p = readVismapFile(point.files[k]);
                ASSERT_EQ(e.faces.size(), p.faces.size());
                const bool local = e.header.frameType == VismapFrameType::Local;
                std::shared_ptr<const HemicubeWeights> w = sharedHemicubeWeights(R);
                int64_t decided = 0, wrong = 0, partial = 0;
                double solidBound = 0;
                for (size_t f = 0; f < e.faces.size(); ++f) {
                    const CubeFace face = *cubeFaceFromIndex(static_cast<int>(f));
                    for (int j = 0; j < R; ++j)
                        for (int i = 0; i < R; ++i) {
                            if (local && !aboveHorizon(face, i, j, R)) continue;
                            const double v = e.coverage[f][texelIndex(i, j, R)];
                            const int sampled = p.faces[f][texelIndex(i, j, R)];
                            if (v >= 1 - 1e-9 || v <= 1e-9) {
                                ++decided;
                                wrong += sampled != (v >= 0.5 ? 1 : 0);
                            } else {
                                ++partial;
                                solidBound += w->solidAngle(face, i, j);
                            }
                        }
                }
                std::printf(
                    "[ exact    ] %-10s %-22s R=%-3d frame %zu: %lld decided texels, "
                    "%lld differ; %lld partly covered\n",
                    accel().c_str(), camera, R, k, static_cast<long long>(decided),
                    static_cast<long long>(wrong), static_cast<long long>(partial));
                // Rays decide every such texel; rasterization may misplace a handful next to
                // the sphere, which it draws from its tessellation.
                if (accel() == "gl")
                    EXPECT_LE(wrong, decided / 500) << "frame " << k;
                else
                    EXPECT_EQ(wrong, 0) << "frame " << k << ": " << wrong << " of " << decided;
                EXPECT_GT(partial, 0);
                const double sphere = local ? 2 * kPi : 4 * kPi;
                EXPECT_LE(std::abs(visibleFractions(p).visible - e.header.exactVisible),
                          solidBound / sphere + kSumSlack)
                    << "frame " << k;
            }
            fs::remove_all(dirExact);
            fs::remove_all(dirPoint);
        }
    }
}

std::string acceleratorName(const ::testing::TestParamInfo<const char*>& info) {
    return info.param;
}
INSTANTIATE_TEST_SUITE_P(Vismap, VismapClosures, ::testing::Values("embree", "objectlist", "gl"),
                         acceleratorName);
INSTANTIATE_TEST_SUITE_P(Vismap, VismapReferences, ::testing::Values("embree", "objectlist", "gl"),
                         acceleratorName);
INSTANTIATE_TEST_SUITE_P(Vismap, VismapAsymmetric, ::testing::Values("embree", "objectlist", "gl"),
                         acceleratorName);
INSTANTIATE_TEST_SUITE_P(Vismap, VismapInvariance, ::testing::Values("embree", "objectlist"),
                         acceleratorName);
INSTANTIATE_TEST_SUITE_P(Vismap, VismapExactCrossCheck,
                         ::testing::Values("embree", "objectlist", "gl"), acceleratorName);
INSTANTIATE_TEST_SUITE_P(Vismap, VismapHemisphere, ::testing::Values("embree", "objectlist"),
                         acceleratorName);

}  // namespace
}  // namespace pbrt
