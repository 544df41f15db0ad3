// Shape builders: turn the scene description's shapes into world-space geometry.
//
// Every supported shape becomes a world-space TriangleMesh that remembers where it came from
// (TriangleMesh::origin) and keeps the source vertex order (the first sourceVertexCount
// vertices are the source's vertices, in order). Spheres and disks are also kept as analytic
// Quadrics, linked both ways with their tessellation.
//
//   shape         parameters read (others it knows are marked used and ignored)
//   trianglemesh  point3 P, integer indices (optional for exactly 3 vertices), normal N,
//                 float uv / float st (2 floats a vertex) or point2 uv;  ignored: vector S,
//                 float/texture alpha, shadowalpha, integer faceIndices
//   plymesh       string filename (relative to the scene file's directory), read with assimp;
//                 ignored: displacement, edgelength, alpha, shadowalpha
//   meshfile      string filename: any format assimp reads, meshes placed by their nodes
//                 (shapes/meshfile.cpp); ignored: alpha, shadowalpha
//   bilinearmesh  point3 P, integer indices (4 a patch; optional for exactly 4 vertices),
//                 normal N, point2 uv; two triangles a patch
//   loopsubdiv    integer levels (v4) / nlevels (v2), default 3; point3 P; integer indices
//   sphere        float radius 1, zmin -radius, zmax radius, phimax 360 (degrees)
//   disk          float height 0, radius 1, innerradius 0, phimax 360 (degrees)
// The other pbrt shapes (cylinder, cone, curve, ...) are not built: one warning per type. Any
// other type is a SceneError at the shape, with the closest names suggested.
#pragma once

#include <string>
#include <vector>

#include "core/geometry/mesh.h"
#include "core/runtime/error.h"
#include "core/scene/scene_description.h"

namespace pbrt {

// Tessellation for rasterization / triangle-only accelerators. Counts are for a full sphere
// (rings over 180 degrees of latitude, segments over 360 degrees) and a full disk; partial
// quadrics get a proportional share, at least one.
struct GeometryBuildOptions {
    int sphereRings = 32, sphereSegments = 64;
    int diskSegments = 64;
};

// Builds world-space geometry for every shape of the scene (world shapes, then object
// instances flattened with instanceToWorld * objectToWorld). pbrt shape types this build does
// not render are kept out of the geometry with ONE warning per type ("shape 'cylinder' is not
// supported by this build; it is kept as a description and not rendered"). Throws SceneError
// (with the parameter's location) for bad data, and at the shape for a type that is not a
// pbrt shape at all ("unknown shape 'trianglemsh'; did you mean 'trianglemesh'?"), in objects
// never instanced too. Each object is built once, the first time an instance uses it, and then
// transformed for each instance (its files are read once).
Geometry buildGeometry(const SceneDescription& scene, Diagnostics& diag,
                       std::vector<std::string>* filesRead = nullptr,
                       const GeometryBuildOptions& options = {});

// One shape, appended to out (used by buildGeometry and by tests). toWorld maps the shape's
// object space to world space (normally shape.objectToWorld).
void appendShape(const ShapeDesc& shape, const Mat4& toWorld, const ShapeOrigin& origin,
                 Geometry& out, Diagnostics& diag, std::vector<std::string>* filesRead,
                 const GeometryBuildOptions& options = {});

// The shape types this build renders, and pbrt's shape types it knows but does not render
// (kept as descriptions with a warning); any other type is an error.
std::vector<std::string> renderedShapeTypes();
std::vector<std::string> unrenderedShapeTypes();

}  // namespace pbrt
