// Tests of the GL hemicube renderer's per-face culling (src/plugins/gl/gl_hemicube.h): with
// culling on, every map is byte for byte the map drawn with every triangle for every face, on
// the Stanford bunny, on triangles made to straddle the frustum planes, the horizon and the
// plane of the eye, and on one triangle that covers the whole hemisphere; and culling submits
// clearly fewer triangles. Runs on whatever back end GlContext picks (llvmpipe here).
#include "gl/gl_hemicube.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>

#include "core/hemicube/hemicube.h"
#include "core/plugin/scene.h"
#include "core/runtime/stats.h"
#include "core/scene/parser.h"
#include "core/scene/shapes.h"
#include "gl/gl_context.h"
#include "gl/gl_hemicube_integrator.h"
#include "support/prerequisites.h"

namespace pbrt {
namespace {

std::unique_ptr<GlContext> mustCreate() {
    std::string report;
    auto context = GlContext::create(GlBackend::Auto, &report);
    EXPECT_TRUE(context) << report;
    return context;
}

// A camera-to-world frame: columns x, y, z (= view) and the eye, right-handed.
Mat4 frameAt(const glm::dvec3& eye, const glm::dvec3& view) {
    glm::dvec3 z = glm::normalize(view);
    glm::dvec3 helper = std::abs(z.x) < 0.6 ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 1, 0);
    glm::dvec3 x = glm::normalize(glm::cross(helper, z));
    glm::dvec3 y = glm::cross(z, x);
    Mat4 m(1.0);
    m[0] = glm::dvec4(x, 0);
    m[1] = glm::dvec4(y, 0);
    m[2] = glm::dvec4(z, 0);
    m[3] = glm::dvec4(eye, 1);
    return m;
}

glm::dvec3 randomUnit(std::mt19937_64& rng) {
    std::normal_distribution<double> normal;
    for (;;) {
        glm::dvec3 v(normal(rng), normal(rng), normal(rng));
        if (glm::length(v) > 1e-3) return glm::normalize(v);
    }
}

struct Rendered {
    std::vector<std::vector<uint8_t>> maps;
    int64_t trianglesDrawn = 0;
};

Rendered render(const GlContext& context, const Geometry& geometry,
                GlHemicubeRenderer::Options options, bool cull, const std::vector<Mat4>& frames) {
    options.cull = cull;
    GlHemicubeRenderer renderer(context, geometry, options);
    Rendered run;
    run.maps = renderer.render(frames);
    run.trianglesDrawn = renderer.trianglesDrawn();
    return run;
}

// Byte-for-byte equality, naming the first texel that differs.
void expectSameMaps(const Rendered& culled, const Rendered& reference, int faces, int R) {
    ASSERT_EQ(culled.maps.size(), reference.maps.size());
    for (size_t k = 0; k < culled.maps.size(); ++k) {
        ASSERT_EQ(culled.maps[k].size(), reference.maps[k].size());
        if (culled.maps[k] == reference.maps[k]) continue;
        size_t at = 0;
        while (culled.maps[k][at] == reference.maps[k][at]) ++at;
        const size_t face = at / (static_cast<size_t>(R) * R), texel = at % (R * R);
        ADD_FAILURE() << "frame " << k << " of " << culled.maps.size() << ": face "
                      << cubeFaceName(*cubeFaceFromIndex(static_cast<int>(face))) << " (of "
                      << faces << ") texel (" << texel % R << ", " << texel / R << ") is "
                      << int(culled.maps[k][at]) << " culled, " << int(reference.maps[k][at])
                      << " drawing everything";
        return;
    }
}

// Texels a local hemicube does not draw (below the horizon) that are not 0.
int64_t blockedBelowHorizon(const Rendered& run, int R) {
    int64_t n = 0;
    for (const auto& map : run.maps)
        for (int f = 0; f < kLocalFaceCount; ++f)
            for (int j = 0; j < R; ++j)
                for (int i = 0; i < R; ++i)
                    n += !aboveHorizon(*cubeFaceFromIndex(f), i, j, R) && map[(f * R + j) * R + i];
    return n;
}

int64_t blockedTexels(const Rendered& run) {
    int64_t n = 0;
    for (const auto& map : run.maps)
        for (uint8_t v : map) n += v;
    return n;
}

// ---------------------------------------------------------------------------------------------
// (a) The Stanford bunny, frames at its vertices.

struct BunnyCase {
    bool global;
    int resolution;
};

void PrintTo(const BunnyCase& c, std::ostream* os) {
    *os << (c.global ? "global" : "local") << " R=" << c.resolution;
}

class GlHemicubeBunnyTest : public ::testing::TestWithParam<BunnyCase> {};

TEST_P(GlHemicubeBunnyTest, CulledMapsEqualUnculledAndDrawFewerTriangles) {
    const std::string path = std::string(PBRT_SHARED_SCENES_DIR) + "/pbrt-v2/geometry/bunny.pbrt";
    if (!std::filesystem::exists(path)) PBRT_SKIP_OR_FAIL(path << " is missing");
    Diagnostics quiet([](const std::string&) {});
    SceneDescription description = parseSceneString(
        "WorldBegin\nInclude \"" + path + "\"\nWorldEnd\n", "gl_hemicube_test.pbrt", quiet);
    Geometry geometry = buildGeometry(description, quiet);
    ASSERT_EQ(geometry.meshes.size(), 1u);
    const TriangleMesh& mesh = geometry.meshes[0];
    ASSERT_GT(mesh.triangleCount(), 60000u);

    // 300 vertices spread over the mesh, the eye 2^-20 of the extent along the normal (as the
    // sequence renderer places it): the neighbouring triangles pass very close to the eye.
    Bounds3 bounds = geometry.surfaceBounds();
    glm::dvec3 size = bounds.upper - bounds.lower;
    const double offset = std::ldexp(std::max({size.x, size.y, size.z}), -20);
    std::vector<glm::dvec3> normals = vertexNormals(mesh);
    // The bunny's winding points its normals inwards: look outwards (as orientation "auto").
    const glm::dvec3 middle = 0.5 * (bounds.lower + bounds.upper);
    double outwards = 0;
    for (size_t v = 0; v < normals.size(); ++v)
        outwards += glm::dot(normals[v], glm::dvec3(mesh.positions[v]) - middle);
    if (outwards < 0)
        for (glm::dvec3& n : normals) n = -n;
    std::vector<Mat4> frames;
    const size_t step = mesh.positions.size() / 300;
    for (size_t v = 0; v < mesh.positions.size() && frames.size() < 300; v += step) {
        if (glm::length(normals[v]) == 0) continue;
        frames.push_back(frameAt(glm::dvec3(mesh.positions[v]) + offset * normals[v], normals[v]));
    }

    const BunnyCase c = GetParam();
    auto context = mustCreate();
    ASSERT_TRUE(context);
    GlHemicubeRenderer::Options options;
    options.resolution = c.resolution;
    options.global = c.global;
    Rendered culled = render(*context, geometry, options, true, frames);
    Rendered reference = render(*context, geometry, options, false, frames);
    const int faces = c.global ? 6 : 5;
    expectSameMaps(culled, reference, faces, c.resolution);
    EXPECT_GT(blockedTexels(reference), 0);
    // The plain way (each face drawn whole and read back alone; the benchmarks' baseline)
    // gives the same maps but where an edge passes within the rasterizer's sub-pixel snapping
    // of a texel centre: the face's viewport there is at the origin, in the batch at an offset,
    // and the offset is added in float before snapping. Such texels are rare.
    GlHemicubeRenderer::Options plainOptions = options;
    plainOptions.perFaceReadback = true;
    const std::vector<Mat4> some(frames.begin(), frames.begin() + 40);
    Rendered plain = render(*context, geometry, plainOptions, false, some);
    Rendered batched = render(*context, geometry, options, true, some);
    int64_t differ = 0, texels = 0;
    for (size_t k = 0; k < some.size(); ++k)
        for (size_t t = 0; t < plain.maps[k].size(); ++t) {
            differ += plain.maps[k][t] != batched.maps[k][t];
            ++texels;
        }
    EXPECT_LE(differ * 10000, texels) << differ << " of " << texels << " texels differ";
    EXPECT_EQ(plain.trianglesDrawn,
              static_cast<int64_t>(mesh.triangleCount()) * faces * some.size());

    const int64_t all = static_cast<int64_t>(mesh.triangleCount()) * faces * frames.size();
    EXPECT_EQ(reference.trianglesDrawn, all);
    std::cout << "triangles per face: " << culled.trianglesDrawn / (faces * frames.size())
              << " culled, " << reference.trianglesDrawn / (faces * frames.size())
              << " drawing everything\n";
    if (c.global) {
        EXPECT_LT(culled.trianglesDrawn * 3, reference.trianglesDrawn * 2);
    } else {
        EXPECT_LE(culled.trianglesDrawn * 2, reference.trianglesDrawn);
    }
}

INSTANTIATE_TEST_SUITE_P(Frames, GlHemicubeBunnyTest,
                         ::testing::Values(BunnyCase{false, 32}, BunnyCase{false, 16},
                                           BunnyCase{true, 32}, BunnyCase{true, 16}),
                         [](const ::testing::TestParamInfo<BunnyCase>& info) {
                             return std::string(info.param.global ? "Global" : "Local") +
                                    std::to_string(info.param.resolution);
                         });

// ---------------------------------------------------------------------------------------------
// (b) Triangles on the culling boundaries of random frames.

// The faces' axes in world coordinates for a frame with the given axes (as the renderer).
CubeFaceBasis worldFaceBasis(const glm::dvec3 axes[3], CubeFace face) {
    CubeFaceBasis b = cubeFaceBasis(face);
    auto toWorld = [&](const Vec3& v) { return axes[0] * v.x + axes[1] * v.y + axes[2] * v.z; };
    return {toWorld(b.forward), toWorld(b.sAxis), toWorld(b.tAxis)};
}

// Appends triangles near frame `frame`'s eye (in its own axes and in the world's): on and just
// off the four side planes of every face, across and just under the horizon, just behind the
// plane of the eye, and spanning the eye; at scales from 1e-7 to 1 of the scene.
void addProbes(const Mat4& frame, std::mt19937_64& rng, TriangleMesh& mesh) {
    std::uniform_real_distribution<double> unit(0, 1), signedUnit(-1, 1);
    auto logUniform = [&](double lo, double hi) {
        return std::pow(10.0, std::log10(lo) + unit(rng) * (std::log10(hi) - std::log10(lo)));
    };
    // A small offset of either sign, or only positive (wholly on the outer side).
    auto offset = [&](bool outward) {
        double e = logUniform(1e-9, 1e-1);
        return outward || unit(rng) < 0.5 ? e : -e;
    };
    const glm::dvec3 eye(frame[3]);
    auto add = [&](const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c) {
        uint32_t base = static_cast<uint32_t>(mesh.positions.size());
        for (const glm::dvec3& p : {a, b, c}) mesh.positions.push_back(glm::vec3(eye + p));
        for (uint32_t k = 0; k < 3; ++k) mesh.indices.push_back(base + k);
    };
    // Tiny triangles just outside a plane through the eye (unit outward normal), less than
    // about 1e-5 from the eye: there the float error of the GL's clip coordinates (a few
    // 2^-24 of |eye|, about 1 here) is a sizeable fraction of the distance, and only the
    // spheres' float padding keeps the culling exact.
    auto addNearEye = [&](const glm::dvec3& alongPlane, const glm::dvec3& normal) {
        const double distance = logUniform(1e-7, 1e-5);
        const double size = distance * logUniform(0.02, 0.3);
        const glm::dvec3 centre =
            distance * glm::normalize(alongPlane) + size * logUniform(0.5, 3) * normal;
        add(centre + size * randomUnit(rng), centre + size * randomUnit(rng),
            centre + size * randomUnit(rng));
    };
    const glm::dvec3 local[3] = {glm::dvec3(frame[0]), glm::dvec3(frame[1]), glm::dvec3(frame[2])};
    const glm::dvec3 world[3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    for (const glm::dvec3* axes : {local, world}) {
        for (CubeFace face : kAllCubeFaces) {
            const CubeFaceBasis f = worldFaceBasis(axes, face);
            // Side planes: fw.d = +-s.d and fw.d = +-t.d, the points pushed off by small amounts
            // (all outward for half of them).
            for (int plane = 0; plane < 4; ++plane) {
                const glm::dvec3 across = plane < 2 ? f.sAxis : f.tAxis;
                const glm::dvec3 along = plane < 2 ? f.tAxis : f.sAxis;
                const double sign = plane % 2 ? -1 : 1;
                const glm::dvec3 normal = glm::normalize(sign * across - f.forward);  // outward
                for (int n = 0; n < 2; ++n) {
                    const double scale = logUniform(1e-7, 1);
                    const bool outward = n == 0;
                    glm::dvec3 p[3];
                    for (glm::dvec3& q : p)
                        q = scale * (logUniform(0.1, 2) *
                                         (f.forward + sign * across + signedUnit(rng) * along) +
                                     offset(outward) * normal);
                    add(p[0], p[1], p[2]);
                }
                for (int n = 0; n < 4; ++n)
                    addNearEye(f.forward + sign * across + 0.95 * signedUnit(rng) * along, normal);
                addNearEye(signedUnit(rng) * f.sAxis + signedUnit(rng) * f.tAxis, -f.forward);
            }
        }
        for (int n = 0; n < 8; ++n) {
            const double angle = 2 * M_PI * unit(rng);
            addNearEye(std::cos(angle) * axes[0] + std::sin(angle) * axes[1], -axes[2]);
        }
        // The horizon of a local frame (the world's z = 0 plane for world axes): just under it,
        // and across it.
        for (int n = 0; n < 4; ++n) {
            const double scale = logUniform(1e-7, 1);
            glm::dvec3 p[3];
            for (glm::dvec3& q : p) {
                const double angle = 2 * M_PI * unit(rng);
                q = scale * (std::cos(angle) * axes[0] + std::sin(angle) * axes[1] -
                             std::abs(offset(true)) * axes[2] * (n < 2 ? 1.0 : signedUnit(rng)));
            }
            add(p[0], p[1], p[2]);
        }
        // Just behind the eye along each face's axis, and spanning the plane of the eye.
        for (CubeFace face : kAllCubeFaces) {
            const CubeFaceBasis f = worldFaceBasis(axes, face);
            const double scale = logUniform(1e-7, 1);
            glm::dvec3 p[3], q[3];
            for (int k = 0; k < 3; ++k) {
                const glm::dvec3 side =
                    2 * signedUnit(rng) * f.sAxis + 2 * signedUnit(rng) * f.tAxis;
                p[k] = scale * (side - logUniform(1e-9, 1e-2) * f.forward);
                q[k] = scale * (side + signedUnit(rng) * f.forward);
            }
            add(p[0], p[1], p[2]);
            add(q[0], q[1], q[2]);
        }
    }
}

struct ProbeCase {
    bool global;
    int resolution;
    int meshletVertices, meshletTriangles;  // 3, 4: one triangle per meshlet
};

void PrintTo(const ProbeCase& c, std::ostream* os) {
    *os << (c.global ? "global" : "local") << " R=" << c.resolution << ", meshlets of "
        << c.meshletVertices << " vertices and " << c.meshletTriangles << " triangles";
}

class GlHemicubeProbeTest : public ::testing::TestWithParam<ProbeCase> {};

TEST_P(GlHemicubeProbeTest, TrianglesOnTheCullingBoundariesKeepTheMaps) {
    const ProbeCase c = GetParam();
    std::mt19937_64 rng(20240617 + c.resolution + 7 * c.global + c.meshletVertices);
    std::uniform_real_distribution<double> box(-1, 1);
    std::vector<Mat4> frames;
    for (int k = 0; k < 128; ++k)
        frames.push_back(frameAt(glm::dvec3(box(rng), box(rng), box(rng)), randomUnit(rng)));
    // Probes near the first 96 eyes; all frames also see everyone else's, and scattered
    // triangles of every size.
    Geometry geometry;
    geometry.meshes.emplace_back();
    TriangleMesh& mesh = geometry.meshes.back();
    for (int k = 0; k < 96; ++k) addProbes(frames[k], rng, mesh);
    std::uniform_real_distribution<double> unit(0, 1);
    for (int n = 0; n < 3000; ++n) {
        glm::dvec3 centre(1.5 * box(rng), 1.5 * box(rng), 1.5 * box(rng));
        double size = std::pow(10.0, -3 + 3 * unit(rng));
        uint32_t base = static_cast<uint32_t>(mesh.positions.size());
        for (int k = 0; k < 3; ++k) {
            mesh.positions.push_back(glm::vec3(centre + size * randomUnit(rng)));
            mesh.indices.push_back(base + k);
        }
    }
    mesh.sourceVertexCount = mesh.positions.size();

    auto context = mustCreate();
    ASSERT_TRUE(context);
    GlHemicubeRenderer::Options options;
    options.resolution = c.resolution;
    options.global = c.global;
    options.meshletVertices = c.meshletVertices;
    options.meshletTriangles = c.meshletTriangles;
    Rendered culled = render(*context, geometry, options, true, frames);
    Rendered reference = render(*context, geometry, options, false, frames);
    expectSameMaps(culled, reference, c.global ? 6 : 5, c.resolution);
    EXPECT_GT(blockedTexels(reference), 0);
    EXPECT_LT(culled.trianglesDrawn, reference.trianglesDrawn);
    // Below the horizon is 0 by definition, even where llvmpipe writes past the scissor for a
    // triangle within a float ulp of the eye (these probes have some).
    if (!c.global) {
        EXPECT_EQ(blockedBelowHorizon(reference, c.resolution), 0);
    }
}

INSTANTIATE_TEST_SUITE_P(Frames, GlHemicubeProbeTest,
                         ::testing::Values(ProbeCase{false, 32, 3, 4}, ProbeCase{true, 32, 3, 4},
                                           ProbeCase{false, 8, 3, 4}, ProbeCase{true, 8, 3, 4},
                                           ProbeCase{false, 32, 64, 124},
                                           ProbeCase{true, 32, 64, 124}),
                         [](const ::testing::TestParamInfo<ProbeCase>& info) {
                             const ProbeCase& c = info.param;
                             return std::string(c.global ? "Global" : "Local") +
                                    std::to_string(c.resolution) + "Meshlets" +
                                    std::to_string(c.meshletVertices) + "v" +
                                    std::to_string(c.meshletTriangles) + "t";
                         });

// Huge and tiny scenes (meshoptimizer clusters in float and overflows on its own near 2^90):
// the same scene at every power-of-two scale is clustered, culled and keeps its maps.
TEST(GlHemicubeCulling, HugeAndTinyScenesAreCulledExactly) {
    auto context = mustCreate();
    ASSERT_TRUE(context);
    for (int exponent : {-90, 0, 90}) {
        const double scale = std::ldexp(1.0, exponent);
        std::mt19937_64 rng(11);
        std::uniform_real_distribution<double> box(-1, 1);
        Geometry geometry;
        geometry.meshes.emplace_back();
        TriangleMesh& mesh = geometry.meshes.back();
        for (int n = 0; n < 2000; ++n) {
            const glm::dvec3 centre(box(rng), box(rng), box(rng));
            for (int k = 0; k < 3; ++k) {
                mesh.positions.push_back(glm::vec3(scale * (centre + 0.05 * randomUnit(rng))));
                mesh.indices.push_back(static_cast<uint32_t>(3 * n + k));
            }
        }
        mesh.sourceVertexCount = mesh.positions.size();
        std::vector<Mat4> frames;
        for (int k = 0; k < 32; ++k)
            frames.push_back(
                frameAt(scale * glm::dvec3(box(rng), box(rng), box(rng)), randomUnit(rng)));
        for (bool global : {false, true}) {
            SCOPED_TRACE("2^" + std::to_string(exponent) + (global ? " global" : " local"));
            GlHemicubeRenderer::Options options;
            options.resolution = 16;
            options.global = global;
            Rendered culled = render(*context, geometry, options, true, frames);
            Rendered reference = render(*context, geometry, options, false, frames);
            expectSameMaps(culled, reference, global ? 6 : 5, 16);
            EXPECT_GT(blockedTexels(reference), 0);
            EXPECT_LT(culled.trianglesDrawn * 2, reference.trianglesDrawn);
        }
        GlHemicubeRenderer::Options options;
        GlHemicubeRenderer renderer(*context, geometry, options);
        EXPECT_LT(renderer.meshletCount(), mesh.triangleCount() / 20);
    }
}

// ---------------------------------------------------------------------------------------------
// (c) One big triangle covering the eye's whole hemisphere.

TEST(GlHemicubeCulling, OneTriangleOverTheWholeHemisphereIsDrawn) {
    auto context = mustCreate();
    ASSERT_TRUE(context);
    std::mt19937_64 rng(7);
    for (int trial = 0; trial < 8; ++trial) {
        const glm::dvec3 eye(trial, -0.5 * trial, 0.25);
        const Mat4 frame = trial == 0 ? Mat4(1.0) : frameAt(eye, randomUnit(rng));
        const glm::dvec3 x(frame[0]), y(frame[1]), z(frame[2]), o(frame[3]);
        // In the plane 1 above the eye (or below it), reaching 5e3 from the axis: every texel
        // centre above the horizon looks into it.
        Geometry above, below;
        for (Geometry* g : {&above, &below}) {
            const double side = g == &above ? 1 : -1;
            g->meshes.emplace_back();
            TriangleMesh& mesh = g->meshes.back();
            for (int k = 0; k < 3; ++k) {
                const double angle = M_PI / 2 + 2 * M_PI * k / 3;
                mesh.positions.push_back(
                    glm::vec3(o + 1e4 * (std::cos(angle) * x + std::sin(angle) * y) + side * z));
                mesh.indices.push_back(static_cast<uint32_t>(k));
            }
            mesh.sourceVertexCount = 3;
        }
        for (int R : {32, 8}) {
            GlHemicubeRenderer::Options options;
            options.resolution = R;
            Rendered culled = render(*context, above, options, true, {frame});
            Rendered reference = render(*context, above, options, false, {frame});
            expectSameMaps(culled, reference, 5, R);
            EXPECT_EQ(culled.trianglesDrawn, 5);
            for (int f = 0; f < 5; ++f) {
                const CubeFace face = *cubeFaceFromIndex(f);
                for (int j = 0; j < R; ++j)
                    for (int i = 0; i < R; ++i)
                        ASSERT_EQ(culled.maps[0][(f * R + j) * R + i],
                                  aboveHorizon(face, i, j, R) ? 1 : 0)
                            << "trial " << trial << " R " << R << " face " << cubeFaceName(face)
                            << " texel (" << i << ", " << j << ")";
            }
            // Under the horizon (its sphere reaches above it): nothing drawn.
            culled = render(*context, below, options, true, {frame});
            reference = render(*context, below, options, false, {frame});
            expectSameMaps(culled, reference, 5, R);
            EXPECT_EQ(blockedTexels(culled), 0);
            // A global cube map around the same eye draws it on every face it can reach.
            options.global = true;
            culled = render(*context, above, options, true, {frame});
            reference = render(*context, above, options, false, {frame});
            expectSameMaps(culled, reference, 6, R);
            EXPECT_GT(blockedTexels(culled), 0);
        }
    }
}

// ---------------------------------------------------------------------------------------------
// The integrators: the 'bool cull' row, and the count in the run's statistics.

TEST(GlHemicubeCulling, IntegratorParameterAndStatistics) {
    bool found = false;
    for (bool fast : {false, true})
        for (const ParamSpec& p : GlHemicubeIntegrator::commonParams(fast))
            if (p.name == "cull") {
                EXPECT_EQ(p.type, "bool");
                EXPECT_EQ(p.defaultValue, "true");
                found = true;
            }
    EXPECT_TRUE(found);

    // A grid of small triangles above the origin and one far below it.
    Geometry geometry;
    geometry.meshes.emplace_back();
    TriangleMesh& mesh = geometry.meshes.back();
    for (float z : {1.0f, -50.0f})
        for (int i = 0; i < 16; ++i)
            for (int j = 0; j < 16; ++j) {
                const uint32_t base = static_cast<uint32_t>(mesh.positions.size());
                const glm::vec3 corner(-4 + 0.5f * i, -4 + 0.5f * j, z);
                mesh.positions.push_back(corner);
                mesh.positions.push_back(corner + glm::vec3(0.4f, 0, 0));
                mesh.positions.push_back(corner + glm::vec3(0, 0.4f, 0));
                for (uint32_t k = 0; k < 3; ++k) mesh.indices.push_back(base + k);
            }
    mesh.sourceVertexCount = mesh.positions.size();
    Scene scene(geometry, nullptr);
    // The integrator renders whole faces: it asks the sampler and camera for nothing.
    struct NoSampler final : Sampler {
        void configure(const ImageGeometry&) override {}
        int blockCount() const override { return 0; }
        void generateBlock(int, int, SampleBlock&) const override { ADD_FAILURE(); }
        int64_t samplesPerFrame() const override { return 0; }
    } sampler;
    struct NoCamera final : Camera {
        void generateRays(const FrameContext&, const SampleBlock&, RayBlock&) const override {
            ADD_FAILURE();
        }
    } camera;
    // Counts the beam samples: one whole face each, five a local frame.
    struct CountingFrame final : FilmFrame {
        int beams = 0;
        void addBlock(const SampleBlock&, const ValueBlock&) override { ADD_FAILURE(); }
        void addBeam(const BeamSample& beam) override {
            EXPECT_EQ(beam.values.size(), 64u);
            ++beams;
        }
        std::vector<std::string> write() override { return {}; }
    };
    const FrameWork work{scene, sampler, camera};
    int64_t drawn[2] = {0, 0};
    for (bool cull : {true, false}) {
        Stats::instance().reset();
        GlHemicubeIntegrator::Settings settings;
        settings.resolution = 8;
        settings.cull = cull;
        GlHemicubeIntegrator integrator(settings);
        EXPECT_FALSE(integrator.scheduling().parallelFrames);
        EXPECT_EQ(integrator.scheduling().batchSize, settings.batch);
        std::vector<FrameContext> frames(3);
        for (int k = 0; k < 3; ++k) frames[k].index = k;
        CountingFrame films[4];
        integrator.renderFrames(work, frames, {&films[0], &films[1], &films[2]});
        integrator.renderFrames(work, {FrameContext{3, 4, Mat4(1.0), ""}}, {&films[3]});
        for (const CountingFrame& f : films) EXPECT_EQ(f.beams, 5);
        // The running total over both batches, set once (not appended) per batch.
        const std::string json = Stats::instance().toJson(0);
        const std::string key = "\"gl_triangles_drawn\": ";
        const size_t at = json.find(key);
        ASSERT_NE(at, std::string::npos) << json;
        EXPECT_EQ(json.find(key, at + 1), std::string::npos) << json;
        drawn[cull ? 0 : 1] = std::stoll(json.substr(at + key.size()));
    }
    // Four local frames at the origin, five faces each: culling drops the triangles below.
    EXPECT_EQ(drawn[1], 4 * 5 * 512);
    EXPECT_LE(drawn[0], 4 * 5 * 256 + 4 * 5 * 124);
    Stats::instance().reset();
}

}  // namespace
}  // namespace pbrt
