// World-space geometry: what shapes become once built.
//
// Every triangle mesh remembers which shape it came from (index into
// SceneDescription::shapes, or an instance) and keeps the source vertex order: vertex i of a
// trianglemesh or plymesh is vertex i of the file. Spheres and disks are also kept as analytic
// quadrics so accelerators that can intersect them exactly do so; their tessellation is for
// rasterization and for accelerators that only take triangles.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "core/geometry/transform.h"
#include "core/runtime/error.h"

namespace pbrt {

struct Ray {
    glm::vec3 origin{0.0f};
    glm::vec3 direction{0.0f, 0.0f, 1.0f};
    float tMin = 0.0f;
    float tMax = 1e30f;  // finite "infinity": the accelerators treat tMax >= kRayUnbounded as
                         // no end at all (a scene may be larger than 1e30)
};
constexpr float kRayUnbounded = 1e30f;

struct Bounds3 {
    glm::dvec3 lower{1e300}, upper{-1e300};
    void extend(const glm::dvec3& p);
    void extend(const Bounds3& b);
    bool empty() const { return lower.x > upper.x; }
};

// Where a piece of geometry came from.
struct ShapeOrigin {
    int shapeIndex = -1;        // index into SceneDescription::shapes; -1 for instanced shapes
    int instanceIndex = -1;     // index into SceneDescription::instances, or -1
    int objectShapeIndex = -1;  // for instanced shapes: index into the object's shapes
    std::string type;           // "trianglemesh", "plymesh", "sphere", ...
    SourceLocation location;
};

struct TriangleMesh {
    ShapeOrigin origin;
    std::vector<glm::vec3> positions;  // world space
    std::vector<glm::vec3> normals;    // world space, per vertex; empty if none given
    std::vector<glm::vec2> uvs;        // per vertex; empty if none given
    std::vector<uint32_t> indices;     // 3 per triangle, each < positions.size()
    // For subdivided or tessellated meshes: number of leading vertices that correspond one to
    // one to the source's vertices (all of them for trianglemesh/plymesh; 0 for quadrics).
    size_t sourceVertexCount = 0;
    int analytic = -1;  // index into Geometry::quadrics when this tessellates a quadric

    size_t triangleCount() const { return indices.size() / 3; }
};

// A sphere or disk in its object space, for exact ray queries (pbrt-v2 parameterization).
struct Quadric {
    enum class Kind { Sphere, Disk } kind = Kind::Sphere;
    ShapeOrigin origin;
    double radius = 1;
    double zMin = -1, zMax = 1;  // sphere
    double phiMax = 2 * M_PI;    // radians
    double height = 0;           // disk
    double innerRadius = 0;      // disk
    Mat4 objectToWorld{1.0}, worldToObject{1.0};
    int mesh = -1;  // index of its tessellation in Geometry::meshes

    // Nearest hit with tMin < t < tMax along a world-space ray, in double precision.
    // Returns false if none.
    bool intersect(const glm::dvec3& origin, const glm::dvec3& direction, double tMin, double tMax,
                   double* tHit) const;
    Bounds3 worldBounds() const;
};

// Per-vertex normals: the mesh's own where it has them, else the area-weighted sum of the
// adjacent triangles' normals (unnormalized cross products), normalized. A vertex no triangle
// uses, or whose triangles cancel, gets (0, 0, 0): callers must treat that as "no normal".
std::vector<glm::dvec3> vertexNormals(const TriangleMesh& mesh);

struct Geometry {
    std::vector<TriangleMesh> meshes;
    std::vector<Quadric> quadrics;

    size_t triangleCount() const;
    size_t vertexCount() const;
    // Every vertex (referenced by a triangle or not) and every quadric.
    Bounds3 bounds() const;
    // The surfaces only: the vertices some triangle uses, and every quadric. What scales the
    // frames' normal offset, the accelerators' normalization and the GL path's origin: a vertex
    // no triangle uses (the bunny has 1,113) is no geometry and must not change any map.
    Bounds3 surfaceBounds() const;
};

// The power of two 2^-k that brings the largest absolute coordinate of the surfaceBounds
// into [1, 2) (1 for empty or non-finite bounds). The float ray/triangle tests multiply three
// coordinates (relative to the ray origin), which underflow below about 2^-42 and overflow
// above about 2^42: the accelerators trace in coordinates scaled by this factor (exact: a power
// of two), so that tiny and huge scenes work and a scene scaled by any power of two gives
// bit-identical answers.
double normalizingScale(const Geometry& geometry);

}  // namespace pbrt
