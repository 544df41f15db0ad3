// A mesh file as pbrt-bake edits it: its geometry for the bake, and a writer that puts the
// baked values back into a copy of the file, everything else kept as it was.
//
// Formats: PLY (ascii and binary; new vertex properties), OBJ (vertex colours on the `v`
// lines), glTF 2 (.gltf and .glb; new vertex attributes on every primitive). The vertices are
// the file's, in its order: a PLY's vertex element, an OBJ's `v` lines, and each glTF primitive's
// vertices, primitives in mesh order.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <glm/mat3x3.hpp>
#include <glm/vec3.hpp>

#include "bake/bake_values.h"

namespace pbrt::bake {

// The geometry to bake, in one space (the file's scene space: glTF node transforms applied).
struct BakeMesh {
    std::vector<glm::dvec3> positions;
    std::vector<glm::dvec3> normals;  // one per vertex, or empty (the renderer makes them)
    std::vector<uint32_t> triangles;  // 3 per triangle; polygons fanned
    // Geometry that occludes and is not baked (the further placements of a glTF mesh that
    // several nodes use: a mesh holds one value per vertex, its first placement's).
    std::vector<glm::dvec3> occluderPositions;
    std::vector<uint32_t> occluderTriangles;
    // Where a vertex's own (object) space differs: directions times toObject[space[v]].
    std::vector<glm::dmat3> toObject;
    std::vector<uint32_t> space;  // empty: every vertex in the bake's space
};

// What is written back.
struct BakeOutputs {
    bool colour = true;   // grey vertex colour = ambient occlusion
    bool aoFloat = true;  // a float attribute "ao"
    bool bentNormal = true;
    int shOrder = 0;                   // > 0: the SH transfer vector, order^2 floats
    std::string weighting = "cosine";  // for the file's comments
};

class MeshDocument {
  public:
    virtual ~MeshDocument() = default;
    const BakeMesh& mesh() const { return mesh_; }
    // The extensions (".ply", ...) this document can be written as.
    virtual std::vector<std::string> writableExtensions() const = 0;
    // Writes a copy of the file with the values (one per vertex of mesh()); notes collect what
    // the caller should tell the user (what a format cannot hold). Throws std::runtime_error.
    virtual void write(const std::string& path, const std::vector<VertexBake>& values,
                       const BakeOutputs& outputs, std::vector<std::string>& notes) const = 0;
    // What reading found that the user should know before the bake (what is not baked as the
    // file says: normals not used, meshes not placed, ...).
    const std::vector<std::string>& readNotes() const { return readNotes_; }

  protected:
    // Keeps mesh_.normals only if every one is finite and non-zero; otherwise clears them (the
    // renderer's area-weighted normals are used) and says so in readNotes_.
    void keepUsableNormals();

    BakeMesh mesh_;
    std::vector<std::string> readNotes_;
};

// Opens a .ply, .obj, .gltf or .glb file (by its extension). Throws std::runtime_error naming
// the file (and the line or byte where it can) for what cannot be read.
std::unique_ptr<MeshDocument> openMeshDocument(const std::string& path);

std::unique_ptr<MeshDocument> openPly(const std::string& path);
std::unique_ptr<MeshDocument> openObj(const std::string& path);
std::unique_ptr<MeshDocument> openGltf(const std::string& path);

// The whole file, or std::runtime_error.
std::string readWholeFile(const std::string& path);
// Written whole under a temporary name and renamed.
void writeWholeFile(const std::string& path, const std::string& bytes);
// The direction in the vertex's own space, normalized (zero stays zero).
glm::dvec3 toObjectDirection(const BakeMesh& mesh, size_t vertex, const glm::dvec3& direction);

}  // namespace pbrt::bake
