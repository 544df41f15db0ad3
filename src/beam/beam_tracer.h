// Exact hemicubes: for every texel, the fraction of its solid angle that no occluder covers, as
// seen from a vertex; and the exact visible fractions of the whole frame.
//
// Per face: the triangles that may reach into the face's frustum (and above the horizon of a
// local frame) come from a BVH; each is clipped to the frustum (in homogeneous face
// coordinates, points cut by a side put on it exactly) and centrally projected onto the face plane
// (an exact map: straight edges stay straight), where it is a polygon in texel units. Binary
// visibility needs no depth order, only the union of these polygons, which Clipper computes
// (integer coordinates at 2^-k of a texel, k >= 48, and the vertices it makes computed in doubles
// at that scale: about a double's spacing at the face's scale). The union is then cut along texel
// lines by recursive halving, and each texel's piece is integrated in closed form (polygon.h). The
// frame's totals are integrated from the unions' contours directly.
//
// Spheres and full disks are kept exact up to their outline, which becomes a regular polygon of
// `quadricSegments` sides, enlarged so that it keeps the true solid angle (a sphere's cone) or
// the true area (a disk); what is left falls as segments^-4 (docs/exact.md has the figures).
// Partial spheres and disks, annuli and non-uniformly scaled ones use their tessellation and are
// listed in approximations().
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/geometry/mesh.h"
#include "core/geometry/triangle_bvh.h"
#include "core/hemicube/hemicube.h"

namespace pbrt::beam {

struct BeamOptions {
    int quadricSegments = 4096;
    // Leave out of the union the occluders that provably lie inside it (occlusion_grid.h), and
    // decide the texels the grid proves covered without a union. The covered set is the same;
    // the fractions agree to rounding (the tests hold them to 1e-12).
    bool occlusionCulling = true;
};

struct ExactHemicube {
    int resolution = 0;
    bool global = false;
    // Per face (5 local faces +X..+Z, or 6), R * R visible fractions of each texel's solid angle,
    // row-major (index j * R + i): 1 = nothing covers it. Below-horizon texels are 0.
    std::vector<std::vector<double>> visible;
    // Exact fractions of the whole frame, as vismap_stats defines them: solid-angle weighted
    // over the hemisphere (or sphere), and cosine weighted about the frame's +z (a local frame)
    // or the view (a global one), normalized by pi.
    double visibleFraction = 1;
    double cosineWeightedVisible = 1;
    // Work done: candidate triangles from the BVH, polygons that reached a face, those left out
    // as inside the union of nearer ones (occlusion culling), vertices of the unions, and texels
    // partly covered.
    int64_t candidates = 0, polygons = 0, culled = 0, unionVertices = 0, partialTexels = 0;
};

class BeamTracer {
  public:
    BeamTracer(const Geometry& geometry, const BeamOptions& options);

    // What is not represented exactly, one line each (for warnings).
    const std::vector<std::string>& approximations() const { return approximations_; }

    // The exact hemicube of a frame at resolution R. Thread-safe. `view` is the axis of a global
    // frame's cosine (ignored for local frames, whose axis is frame.z).
    ExactHemicube trace(const HemicubeFrame& frame, int resolution, const Vec3& view) const;

    size_t triangleCount() const { return bvh_.triangleCount(); }

  private:
    void buildAdjacency();

    struct Sphere {
        Vec3 centre;
        double radius;
    };
    std::vector<glm::vec3> triangles_;  // 3 per triangle, world space
    // Per corner: the welded vertex (the same position, the same id), and the triangle across
    // the edge from this corner to the next one (-1: a boundary or non-manifold edge).
    std::vector<uint32_t> vertexIds_;
    std::vector<int32_t> neighbours_;
    TriangleBvh bvh_;
    bool occlusionCulling_;
    std::vector<std::vector<Vec3>> diskOutlines_;  // world space
    std::vector<Sphere> spheres_;
    int quadricSegments_;
    std::vector<std::string> approximations_;
};

// The outline standing in for a sphere of radius r at `centre` seen from `eye` (outside it):
// a regular n-gon of directions about the centre direction, relative to the eye, whose solid
// angle equals the cone's 2 pi (1 - sqrt(1 - (r/d)^2)). Empty when the cone is too wide for a
// planar outline (within 1e-9 of a half-space).
std::vector<Vec3> sphereOutline(const Vec3& centre, double radius, const Vec3& eye, int segments);

}  // namespace pbrt::beam
