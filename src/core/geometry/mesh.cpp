// Bounds, analytic quadric ray queries and geometry totals (see mesh.h).
//
// Quadric::intersect works in the quadric's object space in double precision. The world ray is
// mapped by worldToObject without renormalizing its direction, so the parametric distance t is
// the same in both spaces and the caller's t range applies unchanged.
#include "core/geometry/mesh.h"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>
#include <glm/vec4.hpp>

namespace pbrt {

void Bounds3::extend(const glm::dvec3& p) {
    lower = glm::min(lower, p);
    upper = glm::max(upper, p);
}

void Bounds3::extend(const Bounds3& b) {
    if (b.empty()) return;
    lower = glm::min(lower, b.lower);
    upper = glm::max(upper, b.upper);
}

namespace {

// Azimuth of an object-space point in [0, 2pi), with pbrt's nudge for points on the z axis.
double azimuth(double x, double y, double radius) {
    if (x == 0 && y == 0) x = 1e-5 * radius;
    double phi = std::atan2(y, x);
    if (phi < 0) phi += 2 * M_PI;
    return phi;
}

bool sphereAccepts(const Quadric& q, const glm::dvec3& p) {
    if (q.zMin > -q.radius && p.z < q.zMin) return false;
    if (q.zMax < q.radius && p.z > q.zMax) return false;
    // A full sphere accepts every azimuth; skip atan2 (and its rounding at 2pi).
    if (q.phiMax < 2 * M_PI && azimuth(p.x, p.y, q.radius) > q.phiMax) return false;
    return true;
}

bool intersectSphere(const Quadric& q, const glm::dvec3& o, const glm::dvec3& d, double tMin,
                     double tMax, double* tHit) {
    double a = glm::dot(d, d);
    if (!(a > 0)) return false;
    double halfB = glm::dot(o, d);
    double c = glm::dot(o, o) - q.radius * q.radius;
    // Discriminant (divided by 4) in the form that avoids cancellation for distant origins:
    // halfB^2 - a c = a (r^2 - |o - (halfB / a) d|^2).
    glm::dvec3 f = o - (halfB / a) * d;
    double disc = a * (q.radius * q.radius - glm::dot(f, f));
    if (disc < 0) return false;
    double root = std::sqrt(disc);
    double qq = -(halfB + std::copysign(root, halfB));
    double t0, t1;
    if (qq == 0) {
        t0 = t1 = -halfB / a;
    } else {
        t0 = qq / a;
        t1 = c / qq;
    }
    if (t0 > t1) std::swap(t0, t1);
    for (double t : {t0, t1}) {
        if (!(t > tMin && t < tMax)) continue;
        if (sphereAccepts(q, o + t * d)) {
            *tHit = t;
            return true;
        }
    }
    return false;
}

bool intersectDisk(const Quadric& q, const glm::dvec3& o, const glm::dvec3& d, double tMin,
                   double tMax, double* tHit) {
    if (d.z == 0) return false;
    double t = (q.height - o.z) / d.z;
    if (!(t > tMin && t < tMax)) return false;
    glm::dvec3 p = o + t * d;
    double dist2 = p.x * p.x + p.y * p.y;
    if (dist2 > q.radius * q.radius || dist2 < q.innerRadius * q.innerRadius) return false;
    if (q.phiMax < 2 * M_PI && azimuth(p.x, p.y, q.radius) > q.phiMax) return false;
    *tHit = t;
    return true;
}

}  // namespace

bool Quadric::intersect(const glm::dvec3& worldOrigin, const glm::dvec3& worldDirection,
                        double tMin, double tMax, double* tHit) const {
    glm::dvec4 oh = worldToObject * glm::dvec4(worldOrigin, 1.0);
    glm::dvec3 o = glm::dvec3(oh) / oh.w;
    glm::dvec3 d = glm::dvec3(worldToObject * glm::dvec4(worldDirection, 0.0));
    double t = 0;
    bool hit = kind == Kind::Sphere ? intersectSphere(*this, o, d, tMin, tMax, &t)
                                    : intersectDisk(*this, o, d, tMin, tMax, &t);
    if (hit && tHit) *tHit = t;
    return hit;
}

Bounds3 Quadric::worldBounds() const {
    glm::dvec3 lo, hi;
    if (kind == Kind::Sphere) {
        lo = {-radius, -radius, zMin};
        hi = {radius, radius, zMax};
    } else {
        lo = {-radius, -radius, height};
        hi = {radius, radius, height};
    }
    Bounds3 b;
    for (int corner = 0; corner < 8; ++corner) {
        glm::dvec3 p((corner & 1) ? hi.x : lo.x, (corner & 2) ? hi.y : lo.y,
                     (corner & 4) ? hi.z : lo.z);
        b.extend(transformPoint(objectToWorld, p));
    }
    // Padded outward by a relative 1e-6 so that the float tessellation (rounded from points on
    // the surface) is inside as well.
    for (int axis = 0; axis < 3; ++axis) {
        double pad = 1e-6 * std::max(std::abs(b.lower[axis]), std::abs(b.upper[axis]));
        b.lower[axis] -= pad;
        b.upper[axis] += pad;
    }
    return b;
}

size_t Geometry::triangleCount() const {
    size_t n = 0;
    for (const TriangleMesh& m : meshes) n += m.triangleCount();
    return n;
}

size_t Geometry::vertexCount() const {
    size_t n = 0;
    for (const TriangleMesh& m : meshes) n += m.positions.size();
    return n;
}

Bounds3 Geometry::bounds() const {
    Bounds3 b;
    for (const TriangleMesh& m : meshes)
        for (const glm::vec3& p : m.positions) b.extend(glm::dvec3(p));
    for (const Quadric& q : quadrics) b.extend(q.worldBounds());
    return b;
}

Bounds3 Geometry::surfaceBounds() const {
    Bounds3 b;
    for (const TriangleMesh& m : meshes)
        for (uint32_t i : m.indices) b.extend(glm::dvec3(m.positions[i]));
    for (const Quadric& q : quadrics) b.extend(q.worldBounds());
    return b;
}

double normalizingScale(const Geometry& geometry) {
    const Bounds3 b = geometry.surfaceBounds();
    if (b.empty()) return 1.0;
    const double extent = std::max({std::abs(b.lower.x), std::abs(b.lower.y), std::abs(b.lower.z),
                                    std::abs(b.upper.x), std::abs(b.upper.y), std::abs(b.upper.z)});
    if (!(extent > 0) || !std::isfinite(extent)) return 1.0;
    return std::ldexp(1.0, -std::ilogb(extent));
}

std::vector<glm::dvec3> vertexNormals(const TriangleMesh& mesh) {
    std::vector<glm::dvec3> normals(mesh.positions.size(), glm::dvec3(0.0));
    if (mesh.normals.size() == mesh.positions.size()) {
        for (size_t i = 0; i < normals.size(); ++i) normals[i] = glm::dvec3(mesh.normals[i]);
    } else {
        for (size_t t = 0; t < mesh.triangleCount(); ++t) {
            uint32_t a = mesh.indices[3 * t], b = mesh.indices[3 * t + 1],
                     c = mesh.indices[3 * t + 2];
            glm::dvec3 pa(mesh.positions[a]), pb(mesh.positions[b]), pc(mesh.positions[c]);
            glm::dvec3 n = glm::cross(pb - pa, pc - pa);  // length = twice the area
            normals[a] += n;
            normals[b] += n;
            normals[c] += n;
        }
    }
    for (glm::dvec3& n : normals) {
        double length = glm::length(n);
        n = (length > 0 && std::isfinite(length)) ? n / length : glm::dvec3(0.0);
    }
    return normals;
}

}  // namespace pbrt
