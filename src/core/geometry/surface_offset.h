// The one rule for a frame whose eye lies on a surface (docs/accuracy.md, "The ray origin and
// the rasterizer's eye"). A ray or a rasterized face starting exactly on a surface is decided by
// each back end's own rule (Embree counts the eye's own triangles at t = 0, the rasterizer
// projects a triangle with a vertex at the eye to infinity), so every frame of a visibility
// camera is placed here first, whatever the renderer or back end:
//   - a mesh vertex frame (sequence_renderer "meshshape") is moved off its vertex along the
//     frame's axis (the normal) by the offset distance;
//   - any other frame (explicit positions, a LookAt camera) whose eye lies within the offset
//     distance of a surface is moved in the same way along its axis (the view of a hemicube
//     camera, the up of a hemisphere camera); frames farther from every surface keep their eye.
// The offset distance is normaloffset (2^-20 by default) times the largest absolute coordinate
// of the scene's surfaces: a power of two times a scene-scale quantity, so a scene scaled by a
// power of two gets exactly scaled frames. Explicit frames at a mesh's vertices, with the
// vertices' normals as views, therefore get the maps of the meshshape frames there.
#pragma once

#include <optional>
#include <vector>

#include "core/geometry/mesh.h"
#include "core/geometry/triangle_bvh.h"

namespace pbrt {

// 2^-20: the sequence and still renderers' default "normaloffset".
constexpr double kDefaultNormalOffset = 9.5367431640625e-07;

// normalOffset times the largest absolute coordinate of the geometry's surfaceBounds (0 for an
// empty scene).
double surfaceOffsetDistance(const Geometry& geometry, double normalOffset);

// p + offset, such that the float the rays start from (the cameras round the eye to float) lies
// beyond p on the offset's side in every coordinate the offset moves. Where a component of the
// offset is below half a float spacing of p's coordinate (a normal nearly parallel to an
// adjacent face: at a corner of a thin slab the offset along the side faces is ~1e-3 of the
// offset), the rounded position would fall back onto p's coordinate and the eye would lie
// exactly in the plane of that face; that component is moved to the next float beyond p
// instead. Scaling by a power of two scales the result exactly.
Vec3 offsetOffFloat(const Vec3& p, const Vec3& offset);

// Which points lie near a surface: the scene's triangles (tessellations of quadrics included)
// in a bounding volume hierarchy, and its analytic spheres and disks by their exact surfaces.
class SurfaceProximity {
  public:
    explicit SurfaceProximity(const Geometry& geometry);

    // Whether p lies within `radius` (>= 0) of a surface: a triangle, or a sphere or disk.
    bool within(const Vec3& p, double radius) const;

  private:
    std::vector<glm::vec3> triangles_;  // 3 vertices a triangle, world space
    TriangleBvh bvh_;
    std::vector<Quadric> quadrics_;
};

// The eye of a frame under the rule above: `eye` moved `distance` along the unit `axis` when it
// lies within `distance` of a surface; nullopt when it does not (it stays where it is).
std::optional<Vec3> offsetFromSurface(const SurfaceProximity& surfaces, const Vec3& eye,
                                      const Vec3& axis, double distance);

// Whether an eye that offsetFromSurface moved still lies in a surface: the axis runs along the
// surface (a view tangent to the floor), so the move did not lift it off.
bool stillOnSurface(const SurfaceProximity& surfaces, const Vec3& movedEye, double distance);

// The distance from p to the closest point of triangle (a, b, c), in double precision.
double pointTriangleDistance(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c);

}  // namespace pbrt
