#include "core/geometry/ray_triangle.h"

#include <cmath>
#include <utility>

namespace pbrt {

WatertightRay::WatertightRay(const Ray& ray) : origin(ray.origin), tMin(ray.tMin), tMax(ray.tMax) {
    glm::vec3 d = ray.direction;
    glm::vec3 ad = glm::abs(d);
    kz = ad.x > ad.y ? (ad.x > ad.z ? 0 : 2) : (ad.y > ad.z ? 1 : 2);
    kx = (kz + 1) % 3;
    ky = (kx + 1) % 3;
    if (d[kz] < 0) std::swap(kx, ky);  // keep the winding
    sx = d[kx] / d[kz];
    sy = d[ky] / d[kz];
    sz = 1.0f / d[kz];
}

bool intersectTriangle(const WatertightRay& r, const glm::vec3& a, const glm::vec3& b,
                       const glm::vec3& c, float* tHit) {
    glm::vec3 A = a - r.origin, B = b - r.origin, C = c - r.origin;
    float ax = A[r.kx] - r.sx * A[r.kz], ay = A[r.ky] - r.sy * A[r.kz];
    float bx = B[r.kx] - r.sx * B[r.kz], by = B[r.ky] - r.sy * B[r.kz];
    float cx = C[r.kx] - r.sx * C[r.kz], cy = C[r.ky] - r.sy * C[r.kz];
    float u = cx * by - cy * bx;
    float v = ax * cy - ay * cx;
    float w = bx * ay - by * ax;
    // On an edge in float: decide in double so neighbouring triangles agree.
    if (u == 0.0f || v == 0.0f || w == 0.0f) {
        u = static_cast<float>(static_cast<double>(cx) * by - static_cast<double>(cy) * bx);
        v = static_cast<float>(static_cast<double>(ax) * cy - static_cast<double>(ay) * cx);
        w = static_cast<float>(static_cast<double>(bx) * ay - static_cast<double>(by) * ax);
    }
    if ((u < 0 || v < 0 || w < 0) && (u > 0 || v > 0 || w > 0)) return false;
    float det = u + v + w;
    if (det == 0.0f) return false;
    float az = r.sz * A[r.kz], bz = r.sz * B[r.kz], cz = r.sz * C[r.kz];
    float t = u * az + v * bz + w * cz;
    if (det > 0) {
        if (t <= r.tMin * det || t >= r.tMax * det) return false;
    } else {
        if (t >= r.tMin * det || t <= r.tMax * det) return false;
    }
    *tHit = t / det;
    return *tHit > r.tMin && *tHit < r.tMax;
}

}  // namespace pbrt
