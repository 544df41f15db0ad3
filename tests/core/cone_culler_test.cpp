#include "core/geometry/cone_culler.h"

#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>
#include <glm/matrix.hpp>

#include "core/geometry/ray_triangle.h"

namespace pbrt {
namespace {

Geometry triangles(const std::vector<glm::vec3>& corners) {
    Geometry g;
    TriangleMesh m;
    m.positions = corners;
    for (uint32_t i = 0; i < corners.size(); ++i) m.indices.push_back(i);
    g.meshes.push_back(m);
    return g;
}

// The pyramid around a square of rays about +z from the eye: tangents in [-t, t]^2.
ConeCuller::Pyramid squareAbout(const glm::vec3& eye, double t) {
    std::vector<Ray> rays;
    for (double x : {-t, t})
        for (double y : {-t, t}) {
            Ray r;
            r.origin = eye;
            r.direction =
                glm::normalize(glm::vec3(static_cast<float>(x), static_cast<float>(y), 1));
            rays.push_back(r);
        }
    std::vector<const Ray*> pointers;
    for (const Ray& r : rays) pointers.push_back(&r);
    ConeCuller::Pyramid p;
    EXPECT_TRUE(ConeCuller::boundingPyramid(pointers.data(), pointers.size(), Vec3(1, 0, 0), &p));
    return p;
}

TEST(ConeCuller, EmptyOnlyWhereNoTriangleReachesThePyramid) {
    const glm::vec3 eye(0.0f);
    EXPECT_TRUE(ConeCuller(Geometry{}).empty(squareAbout(eye, 0.1)));
    // Straight ahead: not empty. Behind the eye, or off to the side: empty.
    EXPECT_FALSE(
        ConeCuller(triangles({{-1, -1, 5}, {1, -1, 5}, {0, 1, 5}})).empty(squareAbout(eye, 0.1)));
    EXPECT_TRUE(ConeCuller(triangles({{-1, -1, -5}, {1, -1, -5}, {0, 1, -5}}))
                    .empty(squareAbout(eye, 0.1)));
    EXPECT_TRUE(
        ConeCuller(triangles({{3, -1, 5}, {5, -1, 5}, {4, 1, 5}})).empty(squareAbout(eye, 0.1)));
    // A triangle larger than the pyramid's cross-section, with no vertex inside: not empty.
    EXPECT_FALSE(ConeCuller(triangles({{-50, -50, 5}, {50, -50, 5}, {0, 50, 5}}))
                     .empty(squareAbout(eye, 0.1)));
    // Just outside the pyramid's side (tangent 0.1 at distance 5: x = 0.5), by less than the
    // margin: counted as reaching it; by more: empty.
    EXPECT_FALSE(ConeCuller(triangles({{0.5f + 1e-6f, -1, 5}, {2, -1, 5}, {2, 1, 5}}))
                     .empty(squareAbout(eye, 0.1)));
    EXPECT_TRUE(ConeCuller(triangles({{0.5f + 1e-3f, -1, 5}, {2, -1, 5}, {2, 1, 5}}))
                    .empty(squareAbout(eye, 0.1)));
    // Rays from two eyes make no pyramid.
    Ray a, b;
    b.origin = glm::vec3(0, 0, 1e-3f);
    const Ray* both[2] = {&a, &b};
    ConeCuller::Pyramid p;
    EXPECT_FALSE(ConeCuller::boundingPyramid(both, 2, Vec3(1, 0, 0), &p));
}

TEST(ConeCuller, QuadricsCountByTheirBounds) {
    Geometry g;
    Quadric sphere;
    sphere.radius = 1;
    sphere.objectToWorld = translateMatrix(Vec3(0, 0, 10));
    sphere.worldToObject = glm::inverse(sphere.objectToWorld);
    g.quadrics.push_back(sphere);
    EXPECT_FALSE(ConeCuller(g).empty(squareAbout(glm::vec3(0.0f), 0.01)));
    // Seen from inside its bounds, every pyramid reaches it.
    EXPECT_FALSE(ConeCuller(g).empty(squareAbout(glm::vec3(0, 0, 10), 0.01)));
    g.quadrics[0].objectToWorld = translateMatrix(Vec3(0, 0, -10));
    EXPECT_TRUE(ConeCuller(g).empty(squareAbout(glm::vec3(0.0f), 0.01)));
}

// The oracle: wherever the culler says empty, no ray of the pyramid hits any triangle, by the
// watertight float test the object list uses; random triangles around random eyes, including
// triangles through the eye's neighbourhood (as around a frame's vertex).
TEST(ConeCuller, NoRayOfAnEmptyPyramidHitsAnything) {
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> unit(-1, 1);
    int empties = 0, checked = 0;
    for (int scene = 0; scene < 100; ++scene) {
        std::vector<glm::vec3> corners;
        const glm::vec3 eye(unit(rng), unit(rng), unit(rng));
        for (int t = 0; t < 10; ++t) {
            const glm::vec3 centre = eye + glm::vec3(unit(rng), unit(rng), unit(rng)) * 3.0f;
            const float size = scene % 3 == 0 ? 1e-3f : 0.4f;
            for (int k = 0; k < 3; ++k)
                corners.push_back(centre + glm::vec3(unit(rng), unit(rng), unit(rng)) * size);
        }
        // Triangles with a vertex a hair below the eye (the frame's own vertex).
        for (int t = 0; t < 4; ++t) {
            corners.push_back(eye - glm::vec3(0, 0, 2e-6f));
            corners.push_back(eye + glm::vec3(unit(rng), unit(rng), -0.01f));
            corners.push_back(eye + glm::vec3(unit(rng), unit(rng), -0.01f));
        }
        const ConeCuller culler(triangles(corners));
        for (int tile = 0; tile < 40; ++tile) {
            // An 8x8 grid of rays about a random axis.
            const Vec3 axis = glm::normalize(Vec3(unit(rng), unit(rng), unit(rng)));
            const Vec3 u = glm::normalize(glm::cross(axis, Vec3(0.3, 0.5, 0.8)));
            const Vec3 v = glm::cross(axis, u);
            const double spread = 0.02 + 0.3 * (unit(rng) + 1);
            std::vector<Ray> rays;
            for (int j = 0; j < 8; ++j)
                for (int i = 0; i < 8; ++i) {
                    Ray r;
                    r.origin = eye;
                    r.direction = glm::vec3(glm::normalize(
                        axis + spread * ((i - 3.5) / 3.5 * u + (j - 3.5) / 3.5 * v)));
                    rays.push_back(r);
                }
            std::vector<const Ray*> pointers;
            for (const Ray& r : rays) pointers.push_back(&r);
            ConeCuller::Pyramid p;
            ASSERT_TRUE(ConeCuller::boundingPyramid(pointers.data(), pointers.size(), u, &p));
            if (!culler.empty(p)) continue;
            ++empties;
            for (const Ray& r : rays) {
                const WatertightRay w(r);
                for (size_t k = 0; k < corners.size(); k += 3) {
                    float t = 0;
                    ++checked;
                    ASSERT_FALSE(
                        intersectTriangle(w, corners[k], corners[k + 1], corners[k + 2], &t))
                        << "scene " << scene << " tile " << tile << " triangle " << k / 3;
                }
            }
        }
    }
    // The test decides something: a good share of the tiles are empty and were checked.
    std::printf("[ culler   ] %d empty tiles of 4000, %d ray-triangle pairs checked\n", empties,
                checked);
    EXPECT_GT(empties, 100);
    EXPECT_GT(checked, 100000);
}

}  // namespace
}  // namespace pbrt
