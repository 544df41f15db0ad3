// Private to the shape builders: one builder per shape type and the helpers they share.
#pragma once

#include <string>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "core/geometry/mesh.h"
#include "core/scene/scene_description.h"
#include "core/scene/shapes.h"

struct aiScene;
namespace Assimp {
class Importer;
}

namespace pbrt::shapes {

// Everything a builder needs besides the output.
struct BuildContext {
    const ShapeDesc& shape;
    const Mat4& toWorld;
    const ShapeOrigin& origin;
    Diagnostics& diag;
    std::vector<std::string>* filesRead;
    const GeometryBuildOptions& options;
};

void buildTriangleMesh(const BuildContext& ctx, Geometry& out);
void buildBilinearMesh(const BuildContext& ctx, Geometry& out);
void buildPlyMesh(const BuildContext& ctx, Geometry& out);
void buildMeshFile(const BuildContext& ctx, Geometry& out);
void buildLoopSubdiv(const BuildContext& ctx, Geometry& out);
void buildSphere(const BuildContext& ctx, Geometry& out);
void buildDisk(const BuildContext& ctx, Geometry& out);

// ---- assimp, shared by plymesh and meshfile (meshfile.cpp) ----

// Every face index of every mesh below its vertex count (before triangulation, which trusts
// them), else a SceneError at loc.
void checkAssimpFaces(const aiScene* scene, const SourceLocation& loc, const std::string& path);
// Reads the file, checks its faces, triangulates; a SceneError at loc ("cannot read <what>
// '<path>': <assimp's message>") when assimp cannot.
const aiScene* readTriangulated(Assimp::Importer& importer, const std::string& path,
                                const SourceLocation& loc, const std::string& what);

// A triangulated assimp scene's meshes as one object-space mesh.
struct AssimpGeometry {
    std::vector<glm::dvec3> positions, normals;  // normals: only if every mesh has them
    std::vector<glm::dvec2> uvs;                 // the first texture coordinates, likewise
    std::vector<uint32_t> indices;
    size_t skippedFaces = 0;  // points and lines
    unsigned meshCount = 0;   // meshes placed
};
// With nodeTransforms, the meshes the node hierarchy places, depth first, each by its nodes'
// transforms; without, every mesh once in the scene's order, untransformed.
AssimpGeometry gatherAssimpScene(const aiScene* scene, bool nodeTransforms,
                                 const SourceLocation& loc, const std::string& path);
// Checks (finite positions and normals, non-zero normals), transforms to world space and appends
// the mesh; warns for skipped faces and for a file without triangles (nothing appended).
void storeAssimpGeometry(const BuildContext& ctx, AssimpGeometry&& g, const SourceLocation& loc,
                         const std::string& path, bool orderKept, Geometry& out);

// ---- helpers shared by the builders (trianglemesh.cpp) ----

// Marks the parameters every shape may carry and that geometry ignores (alpha, shadowalpha).
void markIgnoredCommon(const ParamSet& params);

// "point3 P": required, non-empty, every coordinate finite (errors name the vertex).
std::vector<glm::dvec3> readPositions(const ShapeDesc& shape);

// "integer indices", groupSize per primitive (3 for triangles, 4 for bilinear patches).
// Optional only when vertexCount == groupSize (then 0..groupSize-1). Errors for a count that
// is not a multiple of groupSize, negative or out-of-range entries (naming the entry, its value
// and the vertex count), at the parameter's location.
std::vector<uint32_t> readIndices(const ShapeDesc& shape, size_t vertexCount, int groupSize);

// Checks indices already read from elsewhere (a file): each < vertexCount.
void checkIndexRange(const std::vector<uint32_t>& indices, size_t vertexCount,
                     const SourceLocation& loc, const std::string& what);

// "normal N": optional; count must match, finite, non-zero (errors name the vertex).
std::vector<glm::dvec3> readNormals(const ShapeDesc& shape, size_t vertexCount);

// "uv" / "st" as flat floats (v2) or point2 (v4): optional; count must match.
std::vector<glm::dvec2> readUVs(const ShapeDesc& shape, size_t vertexCount);

// Transforms object-space positions (and normals, if any) to world space into mesh, checking
// that the results are finite floats. `where` locates errors (the parameter's or shape's).
void storeWorldPositions(const std::vector<glm::dvec3>& positions, const Mat4& toWorld,
                         const SourceLocation& where, TriangleMesh& mesh);
void storeWorldNormals(const std::vector<glm::dvec3>& normals, const Mat4& toWorld,
                       const SourceLocation& where, TriangleMesh& mesh);

// The inverse of toWorld, or a SceneError at the shape's location if it is singular or not
// finite.
Mat4 invertShapeTransform(const ShapeDesc& shape, const Mat4& toWorld);

// Location of a parameter if present, else of the shape.
SourceLocation paramLocation(const ShapeDesc& shape, const char* name);

}  // namespace pbrt::shapes
