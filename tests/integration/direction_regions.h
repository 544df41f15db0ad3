// Test support: occluders as regions of directions, and the classification of hemicube texels
// against them (wholly visible, wholly blocked, or on the boundary), for the boundary-texel
// bounds of tests/integration/vismap_references_test.cpp and hard_cases_test.cpp.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include <glm/geometric.hpp>

#include <gtest/gtest.h>

#include "core/hemicube/hemicube.h"
#include "core/vismap/vismap.h"
#include "core/vismap/vismap_stats.h"
#include "support/references.h"

namespace pbrt::testing {

using reference::UnoccludedFraction;

enum class Cover { Visible, Blocked, Mixed };

inline double angleBetween(const Vec3& a, const Vec3& b) {
    return std::atan2(glm::length(glm::cross(a, b)), glm::dot(a, b));
}

// Angular distance from unit `a` to the great-circle arc from unit u to unit v (shorter than pi).
inline double arcDistance(const Vec3& a, const Vec3& u, const Vec3& v) {
    Vec3 n = glm::cross(u, v);
    double length = glm::length(n);
    double endpoints = std::min(angleBetween(a, u), angleBetween(a, v));
    if (!(length > 0)) return endpoints;
    n /= length;
    double along = glm::dot(a, n);
    Vec3 p = a - along * n;
    if (glm::length(p) > 0 && glm::dot(glm::cross(u, p), n) >= 0 &&
        glm::dot(glm::cross(p, v), n) >= 0)
        return std::atan2(std::abs(along), glm::length(p));
    return endpoints;
}

// Angular distance from unit `a` to the cone of directions spanned by the four unit corners
// (in cyclic order): 0 when `a` is inside.
inline double coneDistance(const Vec3& a, const std::array<Vec3, 4>& c) {
    Vec3 centre = glm::normalize(c[0] + c[1] + c[2] + c[3]);
    bool inside = true;
    for (int k = 0; k < 4; ++k) {
        Vec3 n = glm::cross(c[k], c[(k + 1) % 4]);
        if (glm::dot(n, a) * glm::dot(n, centre) < 0) inside = false;
    }
    if (inside) return 0;
    double d = 3.14159265358979323846;
    for (int k = 0; k < 4; ++k) d = std::min(d, arcDistance(a, c[k], c[(k + 1) % 4]));
    return d;
}

// The directions an occluder blocks, seen from the frame's origin, in world axes: a cap (the
// directions within halfAngle < pi/2 of axis: a coaxial disk, a sphere), or the convex region
// {d : dot(d, m) > 0 for all unit m in normals}, which is the blocked set (regionBlocked) or the
// visible set (a V-groove, a cube corner). classify() says whether a texel, given by its corner
// directions, lies wholly on one side (rigorous for these shapes) or on the boundary (Mixed).
struct Occluder {
    bool cap = false;
    Vec3 axis{0, 0, 1};
    double halfAngle = 0;
    std::vector<Vec3> normals;
    bool regionBlocked = false;
    double margin = 1e-6;  // radians: corners this close to a boundary count as on it

    static Occluder makeCap(const Vec3& axis, double halfAngle, double margin = 1e-6) {
        Occluder o;
        o.cap = true;
        o.axis = glm::normalize(axis);
        o.halfAngle = halfAngle;
        o.margin = margin;
        return o;
    }
    static Occluder makeRegion(std::vector<Vec3> normals, bool blocked, double margin = 1e-6) {
        Occluder o;
        for (Vec3& n : normals) n = glm::normalize(n);
        o.normals = std::move(normals);
        o.regionBlocked = blocked;
        o.margin = margin;
        return o;
    }

    Cover classify(const std::array<Vec3, 4>& corners) const {
        if (cap) {
            bool allInside = true;
            for (const Vec3& c : corners)
                if (!(angleBetween(c, axis) < halfAngle - margin)) allInside = false;
            if (allInside) return Cover::Blocked;
            if (coneDistance(axis, corners) > halfAngle + margin) return Cover::Visible;
            return Cover::Mixed;
        }
        bool allIn = true, oneAllOut = false;
        const double s = std::sin(margin);
        for (const Vec3& m : normals) {
            int in = 0, out = 0;
            for (const Vec3& c : corners) {
                double d = glm::dot(c, m);
                in += d > s;
                out += d < -s;
            }
            if (in != 4) allIn = false;
            if (out == 4) oneAllOut = true;
        }
        if (allIn) return regionBlocked ? Cover::Blocked : Cover::Visible;
        if (oneAllOut) return regionBlocked ? Cover::Visible : Cover::Blocked;
        return Cover::Mixed;
    }
};

// The unit world directions of a texel's four corners, in cyclic order.
inline std::array<Vec3, 4> texelCorners(const HemicubeFrame& frame, CubeFace face, int i, int j,
                                        int R) {
    const double s0 = double(i) / R, s1 = double(i + 1) / R;
    const double t0 = double(j) / R, t1 = double(j + 1) / R;
    std::array<Vec3, 4> c = {cubeFaceDirection(face, s0, t0), cubeFaceDirection(face, s1, t0),
                             cubeFaceDirection(face, s1, t1), cubeFaceDirection(face, s0, t1)};
    for (Vec3& v : c) v = glm::normalize(frame.toWorld(v));
    return c;
}

// The texels of a map classified against an occluder, the boundary-texel bounds of both
// fractions and the closed form they are held to.
struct Evaluation {
    VisibleFractions map;
    double cosineExpected = 0, solidExpected = 0;
    double cosineBound = 0, solidBound = 0;  // the boundary-texel bounds
    int64_t mixed = 0, decided = 0, wrong = 0;
    std::string firstWrong;
    double cosineError() const { return std::abs(map.cosineWeighted - cosineExpected); }
    double solidError() const { return std::abs(map.visible - solidExpected); }
    std::string line(const std::string& name) const {
        char b[300];
        std::snprintf(b, sizeof b,
                      "%-34s cos err %.2e <= %.2e  solid err %.2e <= %.2e  wrong %lld of %lld",
                      name.c_str(), cosineError(), cosineBound, solidError(), solidBound,
                      static_cast<long long>(wrong), static_cast<long long>(decided));
        return b;
    }
};

// Compares a map with an occluder and its closed form. Local frames: the five faces' above-horizon
// texels, weights cosine (normalized by pi) and solid angle / (2 pi). Global frames (the occluder
// entirely above the plane normal to the frame's view): all six faces, solid angle / (4 pi), and
// solid angle / pi as a bound on each texel's clamped cosine weight; the closed form's unweighted
// fraction u of the upper hemisphere becomes (1 + u) / 2 of the sphere.
inline Evaluation evaluate(const Vismap& map, const HemicubeFrame& frame, const Occluder& occluder,
                           const UnoccludedFraction& expected) {
    const int R = static_cast<int>(map.header.width);
    const bool local = map.header.frameType == VismapFrameType::Local;
    std::shared_ptr<const HemicubeWeights> weights = sharedHemicubeWeights(R);
    Evaluation e;
    e.map = visibleFractions(map);
    e.cosineExpected = expected.cosineWeighted;
    e.solidExpected = local ? expected.unweighted : (1 + expected.unweighted) / 2;
    for (int f = 0; f < (local ? kLocalFaceCount : kCubeFaceCount); ++f) {
        const CubeFace face = *cubeFaceFromIndex(f);
        const TexelRange range = local ? localTexelRange(face, R) : fullTexelRange(R);
        for (int j = range.j0; j < range.j1; ++j)
            for (int i = range.i0; i < range.i1; ++i) {
                Cover cover = occluder.classify(texelCorners(frame, face, i, j, R));
                if (cover == Cover::Mixed) {
                    ++e.mixed;
                    if (local) {
                        e.cosineBound += weights->cosineWeight(face, i, j);
                        e.solidBound +=
                            weights->localSolidAngle(face, i, j) / (2 * 3.14159265358979323846);
                    } else {
                        e.cosineBound += weights->solidAngle(face, i, j) / 3.14159265358979323846;
                        e.solidBound +=
                            weights->solidAngle(face, i, j) / (4 * 3.14159265358979323846);
                    }
                    continue;
                }
                ++e.decided;
                const int want = cover == Cover::Visible ? 1 : 0;
                if (map.at(f, i, j) != want && e.wrong++ == 0)
                    e.firstWrong = std::string(cubeFaceName(face)) + " texel (" +
                                   std::to_string(i) + ", " + std::to_string(j) + ") is " +
                                   std::to_string(map.at(f, i, j)) + ", expected " +
                                   std::to_string(want);
            }
    }
    return e;
}

// Rounding of the weight sums (each texel's weight is exact to ~1e-16).
constexpr double kBoundSlack = 1e-9;

// The assertions of a closed-form case: both fractions within the boundary-texel bound; every
// decided texel right, ray traced or rasterized. The one exception, by name: Embree without its
// robust mode is not watertight and lets rays through the edges two triangles share
// (docs/accuracy.md), so it may get up to 1% of the decided texels wrong.
inline void expectWithinBound(const std::string& backend, const Evaluation& e) {
    if (backend == "embree-fast") {
        EXPECT_LE(e.wrong, e.decided / 100) << e.firstWrong;
    } else {
        EXPECT_EQ(e.wrong, 0) << e.firstWrong;
    }
    EXPECT_GT(e.decided, e.mixed);
    EXPECT_LE(e.cosineError(), e.cosineBound + kBoundSlack)
        << "map " << e.map.cosineWeighted << " closed form " << e.cosineExpected;
    EXPECT_LE(e.solidError(), e.solidBound + kBoundSlack)
        << "map " << e.map.visible << " closed form " << e.solidExpected;
}

}  // namespace pbrt::testing
