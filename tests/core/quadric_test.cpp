// Analytic spheres and disks: ray hits against closed forms, clipping, transforms, bounds and
// the tessellation built beside them.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <random>
#include <utility>

#include <glm/geometric.hpp>
#include <glm/matrix.hpp>

#include "core/geometry/mesh.h"
#include "core/scene/shapes.h"

namespace pbrt {
namespace {

using glm::dvec3;

Param floatParam(const std::string& name, double value) {
    Param p;
    p.type = ParamType::Float;
    p.typeName = "float";
    p.name = name;
    p.numbers = {value};
    return p;
}

ShapeDesc shape(const std::string& type, std::initializer_list<Param> params,
                const Mat4& objectToWorld = Mat4(1.0)) {
    ShapeDesc s;
    s.type = type;
    for (const Param& p : params) s.params.add(p);
    s.objectToWorld = objectToWorld;
    return s;
}

Geometry build(const ShapeDesc& s, const GeometryBuildOptions& options = {}) {
    Geometry g;
    Diagnostics diag;
    ShapeOrigin origin;
    origin.shapeIndex = 7;
    origin.type = s.type;
    appendShape(s, s.objectToWorld, origin, g, diag, nullptr, options);
    return g;
}

Quadric quadricOf(const ShapeDesc& s) {
    Geometry g = build(s);
    EXPECT_EQ(g.quadrics.size(), 1u);
    return g.quadrics.at(0);
}

// t of the nearest hit, or -1.
double hit(const Quadric& q, dvec3 o, dvec3 d, double tMin = 0, double tMax = 1e30) {
    double t = -1;
    if (!q.intersect(o, d, tMin, tMax, &t)) return -1;
    return t;
}

constexpr double kEps = 1e-12;

TEST(QuadricSphere, HitsFromOutsideMatchClosedForm) {
    Quadric q = quadricOf(shape("sphere", {}));
    EXPECT_NEAR(hit(q, {0, 0, -5}, {0, 0, 1}), 4.0, kEps);
    // Off axis: z = -sqrt(1 - 0.36) = -0.8.
    EXPECT_NEAR(hit(q, {0.6, 0, -5}, {0, 0, 1}), 4.2, kEps);
    // t is in units of the given (unnormalized) direction.
    EXPECT_NEAR(hit(q, {0.6, 0, -5}, {0, 0, 2}), 2.1, kEps);
    Quadric big = quadricOf(shape("sphere", {floatParam("radius", 3)}));
    EXPECT_NEAR(hit(big, {10, 0, 0}, {-1, 0, 0}), 7.0, kEps);
}

TEST(QuadricSphere, RespectsTheRayInterval) {
    Quadric q = quadricOf(shape("sphere", {}));
    EXPECT_NEAR(hit(q, {0.6, 0, -5}, {0, 0, 1}, 4.5), 5.8, kEps);  // first root before tMin
    EXPECT_LT(hit(q, {0.6, 0, -5}, {0, 0, 1}, 0, 4.1), 0);         // tMax before both roots
    EXPECT_NEAR(hit(q, {0.6, 0, -5}, {0, 0, 1}, 0, 4.3), 4.2, kEps);
    EXPECT_LT(hit(q, {0.6, 0, -5}, {0, 0, 1}, 5.9), 0);  // both roots before tMin
    EXPECT_LT(hit(q, {0, 0, -5}, {0, 0, -1}), 0);        // sphere behind the ray
}

TEST(QuadricSphere, RaysFromInside) {
    Quadric q = quadricOf(shape("sphere", {floatParam("radius", 2)}));
    std::mt19937 rng(1);
    std::normal_distribution<double> normal;
    for (int i = 0; i < 100; ++i) {
        dvec3 d(normal(rng), normal(rng), normal(rng));
        d = glm::normalize(d);
        EXPECT_NEAR(hit(q, {0, 0, 0}, d), 2.0, 1e-12);
    }
    EXPECT_NEAR(hit(q, {0.5, 0, 0}, {1, 0, 0}), 1.5, kEps);
    EXPECT_NEAR(hit(q, {0.5, 0, 0}, {-1, 0, 0}), 2.5, kEps);
    // From a point on the surface, outwards, nothing but the surface itself at t = 0.
    EXPECT_LT(hit(q, {2, 0, 0}, {1, 0, 0}, 1e-9), 0);
    EXPECT_NEAR(hit(q, {2, 0, 0}, {-1, 0, 0}, 1e-9), 4.0, kEps);
}

TEST(QuadricSphere, TangentAndMissingRays) {
    Quadric q = quadricOf(shape("sphere", {}));
    EXPECT_NEAR(hit(q, {1, 0, -5}, {0, 0, 1}), 5.0, 1e-9);  // grazes at (1, 0, 0)
    EXPECT_LT(hit(q, {1 + 1e-9, 0, -5}, {0, 0, 1}), 0);
    EXPECT_LT(hit(q, {0, 1.0000001, -5}, {0, 0, 1}), 0);
    EXPECT_LT(hit(q, {2, 0, -5}, {0, 0, 1}), 0);
    EXPECT_LT(hit(q, {0, 0, -5}, {0, 0, 0}), 0);  // zero direction
    // A distant origin: the discriminant form keeps the hit accurate.
    EXPECT_NEAR(hit(q, {0, 0.6, -1e7}, {0, 0, 1}), 1e7 - 0.8, 1e-6);
}

TEST(QuadricSphere, ZClippingChecksBothRoots) {
    Quadric top = quadricOf(shape("sphere", {floatParam("zmax", 0.5)}));
    EXPECT_NEAR(hit(top, {0, 0, -5}, {0, 0, 1}), 4.0, kEps);  // bottom cap is there
    EXPECT_NEAR(hit(top, {0, 0, 5}, {0, 0, -1}), 6.0, kEps);  // top cut away: inside, far side
    EXPECT_LT(hit(top, {-5, 0, 0.8}, {1, 0, 0}), 0);          // both roots above zmax
    Quadric band = quadricOf(shape("sphere", {floatParam("zmin", -0.5), floatParam("zmax", 0.5)}));
    EXPECT_NEAR(hit(band, {-5, 0, 0}, {1, 0, 0}), 4.0, kEps);
    EXPECT_LT(hit(band, {0, 0, -5}, {0, 0, 1}), 0);  // through both open caps
    // zmin > zmax are swapped; beyond the radius they are clipped.
    Quadric swapped =
        quadricOf(shape("sphere", {floatParam("zmin", 0.5), floatParam("zmax", -0.5)}));
    EXPECT_DOUBLE_EQ(swapped.zMin, -0.5);
    EXPECT_DOUBLE_EQ(swapped.zMax, 0.5);
    Quadric clipped = quadricOf(shape("sphere", {floatParam("zmin", -7), floatParam("zmax", 9)}));
    EXPECT_DOUBLE_EQ(clipped.zMin, -1);
    EXPECT_DOUBLE_EQ(clipped.zMax, 1);
}

TEST(QuadricSphere, PhiMaxClipping) {
    Quadric q = quadricOf(shape("sphere", {floatParam("phimax", 90)}));
    EXPECT_NEAR(q.phiMax, M_PI / 2, 1e-15);
    // First root at phi = 300 degrees (cut away), second at 60 degrees.
    EXPECT_NEAR(hit(q, {0.5, -5, 0}, {0, 1, 0}), 5 + std::sqrt(0.75), kEps);
    // Both roots at phi = 240 and 120 degrees.
    EXPECT_LT(hit(q, {-0.5, -5, 0}, {0, 1, 0}), 0);
    // The poles (x = y = 0) count as phi = 0 and are kept.
    EXPECT_NEAR(hit(q, {0, 0, 5}, {0, 0, -1}), 4.0, kEps);
}

TEST(QuadricSphere, TransformedSpheres) {
    // Translated and uniformly scaled.
    Quadric a =
        quadricOf(shape("sphere", {}, translateMatrix({10, 0, 0}) * scaleMatrix({2, 2, 2})));
    EXPECT_NEAR(hit(a, {10, 0, -10}, {0, 0, 1}), 8.0, kEps);
    EXPECT_LT(hit(a, {12.5, 0, -10}, {0, 0, 1}), 0);
    // An ellipsoid.
    Quadric e = quadricOf(shape("sphere", {}, scaleMatrix({1, 1, 3})));
    EXPECT_NEAR(hit(e, {0, 0, -10}, {0, 0, 1}), 7.0, kEps);
    EXPECT_NEAR(hit(e, {-10, 0, 0}, {1, 0, 0}), 9.0, kEps);
    // A hemisphere (object z >= 0) rotated by 90 degrees about x: object +z is world -y.
    Quadric h = quadricOf(shape("sphere", {floatParam("zmin", 0)}, rotateMatrix(90, {1, 0, 0})));
    EXPECT_NEAR(hit(h, {0, 5, 0}, {0, -1, 0}), 6.0, 1e-12);  // near side (y = 1) cut away
    EXPECT_NEAR(hit(h, {0, -5, 0}, {0, 1, 0}), 4.0, 1e-12);
}

TEST(QuadricSphere, HitDistanceIsInvariantUnderTheShapeTransform) {
    const Mat4 m =
        translateMatrix({3, -2, 7}) * rotateMatrix(37, {1, 2, 3}) * scaleMatrix({2, 0.5, 1.5});
    Quadric local =
        quadricOf(shape("sphere", {floatParam("zmin", -0.3), floatParam("phimax", 250)}));
    Quadric world =
        quadricOf(shape("sphere", {floatParam("zmin", -0.3), floatParam("phimax", 250)}, m));
    std::mt19937 rng(2);
    std::uniform_real_distribution<double> u(-1, 1);
    int hits = 0;
    for (int i = 0; i < 2000; ++i) {
        dvec3 o(3 * u(rng), 3 * u(rng), 3 * u(rng));
        dvec3 target(0.9 * u(rng), 0.9 * u(rng), 0.9 * u(rng));
        dvec3 d = target - o;
        double t0 = hit(local, o, d);
        double t1 = hit(world, transformPoint(m, o), transformVector(m, d));
        ASSERT_EQ(t0 < 0, t1 < 0) << "ray " << i;
        if (t0 >= 0) {
            ++hits;
            EXPECT_NEAR(t0, t1, 1e-9 * std::max(1.0, t0));
        }
    }
    EXPECT_GT(hits, 500);
}

TEST(QuadricDisk, HitsAndMisses) {
    Quadric q = quadricOf(shape("disk", {floatParam("height", 1), floatParam("radius", 2)}));
    EXPECT_NEAR(hit(q, {0.5, 0, 5}, {0, 0, -1}), 4.0, kEps);
    EXPECT_NEAR(hit(q, {0.5, 0, -5}, {0, 0, 1}), 6.0, kEps);  // two-sided
    EXPECT_NEAR(hit(q, {0, 0, 0}, {1, 0, 1}), 1.0, kEps);     // slanted: (1, 0, 1)
    EXPECT_LT(hit(q, {2.5, 0, 5}, {0, 0, -1}), 0);            // outside the radius
    EXPECT_LT(hit(q, {0, 0, 1}, {1, 0, 0}), 0);               // in the plane
    EXPECT_LT(hit(q, {0, 0, 0}, {0, 0, -1}), 0);              // away from the plane
    EXPECT_LT(hit(q, {0.5, 0, 5}, {0, 0, -1}, 0, 3.9), 0);
}

TEST(QuadricDisk, HoleAndPhiMax) {
    Quadric ring =
        quadricOf(shape("disk", {floatParam("radius", 2), floatParam("innerradius", 1)}));
    EXPECT_LT(hit(ring, {0.5, 0, 5}, {0, 0, -1}), 0);
    EXPECT_NEAR(hit(ring, {1.5, 0, 5}, {0, 0, -1}), 5.0, kEps);
    EXPECT_NEAR(hit(ring, {0, -1.2, 5}, {0, 0, -1}), 5.0, kEps);
    Quadric quarter = quadricOf(shape("disk", {floatParam("phimax", 90)}));
    EXPECT_NEAR(hit(quarter, {0.5, 0.1, 1}, {0, 0, -1}), 1.0, kEps);
    EXPECT_LT(hit(quarter, {-0.5, 0.1, 1}, {0, 0, -1}), 0);
    EXPECT_LT(hit(quarter, {0.5, -0.1, 1}, {0, 0, -1}), 0);
}

TEST(QuadricDisk, Transformed) {
    // Rotate 90 about x: the disk's normal (object +z) becomes world -y; then translate.
    Quadric q = quadricOf(shape("disk", {floatParam("height", 1), floatParam("radius", 2)},
                                translateMatrix({0, 0, 3}) * rotateMatrix(90, {1, 0, 0})));
    // Object plane z = 1 is world y = -1.
    EXPECT_NEAR(hit(q, {0, 5, 3.5}, {0, -1, 0}), 6.0, 1e-12);
    EXPECT_LT(hit(q, {0, 5, 5.5}, {0, -1, 0}), 0);
    Quadric scaled = quadricOf(shape("disk", {}, scaleMatrix({4, 1, 1})));
    EXPECT_NEAR(hit(scaled, {3.5, 0, 2}, {0, 0, -1}), 2.0, kEps);
    EXPECT_LT(hit(scaled, {3.5, 0.5, 2}, {0, 0, -1}), 0);
}

void expectContainsTessellation(const Geometry& g) {
    ASSERT_EQ(g.quadrics.size(), 1u);
    Bounds3 b = g.quadrics[0].worldBounds();
    ASSERT_FALSE(b.empty());
    for (const glm::vec3& p : g.meshes[0].positions) {
        for (int axis = 0; axis < 3; ++axis) {
            EXPECT_GE(double(p[axis]), b.lower[axis]);
            EXPECT_LE(double(p[axis]), b.upper[axis]);
        }
    }
    Bounds3 all = g.bounds();
    for (int axis = 0; axis < 3; ++axis) {
        EXPECT_LE(all.lower[axis], b.lower[axis]);
        EXPECT_GE(all.upper[axis], b.upper[axis]);
    }
}

TEST(QuadricBounds, ContainTheTessellation) {
    const Mat4 m =
        translateMatrix({3, -2, 7}) * rotateMatrix(37, {1, 2, 3}) * scaleMatrix({2, 0.5, 1.5});
    expectContainsTessellation(build(shape("sphere", {}, m)));
    expectContainsTessellation(build(
        shape("sphere",
              {floatParam("zmin", -0.2), floatParam("zmax", 0.7), floatParam("phimax", 200)}, m)));
    expectContainsTessellation(build(shape("disk", {floatParam("height", 0.3)}, m)));
    expectContainsTessellation(
        build(shape("sphere", {floatParam("radius", 1e-3)}, translateMatrix({1e3, 1e3, 1e3}))));
}

TEST(QuadricBounds, SimpleCases) {
    Bounds3 b = quadricOf(shape("sphere", {floatParam("radius", 2)}, translateMatrix({1, 2, 3})))
                    .worldBounds();
    EXPECT_NEAR(b.lower.x, -1, 1e-5);
    EXPECT_NEAR(b.upper.z, 5, 1e-5);
    Bounds3 hemi = quadricOf(shape("sphere", {floatParam("zmin", 0)})).worldBounds();
    EXPECT_NEAR(hemi.lower.z, 0, 1e-5);
    EXPECT_NEAR(hemi.upper.z, 1, 1e-5);
    Bounds3 disk = quadricOf(shape("disk", {floatParam("height", 2)})).worldBounds();
    EXPECT_NEAR(disk.lower.z, 2, 1e-5);
    EXPECT_NEAR(disk.upper.z, 2, 1e-5);
    EXPECT_NEAR(disk.upper.x, 1, 1e-5);
}

// Undirected edge -> number of triangles using it.
std::map<std::pair<uint32_t, uint32_t>, int> edgeUse(const TriangleMesh& mesh) {
    std::map<std::pair<uint32_t, uint32_t>, int> use;
    for (size_t i = 0; i < mesh.indices.size(); i += 3)
        for (int k = 0; k < 3; ++k) {
            uint32_t a = mesh.indices[i + k], b = mesh.indices[i + (k + 1) % 3];
            ++use[{std::min(a, b), std::max(a, b)}];
        }
    return use;
}

// Every triangle's winding agrees with its vertices' normals.
void expectWindingFollowsNormals(const TriangleMesh& mesh) {
    ASSERT_EQ(mesh.normals.size(), mesh.positions.size());
    for (size_t i = 0; i < mesh.indices.size(); i += 3) {
        glm::dvec3 a(mesh.positions[mesh.indices[i]]), b(mesh.positions[mesh.indices[i + 1]]),
            c(mesh.positions[mesh.indices[i + 2]]);
        glm::dvec3 n = glm::cross(b - a, c - a);
        for (int k = 0; k < 3; ++k)
            EXPECT_GT(glm::dot(n, glm::dvec3(mesh.normals[mesh.indices[i + k]])), 0)
                << "triangle " << i / 3;
    }
}

TEST(QuadricTessellation, FullSphereIsClosedAndOnTheSurface) {
    GeometryBuildOptions options;
    options.sphereRings = 8;
    options.sphereSegments = 12;
    Geometry g =
        build(shape("sphere", {floatParam("radius", 2)}, translateMatrix({1, 0, 0})), options);
    ASSERT_EQ(g.meshes.size(), 1u);
    const TriangleMesh& mesh = g.meshes[0];
    EXPECT_EQ(mesh.analytic, 0);
    EXPECT_EQ(g.quadrics[0].mesh, 0);
    EXPECT_EQ(mesh.sourceVertexCount, 0u);
    EXPECT_EQ(mesh.origin.shapeIndex, 7);
    EXPECT_EQ(g.quadrics[0].origin.type, "sphere");
    EXPECT_EQ(mesh.positions.size(), size_t(7 * 12 + 2));
    EXPECT_EQ(mesh.triangleCount(), size_t(2 * 12 * 7));
    for (auto [edge, count] : edgeUse(mesh)) EXPECT_EQ(count, 2);
    for (const glm::vec3& p : mesh.positions)
        EXPECT_NEAR(glm::length(glm::dvec3(p) - dvec3(1, 0, 0)), 2.0, 1e-6);
    for (size_t i = 0; i < mesh.positions.size(); ++i)
        EXPECT_GT(
            glm::dot(glm::dvec3(mesh.normals[i]), glm::dvec3(mesh.positions[i]) - dvec3(1, 0, 0)),
            0);
    expectWindingFollowsNormals(mesh);
}

TEST(QuadricTessellation, PartialSphereStaysInItsRange) {
    Geometry g = build(shape(
        "sphere", {floatParam("zmin", -0.5), floatParam("zmax", 0.8), floatParam("phimax", 120)}));
    const TriangleMesh& mesh = g.meshes[0];
    ASSERT_GT(mesh.triangleCount(), 0u);
    for (const glm::vec3& p : mesh.positions) {
        EXPECT_GE(p.z, -0.5f - 1e-6f);
        EXPECT_LE(p.z, 0.8f + 1e-6f);
        double phi = std::atan2(p.y, p.x);
        if (phi < -1e-6) phi += 2 * M_PI;
        EXPECT_LE(phi, 2 * M_PI / 3 + 1e-6);
    }
    expectWindingFollowsNormals(mesh);
    // Open: its boundary edges are used once.
    int boundary = 0;
    for (auto [edge, count] : edgeUse(mesh)) {
        EXPECT_LE(count, 2);
        boundary += count == 1;
    }
    EXPECT_GT(boundary, 0);
}

TEST(QuadricTessellation, MirroredAndReversed) {
    Geometry mirrored = build(shape("sphere", {}, scaleMatrix({-1, 1, 1})));
    expectWindingFollowsNormals(mirrored.meshes[0]);
    for (size_t i = 0; i < mirrored.meshes[0].positions.size(); ++i)
        EXPECT_GT(glm::dot(mirrored.meshes[0].normals[i], mirrored.meshes[0].positions[i]), 0);
    ShapeDesc reversed = shape("sphere", {});
    reversed.reverseOrientation = true;
    Geometry inward = build(reversed);
    expectWindingFollowsNormals(inward.meshes[0]);
    for (size_t i = 0; i < inward.meshes[0].positions.size(); ++i)
        EXPECT_LT(glm::dot(inward.meshes[0].normals[i], inward.meshes[0].positions[i]), 0);
    Geometry disk = build(shape("disk", {floatParam("innerradius", 0.5)}, scaleMatrix({1, -1, 1})));
    expectWindingFollowsNormals(disk.meshes[0]);
}

TEST(QuadricTessellation, DiskAndAnnulus) {
    GeometryBuildOptions options;
    options.diskSegments = 16;
    Geometry full = build(shape("disk", {floatParam("height", 2)}), options);
    EXPECT_EQ(full.meshes[0].positions.size(), 17u);
    EXPECT_EQ(full.meshes[0].triangleCount(), 16u);
    for (const glm::vec3& n : full.meshes[0].normals) EXPECT_EQ(n, glm::vec3(0, 0, 1));
    for (const glm::vec3& p : full.meshes[0].positions) EXPECT_EQ(p.z, 2.0f);
    Geometry ring =
        build(shape("disk", {floatParam("innerradius", 0.5), floatParam("phimax", 180)}), options);
    EXPECT_EQ(ring.meshes[0].positions.size(), 18u);  // 9 columns, two rings
    EXPECT_EQ(ring.meshes[0].triangleCount(), 16u);
    for (const glm::vec3& p : ring.meshes[0].positions) {
        double r = glm::length(glm::dvec2(p.x, p.y));
        EXPECT_TRUE(std::abs(r - 0.5) < 1e-6 || std::abs(r - 1) < 1e-6);
        EXPECT_GE(p.y, -1e-6f);
    }
}

// Rays from outside aimed at the centroids of a convex sphere's triangles hit the analytic
// sphere first: the tessellation is inscribed.
TEST(QuadricTessellation, InscribedInTheAnalyticSphere) {
    const Mat4 m = translateMatrix({0.5, 1, -2}) * rotateMatrix(20, {0, 1, 1});
    Geometry g = build(shape("sphere", {floatParam("radius", 1.5)}, m));
    const Quadric& q = g.quadrics[0];
    const TriangleMesh& mesh = g.meshes[0];
    const dvec3 eye(10, 7, 5);
    for (size_t i = 0; i < mesh.indices.size(); i += 3) {
        dvec3 c =
            (dvec3(mesh.positions[mesh.indices[i]]) + dvec3(mesh.positions[mesh.indices[i + 1]]) +
             dvec3(mesh.positions[mesh.indices[i + 2]])) /
            3.0;
        double t = hit(q, eye, c - eye);
        ASSERT_GE(t, 0) << "triangle " << i / 3;
        EXPECT_LE(t, 1.0 + 1e-6);
    }
}

TEST(QuadricErrors, BadParameters) {
    EXPECT_THROW(build(shape("sphere", {floatParam("radius", 0)})), SceneError);
    EXPECT_THROW(build(shape("sphere", {floatParam("radius", -1)})), SceneError);
    EXPECT_THROW(build(shape("sphere", {floatParam("zmin", 2), floatParam("zmax", 3)})),
                 SceneError);
    EXPECT_THROW(build(shape("sphere", {floatParam("phimax", 0)})), SceneError);
    EXPECT_THROW(build(shape("disk", {floatParam("innerradius", 1)})), SceneError);
    EXPECT_THROW(build(shape("disk", {floatParam("innerradius", -0.5)})), SceneError);
    EXPECT_THROW(build(shape("disk", {}, scaleMatrix({1, 0, 1}))), SceneError);  // singular
    try {
        build(shape("sphere", {floatParam("radius", -2)}));
        FAIL();
    } catch (const SceneError& e) {
        EXPECT_NE(e.message().find("radius"), std::string::npos) << e.message();
    }
    // phimax over 360 is clipped, as in pbrt.
    EXPECT_DOUBLE_EQ(quadricOf(shape("disk", {floatParam("phimax", 400)})).phiMax, 2 * M_PI);
}

}  // namespace
}  // namespace pbrt
