#include "core/geometry/surface_offset.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <glm/geometric.hpp>

namespace pbrt {

double surfaceOffsetDistance(const Geometry& geometry, double normalOffset) {
    const Bounds3 bounds = geometry.surfaceBounds();
    if (bounds.empty()) return 0;
    const double extent =
        std::max({std::abs(bounds.lower.x), std::abs(bounds.lower.y), std::abs(bounds.lower.z),
                  std::abs(bounds.upper.x), std::abs(bounds.upper.y), std::abs(bounds.upper.z)});
    return normalOffset * extent;
}

Vec3 offsetOffFloat(const Vec3& p, const Vec3& offset) {
    Vec3 q = p + offset;
    for (int k = 0; k < 3; ++k) {
        if (offset[k] == 0) continue;
        const bool up = offset[k] > 0;
        const double rounded = static_cast<float>(q[k]);
        if (up ? rounded > p[k] : rounded < p[k]) continue;
        // The first float strictly beyond p (p itself is a float for a mesh vertex).
        float beyond = static_cast<float>(p[k]);
        const float limit =
            up ? std::numeric_limits<float>::max() : -std::numeric_limits<float>::max();
        if (up ? static_cast<double>(beyond) <= p[k] : static_cast<double>(beyond) >= p[k])
            beyond = std::nextafter(beyond, limit);
        q[k] = beyond;
    }
    return q;
}

// Ericson's closest point on a triangle (Real-Time Collision Detection, 5.1.5), by Voronoi
// regions of the vertices, edges and face.
double pointTriangleDistance(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
    const Vec3 ab = b - a, ac = c - a, ap = p - a;
    const double d1 = glm::dot(ab, ap), d2 = glm::dot(ac, ap);
    if (d1 <= 0 && d2 <= 0) return glm::length(p - a);
    const Vec3 bp = p - b;
    const double d3 = glm::dot(ab, bp), d4 = glm::dot(ac, bp);
    if (d3 >= 0 && d4 <= d3) return glm::length(p - b);
    const double vc = d1 * d4 - d3 * d2;
    if (vc <= 0 && d1 >= 0 && d3 <= 0) return glm::length(p - (a + d1 / (d1 - d3) * ab));
    const Vec3 cp = p - c;
    const double d5 = glm::dot(ab, cp), d6 = glm::dot(ac, cp);
    if (d6 >= 0 && d5 <= d6) return glm::length(p - c);
    const double vb = d5 * d2 - d1 * d6;
    if (vb <= 0 && d2 >= 0 && d6 <= 0) return glm::length(p - (a + d2 / (d2 - d6) * ac));
    const double va = d3 * d6 - d5 * d4;
    if (va <= 0 && d4 - d3 >= 0 && d5 - d6 >= 0)
        return glm::length(p - (b + (d4 - d3) / ((d4 - d3) + (d5 - d6)) * (c - b)));
    const double sum = va + vb + vc;
    if (!(sum > 0)) {
        // Degenerate (zero-area) triangle: the closest of its three edges.
        auto segment = [&](const Vec3& s, const Vec3& e) {
            const Vec3 d = e - s;
            const double len2 = glm::dot(d, d);
            const double t = len2 > 0 ? std::clamp(glm::dot(p - s, d) / len2, 0.0, 1.0) : 0.0;
            return glm::length(p - (s + t * d));
        };
        return std::min({segment(a, b), segment(b, c), segment(c, a)});
    }
    const double v = vb / sum, w = vc / sum;
    return glm::length(p - (a + v * ab + w * ac));
}

namespace {

// The closest point of a quadric's full surface (a whole sphere, a whole annulus) to the
// object-space point q, or false when that point lies outside the quadric's z or phi range.
bool closestOnQuadric(const Quadric& quadric, const Vec3& q, Vec3* closest) {
    const double angle = std::atan2(q.y, q.x);
    const double phi = angle < 0 ? angle + 2 * M_PI : angle;
    const bool phiInRange = (q.x == 0 && q.y == 0) || phi <= quadric.phiMax;
    if (quadric.kind == Quadric::Kind::Sphere) {
        const double length = glm::length(q);
        *closest = length > 0 ? q * (quadric.radius / length) : Vec3(0, 0, quadric.radius);
        return phiInRange && closest->z >= quadric.zMin && closest->z <= quadric.zMax;
    }
    const double radial = std::sqrt(q.x * q.x + q.y * q.y);
    const double r = std::clamp(radial, quadric.innerRadius, quadric.radius);
    const Vec3 direction = radial > 0 ? Vec3(q.x / radial, q.y / radial, 0) : Vec3(1, 0, 0);
    *closest = Vec3(direction.x * r, direction.y * r, quadric.height);
    return phiInRange;
}

}  // namespace

SurfaceProximity::SurfaceProximity(const Geometry& geometry) : quadrics_(geometry.quadrics) {
    triangles_.reserve(3 * geometry.triangleCount());
    for (const TriangleMesh& mesh : geometry.meshes)
        for (uint32_t index : mesh.indices) triangles_.push_back(mesh.positions[index]);
    bvh_ = TriangleBvh(triangles_);
}

bool SurfaceProximity::within(const Vec3& p, double radius) const {
    std::vector<uint32_t> candidates;
    bvh_.overlapping(p - Vec3(radius), p + Vec3(radius), candidates);
    for (uint32_t t : candidates) {
        const size_t first = 3 * static_cast<size_t>(t);
        if (pointTriangleDistance(p, Vec3(triangles_[first]), Vec3(triangles_[first + 1]),
                                  Vec3(triangles_[first + 2])) <= radius)
            return true;
    }
    for (const Quadric& quadric : quadrics_) {
        Vec3 closest;
        if (!closestOnQuadric(quadric, transformPoint(quadric.worldToObject, p), &closest))
            continue;
        if (glm::length(transformPoint(quadric.objectToWorld, closest) - p) <= radius) return true;
    }
    return false;
}

std::optional<Vec3> offsetFromSurface(const SurfaceProximity& surfaces, const Vec3& eye,
                                      const Vec3& axis, double distance) {
    if (!(distance > 0) || !surfaces.within(eye, distance)) return std::nullopt;
    return offsetOffFloat(eye, distance * axis);
}

bool stillOnSurface(const SurfaceProximity& surfaces, const Vec3& movedEye, double distance) {
    // A move along an axis at angle a to the surface lifts the eye by distance * sin(a): 2^-12
    // of the distance is an axis within 0.014 degrees of the surface.
    return surfaces.within(movedEye, std::ldexp(distance, -12));
}

}  // namespace pbrt
