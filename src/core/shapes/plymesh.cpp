// plymesh: a PLY file read through assimp.
//
//   plymesh  string filename   required; relative to the directory of the scene file that
//                              named it (ShapeDesc::baseDirectory) unless absolute
//            displacement, edgelength, alpha, shadowalpha: ignored (marked used)
//
// Vertex order: assimp 5.2's PLY importer, with aiProcess_Triangulate as the only
// post-processing step, returns one mesh whose vertices are the file's vertex element in file
// order, count included (unreferenced vertices too); triangulation only splits faces (a quad
// a b c d becomes a b c, a c d). tests/core/shapes_test.cpp checks this on ascii and binary
// files. The builder also reads the PLY header itself and compares its vertex count with
// assimp's: should they ever differ (another assimp version, a file assimp splits into several
// meshes), the mesh is still built, with sourceVertexCount 0 and a warning that its vertices do
// not correspond to the file's.
//
// Faces that are not polygons (points, lines) are skipped with a warning. Face indices are
// checked against the vertex count (assimp does not check them without ValidateDataStructure).
#include <cmath>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>

#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <assimp/Importer.hpp>

#include "core/shapes/shape_builders.h"

namespace pbrt::shapes {

namespace {

struct PlyHeader {
    bool isPly = false;
    std::optional<size_t> vertexCount;
};

// Reads the ascii header (it is ascii in binary files too) up to end_header.
PlyHeader readPlyHeader(const std::string& path) {
    PlyHeader header;
    std::ifstream in(path, std::ios::binary);
    std::string line;
    for (int lineNumber = 0; lineNumber < 100000 && std::getline(in, line); ++lineNumber) {
        if (!line.empty() && line.back() == '\r') line.pop_back();
        if (lineNumber == 0) {
            header.isPly = line == "ply" || line == "PLY";
            if (!header.isPly) return header;
            continue;
        }
        std::istringstream words(line);
        std::string keyword, element;
        words >> keyword;
        if (keyword == "end_header") break;
        if (keyword == "element") {
            size_t count = 0;
            if (words >> element >> count && element == "vertex") header.vertexCount = count;
        }
    }
    return header;
}

}  // namespace

void buildPlyMesh(const BuildContext& ctx, Geometry& out) {
    const ShapeDesc& shape = ctx.shape;
    const ParamSet& params = shape.params;
    markIgnoredCommon(params);
    params.markUsed("displacement");
    params.markUsed("edgelength");
    const std::string filename = params.getString("filename", "");
    const SourceLocation loc = paramLocation(shape, "filename");
    if (filename.empty()) throwSceneError(loc, "shape 'plymesh' needs parameter 'string filename'");
    std::filesystem::path path(filename);
    if (path.is_relative() && !shape.baseDirectory.empty())
        path = std::filesystem::path(shape.baseDirectory) / path;
    const std::string pathString = path.string();

    Assimp::Importer importer;
    const aiScene* scene = importer.ReadFile(pathString, aiProcess_Triangulate);
    if (!scene)
        throwSceneError(loc,
                        "cannot read PLY file '" + pathString + "': " + importer.GetErrorString());
    if (ctx.filesRead) ctx.filesRead->push_back(pathString);
    const PlyHeader header = readPlyHeader(pathString);
    if (!header.isPly)
        throwSceneError(loc,
                        "'" + pathString + "' is not a PLY file (it does not start with 'ply')");

    size_t vertexTotal = 0;
    bool hasNormals = scene->mNumMeshes > 0, hasUVs = scene->mNumMeshes > 0;
    for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
        const aiMesh* mesh = scene->mMeshes[m];
        vertexTotal += mesh->mNumVertices;
        hasNormals = hasNormals && mesh->HasNormals();
        hasUVs = hasUVs && mesh->HasTextureCoords(0);
    }
    const bool orderKept = scene->mNumMeshes == 1 && header.vertexCount == vertexTotal;
    if (!orderKept && vertexTotal > 0)
        ctx.diag.warning(loc, "assimp read " + std::to_string(vertexTotal) + " vertices in " +
                                  std::to_string(scene->mNumMeshes) + " meshes from '" +
                                  pathString + "', whose header declares " +
                                  (header.vertexCount ? std::to_string(*header.vertexCount)
                                                      : std::string("no vertex count")) +
                                  ": its vertices do not correspond to the file's "
                                  "(sourceVertexCount 0)");

    std::vector<glm::dvec3> positions, normals;
    std::vector<glm::dvec2> uvs;
    std::vector<uint32_t> indices;
    positions.reserve(vertexTotal);
    if (hasNormals) normals.reserve(vertexTotal);
    if (hasUVs) uvs.reserve(vertexTotal);
    size_t skippedFaces = 0;
    for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
        const aiMesh* mesh = scene->mMeshes[m];
        const uint32_t base = static_cast<uint32_t>(positions.size());
        for (unsigned i = 0; i < mesh->mNumVertices; ++i) {
            const aiVector3D& p = mesh->mVertices[i];
            positions.push_back({p.x, p.y, p.z});
            if (hasNormals) {
                const aiVector3D& n = mesh->mNormals[i];
                normals.push_back({n.x, n.y, n.z});
            }
            if (hasUVs) {
                const aiVector3D& t = mesh->mTextureCoords[0][i];
                uvs.push_back({t.x, t.y});
            }
        }
        indices.reserve(indices.size() + 3 * size_t(mesh->mNumFaces));
        for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
            const aiFace& face = mesh->mFaces[f];
            if (face.mNumIndices != 3) {
                ++skippedFaces;
                continue;
            }
            for (int k = 0; k < 3; ++k) {
                uint32_t index = face.mIndices[k];
                if (index >= mesh->mNumVertices)
                    throwSceneError(loc, "a face of '" + pathString + "' uses vertex " +
                                             std::to_string(index) + ", but there are only " +
                                             std::to_string(mesh->mNumVertices) + " vertices");
                indices.push_back(base + index);
            }
        }
    }
    if (skippedFaces > 0)
        ctx.diag.warning(loc, std::to_string(skippedFaces) + " faces of '" + pathString +
                                  "' are points or lines, not polygons; they are skipped");
    if (indices.empty()) {
        ctx.diag.warning(loc, "'" + pathString + "' has no triangles; nothing is rendered");
        return;
    }
    for (size_t i = 0; i < positions.size(); ++i)
        if (!std::isfinite(positions[i].x) || !std::isfinite(positions[i].y) ||
            !std::isfinite(positions[i].z))
            throwSceneError(
                loc, "vertex " + std::to_string(i) + " of '" + pathString + "' is not finite");
    for (size_t i = 0; i < normals.size(); ++i) {
        const glm::dvec3& n = normals[i];
        if (!std::isfinite(n.x) || !std::isfinite(n.y) || !std::isfinite(n.z))
            throwSceneError(loc, "the normal of vertex " + std::to_string(i) + " of '" +
                                     pathString + "' is not finite");
        if (n == glm::dvec3(0.0))
            throwSceneError(loc, "the normal of vertex " + std::to_string(i) + " of '" +
                                     pathString + "' has zero length");
    }

    TriangleMesh mesh;
    mesh.origin = ctx.origin;
    storeWorldPositions(positions, ctx.toWorld, loc, mesh);
    if (!normals.empty()) {
        invertShapeTransform(shape, ctx.toWorld);
        storeWorldNormals(normals, ctx.toWorld, loc, mesh);
    }
    mesh.uvs.resize(uvs.size());
    for (size_t i = 0; i < uvs.size(); ++i) mesh.uvs[i] = glm::vec2(uvs[i]);
    mesh.indices = std::move(indices);
    mesh.sourceVertexCount = orderKept ? positions.size() : 0;
    out.meshes.push_back(std::move(mesh));
}

}  // namespace pbrt::shapes
