// Watertight ray/triangle intersection (Woop, Benthin, Wald 2013): a ray through a shared edge
// or vertex hits exactly one of the triangles that meet there, never none.
#pragma once

#include <glm/vec3.hpp>

#include "core/geometry/mesh.h"

namespace pbrt {

// Per-ray constants of the test (shear and axis permutation), computed once per ray.
struct WatertightRay {
    explicit WatertightRay(const Ray& ray);
    glm::vec3 origin;
    int kx, ky, kz;
    float sx, sy, sz;
    float tMin, tMax;
};

// Hit distance t in (tMin, tMax) if the ray hits triangle (a, b, c) (either side).
bool intersectTriangle(const WatertightRay& ray, const glm::vec3& a, const glm::vec3& b,
                       const glm::vec3& c, float* t);

}  // namespace pbrt
