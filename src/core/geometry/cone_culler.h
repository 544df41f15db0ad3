// Which bundles of rays from one eye can hit nothing: a pyramid of directions around them (the
// rays of a tile of hemicube texels, say) that no triangle and no quadric of the scene reaches.
// Conservative: "empty" is said only where no triangle lies (by its bounding box in the
// hierarchy, then by its vertices) in front of all the pyramid's planes, widened by a margin far
// above the float rounding of the accelerators' tests, so that every ray in an empty pyramid
// escapes in any accelerator (Embree robust or not, the object list): culling such rays leaves
// every map bit for bit as tracing them would.
#pragma once

#include <cstdint>
#include <vector>

#include <glm/vec3.hpp>

#include "core/geometry/mesh.h"
#include "core/geometry/triangle_bvh.h"

namespace pbrt {

class ConeCuller {
  public:
    // Every triangle of every mesh, and each quadric's world bounding box (as its 12
    // triangles, so that a ray from outside the box that enters it meets one).
    explicit ConeCuller(const Geometry& geometry);

    // A pyramid of directions from an eye: every d with d . axis > 0 whose tangents
    // (d . u) / (d . axis) and (d . v) / (d . axis) lie in [u0, u1] and [v0, v1]; axis, u, v
    // orthonormal.
    struct Pyramid {
        glm::vec3 eye{0.0f};
        Vec3 axis{0, 0, 1}, u{1, 0, 0}, v{0, 1, 0};
        double u0 = 0, u1 = 0, v0 = 0, v1 = 0;
    };

    // The pyramid around rays from one eye (the directions need not be unit), with its sides
    // along (an orthonormal basis made from) `across`; false when they share no eye or span too
    // wide a pyramid to cull (beyond 60 degrees from its axis).
    static bool boundingPyramid(const Ray* const* rays, size_t count, const Vec3& across,
                                Pyramid* out);

    // Whether no ray from the pyramid's eye within it (beyond the eye) can meet the scene.
    bool empty(const Pyramid& pyramid) const;

  private:
    std::vector<glm::vec3> positions_;  // 3 per triangle
    TriangleBvh bvh_;
};

}  // namespace pbrt
