// Test support: occluders as regions of directions, and the classification of hemicube texels
// against them (wholly visible, wholly blocked, or on the boundary), for the boundary-texel
// bounds of tests/integration/vismap_references_test.cpp and hard_cases_test.cpp.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include <glm/geometric.hpp>

#include "core/hemicube.h"

namespace pbrt::testing {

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

}  // namespace pbrt::testing
