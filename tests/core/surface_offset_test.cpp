// The rule for frames on surfaces (core/geometry/surface_offset.h): point-triangle distances
// against a brute-force search, the float-aware offset, and which points lie near triangles and
// quadrics.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include <glm/geometric.hpp>

#include "core/geometry/surface_offset.h"

namespace pbrt {
namespace {

// The smallest distance from p to a dense sampling of the triangle (barycentric grid): an upper
// bound on the true distance, within the grid's spacing of it.
double sampledDistance(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c, int n) {
    double best = 1e300;
    for (int i = 0; i <= n; ++i)
        for (int j = 0; i + j <= n; ++j) {
            const double u = double(i) / n, v = double(j) / n;
            best = std::min(best, glm::length(p - (a + u * (b - a) + v * (c - a))));
        }
    return best;
}

TEST(SurfaceOffset, PointTriangleDistanceAgreesWithSampling) {
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> uniform(-1, 1);
    auto point = [&] { return Vec3(uniform(rng), uniform(rng), uniform(rng)); };
    for (int k = 0; k < 300; ++k) {
        const Vec3 a = point(), b = point(), c = point(), p = 2.0 * point();
        const double exact = pointTriangleDistance(p, a, b, c);
        const double sampled = sampledDistance(p, a, b, c, 200);
        // The sampled distance is never below the exact one, and within the grid's spacing.
        EXPECT_LE(exact, sampled + 1e-12) << k;
        EXPECT_GE(exact, sampled - 2.0 * 4 / 200) << k;
    }
    // Points on the triangle: distance 0; above its interior: the height.
    const Vec3 a(0, 0, 0), b(1, 0, 0), c(0, 1, 0);
    EXPECT_EQ(pointTriangleDistance(Vec3(0.25, 0.25, 0), a, b, c), 0.0);
    EXPECT_EQ(pointTriangleDistance(a, a, b, c), 0.0);
    EXPECT_DOUBLE_EQ(pointTriangleDistance(Vec3(0.25, 0.25, 0.5), a, b, c), 0.5);
    // Degenerate triangles: the distance to their segment or point.
    EXPECT_DOUBLE_EQ(pointTriangleDistance(Vec3(0.5, 1, 0), a, b, Vec3(2, 0, 0)), 1.0);
    EXPECT_DOUBLE_EQ(pointTriangleDistance(Vec3(0, 0, 3), a, a, a), 3.0);
}

// The offset point rounds to a float beyond p in every coordinate the offset moves, even where
// the offset is far below a float spacing; exactly scaled by powers of two.
TEST(SurfaceOffset, OffsetLeavesTheFloatOfThePoint) {
    const Vec3 p(1.0, -3.0, 0.0);
    const Vec3 offset(1e-12, -1e-12, 1e-6);
    const Vec3 q = offsetOffFloat(p, offset);
    EXPECT_GT(static_cast<double>(static_cast<float>(q.x)), p.x);
    EXPECT_LT(static_cast<double>(static_cast<float>(q.y)), p.y);
    EXPECT_EQ(q.z, 1e-6);
    const Vec3 scaled = offsetOffFloat(p * 1024.0, offset * 1024.0);
    EXPECT_EQ(scaled, q * 1024.0);
    // A point that is no float: the offset still leaves the float nearest above it.
    const Vec3 r(0.1, 0, 0);
    const Vec3 s = offsetOffFloat(r, Vec3(1e-12, 0, 0));
    EXPECT_GT(static_cast<double>(static_cast<float>(s.x)), r.x);
    EXPECT_EQ(s.y, 0.0);
}

TEST(SurfaceOffset, ProximityOfTrianglesAndQuadrics) {
    Geometry g;
    TriangleMesh quad;
    quad.positions = {{-1, -1, 0}, {1, -1, 0}, {1, 1, 0}, {-1, 1, 0}};
    quad.indices = {0, 1, 2, 0, 2, 3};
    g.meshes.push_back(quad);
    Quadric sphere;
    sphere.radius = 0.5;
    sphere.zMin = -0.5;
    sphere.zMax = 0.5;
    sphere.objectToWorld = translateMatrix(Vec3(0, 0, 3));
    sphere.worldToObject = translateMatrix(Vec3(0, 0, -3));
    g.quadrics.push_back(sphere);
    const SurfaceProximity near(g);
    EXPECT_TRUE(near.within(Vec3(0.3, 0.2, 0), 1e-12));
    EXPECT_TRUE(near.within(Vec3(0.3, 0.2, 1e-7), 1e-6));
    EXPECT_FALSE(near.within(Vec3(0.3, 0.2, 1e-5), 1e-6));
    EXPECT_FALSE(near.within(Vec3(1.1, 0.2, 0), 1e-6));
    // On the exact sphere (far from any triangle of a tessellation, which this geometry lacks).
    EXPECT_TRUE(near.within(Vec3(0, 0.5, 3), 1e-9));
    EXPECT_TRUE(near.within(Vec3(0, 0, 3.5 + 1e-7), 1e-6));
    EXPECT_FALSE(near.within(Vec3(0, 0, 3), 1e-6));  // its centre
    // The rule: moved along the axis only when near; the distance is a power of two times the
    // largest coordinate.
    EXPECT_NEAR(surfaceOffsetDistance(g, kDefaultNormalOffset), 3.5 * kDefaultNormalOffset, 1e-11);
    const double d = surfaceOffsetDistance(g, kDefaultNormalOffset);
    std::optional<Vec3> moved = offsetFromSurface(near, Vec3(0.25, 0.5, 0), Vec3(0, 0, 1), d);
    ASSERT_TRUE(moved.has_value());
    EXPECT_EQ(*moved, Vec3(0.25, 0.5, d));
    EXPECT_FALSE(stillOnSurface(near, *moved, d));
    EXPECT_FALSE(offsetFromSurface(near, Vec3(0.25, 0.5, 0.01), Vec3(0, 0, 1), d).has_value());
    // Along the surface: the move does not lift the eye off it.
    moved = offsetFromSurface(near, Vec3(0.25, 0.5, 0), Vec3(1, 0, 0), d);
    ASSERT_TRUE(moved.has_value());
    EXPECT_TRUE(stillOnSurface(near, *moved, d));
}

}  // namespace
}  // namespace pbrt
