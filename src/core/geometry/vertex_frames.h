// Frames at the vertices of a mesh: where the sequence renderer puts its camera for each vertex
// (frame i = source vertex i), and what the benchmarks and other tools reproduce exactly.
// A frame's position is the vertex moved off the surface along its normal (the rule of
// core/geometry/surface_offset.h); its view (hemicube cameras) or up (hemisphere cameras) is the
// normal. See docs/vismaps.md for the rules.
#pragma once

#include <string>
#include <vector>

#include "core/geometry/mesh.h"
#include "core/geometry/surface_offset.h"
#include "core/runtime/error.h"

namespace pbrt {

struct VertexPlacement {
    Vec3 position{0.0}, view{0.0, 0.0, 1.0}, up{0.0, 1.0, 0.0};
    bool skip = false;  // a vertex with no normal (no triangle, no area, or cancelling normals)
};

enum class NormalOrientation { Auto, File, Flip };

struct VertexFrameOptions {
    // Offset along the normal, in units of the largest absolute coordinate of the surfaces'
    // bounds (2^-20 by default: a power of two, so a scene scaled by a power of two gets
    // exactly scaled rays).
    double normalOffset = kDefaultNormalOffset;
    NormalOrientation orientation = NormalOrientation::Auto;
    bool normalIsUp = false;  // hemisphere cameras look around +y, hemicube cameras along +z
};

// "auto", "file", "flip"; false for anything else.
bool parseNormalOrientation(const std::string& name, NormalOrientation* out);

// One placement per source vertex of mesh `shapeIndex` of the geometry (for a subdivision
// surface, the limit positions of its control vertices). Throws SceneError at `location` when
// the shape made no triangle mesh or has no source vertices.
std::vector<VertexPlacement> vertexPlacements(const Geometry& geometry, int shapeIndex,
                                              const VertexFrameOptions& options,
                                              const SourceLocation& location);

// Whether the winding's normals point into the mesh (exposed for tests).
bool windingPointsInwards(const TriangleMesh& mesh);

}  // namespace pbrt
