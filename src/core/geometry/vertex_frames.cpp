#include "core/geometry/vertex_frames.h"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

#include "core/geometry/surface_offset.h"
#include "core/geometry/transform.h"

namespace pbrt {

bool parseNormalOrientation(const std::string& name, NormalOrientation* out) {
    if (name == "auto") {
        *out = NormalOrientation::Auto;
    } else if (name == "file") {
        *out = NormalOrientation::File;
    } else if (name == "flip") {
        *out = NormalOrientation::Flip;
    } else {
        return false;
    }
    return true;
}

// Whether the winding's normals point into the mesh: its signed volume (about the
// centroid) is negative and clearly so. For open surfaces (a terrain, a sheet) the volume
// says nothing; below 5% of what a sphere of the same area gives, the winding is kept.
// Nor does it for a concave open surface (a V-groove, a bowl, an inside corner), whose
// normals point into its hollow and whose volume about the centroid is clearly negative:
// the volume is trusted only when the mesh is nearly closed, i.e. the vector sum of its
// triangles' areas (zero for a closed mesh, the vector area of its holes otherwise) is
// below 5% of their total (the pbrt-v2 bunny, with small holes underneath: 1.7%; a
// V-groove of opening angle b: sin(b/2); a hemispherical bowl: 50%).
bool windingPointsInwards(const TriangleMesh& mesh) {
    glm::dvec3 centre(0.0);
    Bounds3 bounds;
    for (const glm::vec3& p : mesh.positions) {
        centre += glm::dvec3(p);
        bounds.extend(glm::dvec3(p));
    }
    centre /= std::max<size_t>(1, mesh.positions.size());
    double volume6 = 0, area2 = 0;
    glm::dvec3 vectorArea2(0.0);
    for (size_t t = 0; t < mesh.triangleCount(); ++t) {
        glm::dvec3 a = glm::dvec3(mesh.positions[mesh.indices[3 * t]]) - centre;
        glm::dvec3 b = glm::dvec3(mesh.positions[mesh.indices[3 * t + 1]]) - centre;
        glm::dvec3 c = glm::dvec3(mesh.positions[mesh.indices[3 * t + 2]]) - centre;
        volume6 += glm::dot(a, glm::cross(b, c));
        area2 += glm::length(glm::cross(b - a, c - a));
        vectorArea2 += glm::cross(b - a, c - a);
    }
    double diagonal = glm::length(bounds.upper - bounds.lower);
    const bool nearlyClosed = glm::length(vectorArea2) < 0.05 * area2;
    // A sphere gives volume6 / (area2 * diagonal) = 1 / (2 sqrt 3) ~ 0.29.
    return nearlyClosed && volume6 < 0 && -volume6 > 0.05 * 0.29 * area2 * diagonal;
}

std::vector<VertexPlacement> vertexPlacements(const Geometry& geometry, int shapeIndex,
                                              const VertexFrameOptions& options,
                                              const SourceLocation& location) {
    const TriangleMesh* mesh = nullptr;
    for (const TriangleMesh& m : geometry.meshes)
        if (m.origin.shapeIndex == shapeIndex) {
            mesh = &m;
            break;
        }
    if (!mesh)
        throwSceneError(location, "sequence_renderer: shape " + std::to_string(shapeIndex) +
                                      " produced no triangle mesh (an unsupported shape "
                                      "type?)");
    // Frame i is source vertex i: for a subdivision surface the limit position of control
    // vertex i (the first sourceVertexCount vertices), for a mesh simply vertex i.
    if (mesh->analytic >= 0 || mesh->sourceVertexCount == 0)
        throwSceneError(mesh->origin.location,
                        "sequence_renderer: shape " + std::to_string(shapeIndex) + " ('" +
                            mesh->origin.type + "') has no source vertices to render from");
    // The surfaces' bounds: a vertex no triangle uses must not move every frame.
    const double offset = surfaceOffsetDistance(geometry, options.normalOffset);
    std::vector<glm::dvec3> normals = vertexNormals(*mesh);
    bool flip = options.orientation == NormalOrientation::Flip ||
                (options.orientation == NormalOrientation::Auto && mesh->normals.empty() &&
                 windingPointsInwards(*mesh));
    std::vector<VertexPlacement> placements;
    placements.reserve(mesh->sourceVertexCount);
    for (size_t v = 0; v < mesh->sourceVertexCount; ++v) {
        glm::dvec3 n = flip ? -normals[v] : normals[v];
        glm::dvec3 p(mesh->positions[v]);
        if (glm::length(n) == 0) {
            placements.push_back({p, n, n, /*skip=*/true});
            continue;
        }
        glm::dvec3 t, b;
        orthonormalBasis(n, &t, &b);
        const glm::dvec3 q = offsetOffFloat(p, offset * n);
        if (options.normalIsUp)
            placements.push_back({q, t, n, false});
        else
            placements.push_back({q, n, b, false});
    }
    return placements;
}

}  // namespace pbrt
