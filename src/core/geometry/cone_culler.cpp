#include "core/geometry/cone_culler.h"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

namespace pbrt {

namespace {

// The widening of the pyramid. An angle, for what an accelerator does with a triangle seen from
// the eye (Embree's robust test takes the vertices relative to the ray origin, so its float
// rounding is an angle of a few 2^-24 as seen from the eye), and a distance relative to the
// coordinates, for a test that rounds the vertices where they are (Embree without robust mode,
// the object list): 4 float ulps of them. It stays below the frames' normal offset (2^-20 of
// the largest coordinate), so that the triangles around a frame's vertex, just below its eye,
// can still be told apart from the cone above.
constexpr double kAngularMargin = 1e-5;
constexpr double kRelativeMargin = 4.0 / 16777216.0;

void addBoxTriangles(const Bounds3& b, std::vector<glm::vec3>& out) {
    const glm::dvec3 pad = 1e-6 * (glm::abs(b.lower) + glm::abs(b.upper)) + 1e-30;
    const glm::dvec3 lo = b.lower - pad, hi = b.upper + pad;
    auto corner = [&](int k) {
        return glm::vec3(static_cast<float>((k & 1) ? hi.x : lo.x),
                         static_cast<float>((k & 2) ? hi.y : lo.y),
                         static_cast<float>((k & 4) ? hi.z : lo.z));
    };
    // Two triangles per face of the box (the winding does not matter here).
    const int faces[6][4] = {{0, 1, 3, 2}, {4, 5, 7, 6}, {0, 1, 5, 4},
                             {2, 3, 7, 6}, {0, 2, 6, 4}, {1, 3, 7, 5}};
    for (const auto& f : faces) {
        for (int k : {f[0], f[1], f[2], f[0], f[2], f[3]}) out.push_back(corner(k));
    }
}

Bounds3 quadricWorldBounds(const Quadric& q) {
    Bounds3 b;
    const double r = q.radius;
    const double z0 = q.kind == Quadric::Kind::Sphere ? std::min(q.zMin, q.zMax) : q.height;
    const double z1 = q.kind == Quadric::Kind::Sphere ? std::max(q.zMin, q.zMax) : q.height;
    for (int k = 0; k < 8; ++k) {
        const glm::dvec4 p((k & 1) ? r : -r, (k & 2) ? r : -r, (k & 4) ? z1 : z0, 1.0);
        b.extend(glm::dvec3(q.objectToWorld * p));
    }
    return b;
}

}  // namespace

ConeCuller::ConeCuller(const Geometry& geometry) {
    for (const TriangleMesh& mesh : geometry.meshes)
        for (uint32_t i : mesh.indices) positions_.push_back(mesh.positions[i]);
    for (const Quadric& q : geometry.quadrics) addBoxTriangles(quadricWorldBounds(q), positions_);
    bvh_ = TriangleBvh(positions_);
}

bool ConeCuller::boundingPyramid(const Ray* const* rays, size_t count, const Vec3& across,
                                 Pyramid* out) {
    if (count == 0) return false;
    const glm::vec3 eye = rays[0]->origin;
    Vec3 sum(0.0);
    for (size_t k = 0; k < count; ++k) {
        if (rays[k]->origin != eye) return false;
        const Vec3 d(rays[k]->direction);
        const double length = glm::length(d);
        if (!(length > 0)) return false;
        sum += d / length;
    }
    if (!(glm::length(sum) > 0)) return false;
    const Vec3 axis = glm::normalize(sum);
    Vec3 u = across - glm::dot(across, axis) * axis;
    if (!(glm::length(u) > 1e-3 * glm::length(across)))
        u = std::abs(axis.x) < 0.9 ? glm::cross(axis, Vec3(1, 0, 0))
                                   : glm::cross(axis, Vec3(0, 1, 0));
    u = glm::normalize(u);
    const Vec3 v = glm::cross(axis, u);
    // Directions within 60 degrees of the axis: tangents up to sqrt(3).
    constexpr double kMaxTangent = 1.7320508;
    double u0 = 1e300, u1 = -1e300, v0 = 1e300, v1 = -1e300;
    for (size_t k = 0; k < count; ++k) {
        const Vec3 d(rays[k]->direction);
        const double along = glm::dot(d, axis);
        if (!(along > 0)) return false;
        const double tu = glm::dot(d, u) / along, tv = glm::dot(d, v) / along;
        u0 = std::min(u0, tu);
        u1 = std::max(u1, tu);
        v0 = std::min(v0, tv);
        v1 = std::max(v1, tv);
    }
    if (!(std::max({-u0, u1, -v0, v1}) < kMaxTangent)) return false;
    *out = Pyramid{eye, axis, u, v, u0, u1, v0, v1};
    return true;
}

bool ConeCuller::empty(const Pyramid& p) const {
    const Vec3 eye(p.eye);
    // Widened by the angular margin (in tangent units: d(tan) = (1 + tan^2) d(angle)).
    auto widen = [](double t, double sign) { return t + sign * kAngularMargin * (1 + t * t); };
    const double u0 = widen(p.u0, -1), u1 = widen(p.u1, 1), v0 = widen(p.v0, -1),
                 v1 = widen(p.v1, 1);
    // Inside is dot(n, x - eye) >= 0 for each: t <= u1 is (axis u1 - u) . d >= 0, and so on.
    const Vec3 normals[5] = {p.axis * u1 - p.u, p.u - p.axis * u0, p.axis * v1 - p.v,
                             p.v - p.axis * v0, p.axis};
    const double eyeSize = std::abs(eye.x) + std::abs(eye.y) + std::abs(eye.z);
    double margin[5];
    for (int k = 0; k < 5; ++k) margin[k] = kRelativeMargin * glm::length(normals[k]);
    auto inFront = [&](int k, const Vec3& x) {
        const double slack = margin[k] * (eyeSize + std::abs(x.x) + std::abs(x.y) + std::abs(x.z));
        return glm::dot(normals[k], x - eye) >= -slack;
    };
    auto reaches = [&](const glm::vec3& lower, const glm::vec3& upper) {
        for (int k = 0; k < 5; ++k) {
            const Vec3& n = normals[k];
            const Vec3 far(n.x >= 0 ? upper.x : lower.x, n.y >= 0 ? upper.y : lower.y,
                           n.z >= 0 ? upper.z : lower.z);
            if (!inFront(k, far)) return false;
        }
        return true;
    };
    auto meets = [&](uint32_t t) {
        const Vec3 a(positions_[3 * static_cast<size_t>(t)]),
            b(positions_[3 * static_cast<size_t>(t) + 1]),
            c(positions_[3 * static_cast<size_t>(t) + 2]);
        for (int k = 0; k < 5; ++k)
            if (!inFront(k, a) && !inFront(k, b) && !inFront(k, c)) return false;
        return true;
    };
    return !bvh_.any(reaches, meets);
}

}  // namespace pbrt
