// Loop subdivision: topology (closed stays closed, x4 faces, V' = V + E), the limit surface
// (control-vertex limits do not depend on the level; planar stays planar; boundary rules),
// normals, the levels spellings, non-manifold input, errors and the real killeroo.
#include <gtest/gtest.h>

#include "test_scenes.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <random>
#include <sstream>
#include <utility>

#include <glm/geometric.hpp>

#include "core/scene/shapes.h"
#include "support/prerequisites.h"

namespace pbrt {
namespace {

using glm::dvec3;

struct ControlMesh {
    std::vector<dvec3> positions;
    std::vector<uint32_t> indices;
};

Param numbers(const std::string& typeName, const std::string& name, std::vector<double> values) {
    Param p;
    p.type = *parseParamType(typeName);
    p.typeName = typeName;
    p.name = name;
    p.numbers = std::move(values);
    return p;
}

ShapeDesc loopShape(const ControlMesh& mesh, std::vector<Param> extra, const Mat4& m = Mat4(1.0)) {
    std::vector<double> p, idx;
    for (const dvec3& v : mesh.positions) p.insert(p.end(), {v.x, v.y, v.z});
    for (uint32_t i : mesh.indices) idx.push_back(i);
    ShapeDesc s;
    s.type = "loopsubdiv";
    s.params.add(numbers("point3", "P", p));
    s.params.add(numbers("integer", "indices", idx));
    for (Param& e : extra) s.params.add(std::move(e));
    s.objectToWorld = m;
    return s;
}

TriangleMesh subdivide(const ControlMesh& mesh, int levels,
                       std::vector<std::string>* warnings = nullptr, const Mat4& m = Mat4(1.0)) {
    ShapeDesc s = loopShape(mesh, {numbers("integer", "levels", {double(levels)})}, m);
    Geometry g;
    Diagnostics diag([](const std::string&) {});
    ShapeOrigin origin;
    origin.type = "loopsubdiv";
    appendShape(s, m, origin, g, diag, nullptr);
    EXPECT_TRUE(s.params.unused().empty());
    if (warnings) *warnings = diag.warnings();
    EXPECT_EQ(g.meshes.size(), 1u);
    return g.meshes.at(0);
}

// Orients every triangle of a mesh star-shaped about the origin outwards.
void orientOutward(ControlMesh& mesh) {
    for (size_t i = 0; i < mesh.indices.size(); i += 3) {
        const dvec3& a = mesh.positions[mesh.indices[i]];
        const dvec3& b = mesh.positions[mesh.indices[i + 1]];
        const dvec3& c = mesh.positions[mesh.indices[i + 2]];
        if (glm::dot(glm::cross(b - a, c - a), a + b + c) < 0)
            std::swap(mesh.indices[i + 1], mesh.indices[i + 2]);
    }
}

ControlMesh tetrahedron() {
    ControlMesh m{{{1, 1, 1}, {1, -1, -1}, {-1, 1, -1}, {-1, -1, 1}},
                  {0, 1, 2, 0, 1, 3, 0, 2, 3, 1, 2, 3}};
    orientOutward(m);
    return m;
}

ControlMesh octahedron() {
    ControlMesh m{{{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}}, {}};
    for (uint32_t x : {0u, 1u})
        for (uint32_t y : {2u, 3u})
            for (uint32_t z : {4u, 5u}) m.indices.insert(m.indices.end(), {x, y, z});
    orientOutward(m);
    return m;
}

// An n x n grid of vertices on [0, n-1]^2 in z = 0, counter-clockwise seen from +z.
ControlMesh grid(int n) {
    ControlMesh m;
    for (int y = 0; y < n; ++y)
        for (int x = 0; x < n; ++x) m.positions.push_back({double(x), double(y), 0});
    for (int y = 0; y + 1 < n; ++y)
        for (int x = 0; x + 1 < n; ++x) {
            uint32_t a = y * n + x, b = a + 1, c = a + n, d = c + 1;
            m.indices.insert(m.indices.end(), {a, b, d, a, d, c});
        }
    return m;
}

using EdgeUse = std::map<std::pair<uint32_t, uint32_t>, int>;

EdgeUse edgeUse(const std::vector<uint32_t>& indices) {
    EdgeUse use;
    for (size_t i = 0; i < indices.size(); i += 3)
        for (int k = 0; k < 3; ++k) {
            uint32_t a = indices[i + k], b = indices[i + (k + 1) % 3];
            ++use[{std::min(a, b), std::max(a, b)}];
        }
    return use;
}

// The Loop limit position of each control vertex, straight from the control mesh.
std::vector<dvec3> controlLimits(const ControlMesh& mesh) {
    const size_t n = mesh.positions.size();
    std::vector<int> valence(n, 0), boundary(n, 0);
    std::vector<dvec3> sum(n, dvec3(0)), boundarySum(n, dvec3(0));
    for (auto [edge, count] : edgeUse(mesh.indices)) {
        auto [a, b] = edge;
        ++valence[a];
        ++valence[b];
        sum[a] += mesh.positions[b];
        sum[b] += mesh.positions[a];
        if (count == 1) {
            ++boundary[a];
            ++boundary[b];
            boundarySum[a] += mesh.positions[b];
            boundarySum[b] += mesh.positions[a];
        }
    }
    std::vector<dvec3> limits(n);
    for (size_t v = 0; v < n; ++v) {
        if (boundary[v] == 2) {
            limits[v] = (boundarySum[v] + 4.0 * mesh.positions[v]) / 6.0;
        } else {
            double k = valence[v];
            double beta = k == 3 ? 3.0 / 16 : 3.0 / (8 * k);
            double gamma = 1.0 / (k + 3.0 / (8 * beta));
            limits[v] = (1 - k * gamma) * mesh.positions[v] + gamma * sum[v];
        }
    }
    return limits;
}

TEST(LoopSubdiv, ClosedMeshesStayClosedAndCountsFollowTheRules) {
    for (const ControlMesh& control : {tetrahedron(), octahedron()}) {
        size_t vertices = control.positions.size();
        size_t edges = edgeUse(control.indices).size();
        size_t faces = control.indices.size() / 3;
        for (int level = 0; level <= 3; ++level) {
            TriangleMesh m = subdivide(control, level);
            EXPECT_EQ(m.triangleCount(), faces) << "level " << level;
            EXPECT_EQ(m.positions.size(), vertices) << "level " << level;
            EXPECT_EQ(m.sourceVertexCount, control.positions.size());
            EdgeUse use = edgeUse(m.indices);
            for (auto [edge, count] : use) ASSERT_EQ(count, 2) << "level " << level;
            EXPECT_EQ(vertices - use.size() + faces, 2u);  // Euler characteristic of a sphere
            // Next level: V' = V + E, F' = 4 F, E' = 2 E + 3 F.
            vertices += use.size();
            edges = 2 * use.size() + 3 * faces;
            faces *= 4;
        }
        (void)edges;
    }
}

TEST(LoopSubdiv, OctahedronLimitIsSymmetric) {
    // Valence 4: gamma = 1/8 and the neighbours sum to zero, so each vertex goes to v / 2,
    // whatever the level.
    for (int level = 0; level <= 4; ++level) {
        TriangleMesh m = subdivide(octahedron(), level);
        for (size_t i = 0; i < 6; ++i)
            for (int a = 0; a < 3; ++a)
                EXPECT_NEAR(m.positions[i][a], 0.5 * octahedron().positions[i][a], 1e-6)
                    << "level " << level << " vertex " << i;
        // Every vertex inside the octahedron, normals outward; the original vertices' normals
        // are the axes.
        for (size_t i = 0; i < m.positions.size(); ++i) {
            const glm::vec3& p = m.positions[i];
            EXPECT_LE(std::abs(p.x) + std::abs(p.y) + std::abs(p.z), 1.0f + 1e-6f);
            EXPECT_GT(glm::dot(m.normals[i], p), 0);
            EXPECT_NEAR(glm::length(m.normals[i]), 1.0f, 1e-6f);
        }
        for (size_t i = 0; i < 6; ++i)
            for (int a = 0; a < 3; ++a)
                EXPECT_NEAR(m.normals[i][a], octahedron().positions[i][a], 1e-6);
        if (level >= 1) {
            // The 12 first-level edge vertices are equivalent under the octahedral group.
            const double r = glm::length(glm::dvec3(m.positions[6]));
            for (size_t i = 6; i < 18; ++i)
                EXPECT_NEAR(glm::length(glm::dvec3(m.positions[i])), r, 1e-6) << i;
        }
    }
}

TEST(LoopSubdiv, ControlVertexLimitsDoNotDependOnTheLevel) {
    ControlMesh control = octahedron();
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> jitter(-0.15, 0.15);
    for (dvec3& p : control.positions) p += dvec3(jitter(rng), jitter(rng), jitter(rng));
    ControlMesh open = grid(4);
    for (dvec3& p : open.positions) p.z = jitter(rng);
    for (const ControlMesh& mesh : {control, open, tetrahedron()}) {
        std::vector<dvec3> expected = controlLimits(mesh);
        for (int level = 0; level <= 3; ++level) {
            TriangleMesh m = subdivide(mesh, level);
            for (size_t i = 0; i < expected.size(); ++i)
                for (int a = 0; a < 3; ++a)
                    EXPECT_NEAR(m.positions[i][a], expected[i][a], 1e-5)
                        << "level " << level << " vertex " << i;
        }
    }
}

TEST(LoopSubdiv, PlanarGridStaysPlanarAndKeepsItsBoundary) {
    const ControlMesh control = grid(3);
    for (int level = 1; level <= 3; ++level) {
        TriangleMesh m = subdivide(control, level);
        for (size_t i = 0; i < m.positions.size(); ++i) {
            const glm::vec3& p = m.positions[i];
            EXPECT_EQ(p.z, 0.0f);
            EXPECT_GE(p.x, 0.0f);
            EXPECT_LE(p.x, 2.0f);
            EXPECT_GE(p.y, 0.0f);
            EXPECT_LE(p.y, 2.0f);
            EXPECT_NEAR(m.normals[i].z, 1.0f, 1e-6f) << i;
        }
        // One boundary loop of 8 * 2^level edges; every boundary vertex on two of them.
        std::map<uint32_t, int> boundaryDegree;
        size_t boundaryEdges = 0;
        for (auto [edge, count] : edgeUse(m.indices)) {
            ASSERT_LE(count, 2);
            if (count == 1) {
                ++boundaryEdges;
                ++boundaryDegree[edge.first];
                ++boundaryDegree[edge.second];
            }
        }
        EXPECT_EQ(boundaryEdges, size_t(8) << level);
        for (auto [v, degree] : boundaryDegree) EXPECT_EQ(degree, 2);
        // Mid-side control vertices stay on their straight sides; corners are cut:
        // ((1,0) + 4 (0,0) + (0,1)) / 6.
        EXPECT_EQ(m.positions[1], glm::vec3(1, 0, 0));
        EXPECT_EQ(m.positions[3], glm::vec3(0, 1, 0));
        EXPECT_NEAR(m.positions[0].x, 1.0f / 6, 1e-6f);
        EXPECT_NEAR(m.positions[0].y, 1.0f / 6, 1e-6f);
        EXPECT_NEAR(m.positions[4].x, 1.0f, 1e-6f);  // the regular centre stays
        EXPECT_NEAR(m.positions[4].y, 1.0f, 1e-6f);
    }
}

TEST(LoopSubdiv, NormalsFollowTheWinding) {
    ControlMesh inward = octahedron();
    for (size_t i = 0; i < inward.indices.size(); i += 3)
        std::swap(inward.indices[i + 1], inward.indices[i + 2]);
    TriangleMesh m = subdivide(inward, 2);
    for (size_t i = 0; i < m.positions.size(); ++i)
        EXPECT_LT(glm::dot(m.normals[i], m.positions[i]), 0);
    TriangleMesh open = subdivide(grid(3), 2, nullptr, scaleMatrix({1, 1, -1}));
    for (const glm::vec3& n : open.normals) EXPECT_NEAR(n.z, -1.0f, 1e-6f);
}

// A half-disk fan around vertex 0 (a boundary vertex of valence `spokes` + 1), lifted into a
// paraboloid so that the normals are not trivial.
ControlMesh fan(int spokes) {
    ControlMesh m{{{0, 0, 0}}, {}};
    for (int i = 0; i <= spokes; ++i) {
        double a = M_PI * i / spokes;
        m.positions.push_back({std::cos(a), std::sin(a), 0.3 + 0.1 * i});
    }
    for (int i = 0; i < spokes; ++i)
        m.indices.insert(m.indices.end(), {0u, uint32_t(i + 1), uint32_t(i + 2)});
    return m;
}

// Tangent masks must not depend on where the mesh is: boundary vertices of every valence
// (corner 2, 3, regular 4, fans of 5 to 8), interior ones of irregular valence.
TEST(LoopSubdiv, NormalsDoNotDependOnPosition) {
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> jitter(-0.3, 0.3);
    ControlMesh bumpy = grid(4);
    for (dvec3& p : bumpy.positions) p.z = jitter(rng);
    std::vector<ControlMesh> meshes = {bumpy, fan(1), fan(2), fan(3), fan(4), fan(5), fan(7)};
    ControlMesh closed = octahedron();
    for (dvec3& p : closed.positions) p += dvec3(jitter(rng), jitter(rng), jitter(rng));
    meshes.push_back(closed);
    const Mat4 far = translateMatrix({100, -50, 30});
    for (size_t k = 0; k < meshes.size(); ++k) {
        ControlMesh moved = meshes[k];
        for (dvec3& p : moved.positions) p = transformPoint(far, p);
        for (int level : {0, 1}) {
            TriangleMesh a = subdivide(meshes[k], level);
            TriangleMesh b = subdivide(moved, level);
            for (size_t i = 0; i < a.normals.size(); ++i)
                for (int c = 0; c < 3; ++c)
                    EXPECT_NEAR(a.normals[i][c], b.normals[i][c], 2e-4)
                        << "mesh " << k << " level " << level << " vertex " << i;
        }
    }
    // A planar fan's normals are the plane's.
    ControlMesh flat = fan(6);
    for (dvec3& p : flat.positions) p.z = 0;
    for (const glm::vec3& n : subdivide(flat, 0).normals) EXPECT_NEAR(n.z, 1.0f, 1e-6f);
}

TEST(LoopSubdiv, TransformIsAppliedToTheLimitSurface) {
    const Mat4 m =
        translateMatrix({1, 2, 3}) * rotateMatrix(30, {0, 1, 0}) * scaleMatrix({2, 1, 1});
    TriangleMesh local = subdivide(tetrahedron(), 2);
    TriangleMesh world = subdivide(tetrahedron(), 2, nullptr, m);
    ASSERT_EQ(local.positions.size(), world.positions.size());
    EXPECT_EQ(local.indices, world.indices);
    for (size_t i = 0; i < local.positions.size(); ++i) {
        glm::dvec3 expected = transformPoint(m, glm::dvec3(local.positions[i]));
        for (int a = 0; a < 3; ++a) EXPECT_NEAR(world.positions[i][a], expected[a], 1e-5);
        glm::dvec3 n =
            glm::normalize(transformNormal(glm::inverse(m), glm::dvec3(local.normals[i])));
        for (int a = 0; a < 3; ++a) EXPECT_NEAR(world.normals[i][a], n[a], 1e-5);
    }
}

TEST(LoopSubdiv, LevelsSpellingsAndDefault) {
    auto faces = [](std::vector<Param> extra) {
        ShapeDesc s = loopShape(tetrahedron(), std::move(extra));
        Geometry g;
        Diagnostics diag([](const std::string&) {});
        appendShape(s, Mat4(1.0), ShapeOrigin(), g, diag, nullptr);
        EXPECT_TRUE(s.params.unused().empty());
        return g.meshes.at(0).triangleCount();
    };
    EXPECT_EQ(faces({}), 4u * 64);  // default 3 levels
    EXPECT_EQ(faces({numbers("integer", "nlevels", {1})}), 16u);
    EXPECT_EQ(faces({numbers("integer", "levels", {2})}), 64u);
    EXPECT_EQ(faces({numbers("integer", "levels", {0}), numbers("integer", "nlevels", {2})}), 4u);
}

TEST(LoopSubdiv, NonManifoldEdgeFallsBackToTheControlMesh) {
    // Three triangles on edge (0, 1).
    ControlMesh fin{{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}},
                    {0, 1, 2, 1, 0, 3, 0, 1, 4}};
    std::vector<std::string> warnings;
    TriangleMesh m = subdivide(fin, 2, &warnings);
    ASSERT_EQ(warnings.size(), 1u);
    EXPECT_NE(warnings[0].find("edge (0, 1) is shared by 3 triangles"), std::string::npos)
        << warnings[0];
    EXPECT_EQ(m.indices, fin.indices);
    EXPECT_EQ(m.positions.size(), 5u);
    EXPECT_EQ(m.sourceVertexCount, 5u);
}

TEST(LoopSubdiv, OddInputStillGivesFiniteOutput) {
    // Two tetrahedra sharing only a vertex (a non-manifold vertex with no boundary), an
    // unreferenced vertex, and a bow tie (two fans meeting at a vertex, four boundary edges).
    ControlMesh a = tetrahedron();
    ControlMesh twin = a;
    for (dvec3& p : twin.positions) p = dvec3(2, 2, 2) - p;  // shares vertex 0 = (1, 1, 1)
    ControlMesh both = a;
    both.positions.push_back({9, 9, 9});  // vertex 4, unreferenced
    for (size_t i = 1; i < 4; ++i) both.positions.push_back(twin.positions[i]);
    auto remap = [](uint32_t v) { return v == 0 ? 0u : v + 4; };
    for (uint32_t v : twin.indices) both.indices.push_back(remap(v));
    ControlMesh bowtie{{{0, 0, 0}, {1, 1, 0}, {-1, 1, 0}, {1, -1, 0}, {-1, -1, 0}},
                       {0, 1, 2, 0, 4, 3}};
    for (const ControlMesh& mesh : {both, bowtie}) {
        TriangleMesh m = subdivide(mesh, 2);
        for (size_t i = 0; i < m.positions.size(); ++i) {
            for (int k = 0; k < 3; ++k) {
                EXPECT_TRUE(std::isfinite(m.positions[i][k]));
                EXPECT_TRUE(std::isfinite(m.normals[i][k]));
            }
            EXPECT_NEAR(glm::length(m.normals[i]), 1.0f, 1e-5f);
        }
    }
    // The bow tie's centre has two fans: kept where it is.
    EXPECT_EQ(subdivide(bowtie, 2).positions[0], glm::vec3(0, 0, 0));
}

TEST(LoopSubdiv, Errors) {
    auto fails = [](ControlMesh mesh, const char* fragment, std::vector<Param> extra = {}) {
        ShapeDesc s = loopShape(mesh, std::move(extra));
        Geometry g;
        Diagnostics diag([](const std::string&) {});
        try {
            appendShape(s, Mat4(1.0), ShapeOrigin(), g, diag, nullptr);
            ADD_FAILURE() << "no error for " << fragment;
        } catch (const SceneError& e) {
            EXPECT_NE(e.message().find(fragment), std::string::npos) << e.message();
        }
    };
    ControlMesh t = tetrahedron();
    ControlMesh bad = t;
    bad.indices[4] = 4;
    fails(bad, "entry 4 is 4");
    bad.indices.pop_back();
    fails(bad, "not a multiple of 3");
    bad = t;
    bad.indices[2] = bad.indices[1];
    fails(bad, "uses a vertex twice");
    fails(t, "must be >= 0", {numbers("integer", "levels", {-1})});
    fails(t, "would make more than", {numbers("integer", "levels", {20})});
    ShapeDesc noP;
    noP.type = "loopsubdiv";
    noP.params.add(numbers("integer", "indices", {0, 1, 2}));
    Geometry g;
    Diagnostics diag([](const std::string&) {});
    EXPECT_THROW(appendShape(noP, Mat4(1.0), ShapeOrigin(), g, diag, nullptr), SceneError);
}

// ---- the real killeroo ----

TEST(LoopSubdivRealScenes, Killeroo) {
    const std::string path =
        std::string(PBRT_SHARED_SCENES_DIR) + "/pbrt-v2/geometry/killeroo.pbrt";
    std::ifstream in(path);
    if (!in) PBRT_SKIP_OR_FAIL("no " << path);
    ControlMesh control;
    std::vector<double> p = testing::firstShapeNumbers(path, "P");
    for (size_t i = 0; i + 2 < p.size(); i += 3)
        control.positions.push_back({p[i], p[i + 1], p[i + 2]});
    for (double v : testing::firstShapeNumbers(path, "indices"))
        control.indices.push_back(uint32_t(v));
    ASSERT_GT(control.positions.size(), 1000u);
    const EdgeUse use = edgeUse(control.indices);
    size_t boundary = 0;
    for (auto [edge, count] : use) boundary += count == 1;
    for (int level : {1, 3}) {
        const auto t0 = std::chrono::steady_clock::now();
        std::vector<std::string> warnings;
        TriangleMesh m = subdivide(control, level, &warnings);
        const double ms =
            std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0)
                .count();
        EXPECT_TRUE(warnings.empty());
        EXPECT_EQ(m.triangleCount(), control.indices.size() / 3 << (2 * level));
        EXPECT_EQ(m.sourceVertexCount, control.positions.size());
        if (level == 1) {
            EXPECT_EQ(m.positions.size(), control.positions.size() + use.size());
        }
        std::printf(
            "[ killeroo ] %zu control vertices (%zu boundary edges), level %d: %zu vertices, "
            "%zu triangles in %.1f ms\n",
            control.positions.size(), boundary, level, m.positions.size(), m.triangleCount(), ms);
        RecordProperty("killeroo_level" + std::to_string(level) + "_ms", std::to_string(ms));
        // Limit normals agree with the subdivided triangles around each vertex.
        std::vector<dvec3> faceNormal(m.positions.size(), dvec3(0));
        for (size_t i = 0; i < m.indices.size(); i += 3) {
            dvec3 a(m.positions[m.indices[i]]), b(m.positions[m.indices[i + 1]]),
                c(m.positions[m.indices[i + 2]]);
            for (int k = 0; k < 3; ++k) faceNormal[m.indices[i + k]] += glm::cross(b - a, c - a);
        }
        double sumDot = 0, minDot = 1;
        for (size_t i = 0; i < m.positions.size(); ++i) {
            double d = glm::dot(glm::normalize(faceNormal[i]), dvec3(m.normals[i]));
            sumDot += d;
            minDot = std::min(minDot, d);
        }
        std::printf("[ killeroo ] level %d: normals vs face normals: mean cos %.6f, min cos %.4f\n",
                    level, sumDot / m.positions.size(), minDot);
        EXPECT_GT(sumDot / m.positions.size(), level == 1 ? 0.997 : 0.9995);
        EXPECT_GT(minDot, 0.0);
        // The first vertices are the control vertices' limits: close to them.
        Bounds3 b;
        for (const dvec3& v : control.positions) b.extend(v);
        const double size = glm::length(b.upper - b.lower);
        for (size_t i = 0; i < control.positions.size(); ++i)
            ASSERT_LT(glm::length(glm::dvec3(m.positions[i]) - control.positions[i]), 0.05 * size);
    }
}

}  // namespace
}  // namespace pbrt
