// meshfile: a mesh file in any format assimp reads (OBJ, PLY, glTF 2 .gltf/.glb, FBX, ...),
// placed by its node hierarchy; and the assimp helpers plymesh shares.
//
//   meshfile  string filename   required; relative to the directory of the scene file that
//                               named it (ShapeDesc::baseDirectory) unless absolute
//             alpha, shadowalpha: ignored (marked used)
//
// Every mesh of the file is placed by the product of its node's transforms (root first), in
// the order of a depth-first walk of the nodes (a node's meshes, then its children), and the
// meshes become one TriangleMesh: vertices of the first mesh met, then the second, ... each in
// assimp's order. Faces are triangulated (a quad a b c d becomes a b c, a c d); points and lines
// are skipped with a warning. The source vertices (a sequence_renderer's frames with
// "meshshape") are these, in this order: assimp's vertices of each placement, which are the
// file's for PLY and glTF and one per distinct face corner for OBJ (assimp's OBJ importer). A
// mesh that several nodes use contributes its vertices once for each placement.
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <assimp/Importer.hpp>
#include <glm/matrix.hpp>

#include "core/scene/shapes/shape_builders.h"

namespace pbrt::shapes {

void checkAssimpFaces(const aiScene* scene, const SourceLocation& loc, const std::string& path) {
    for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
        const aiMesh* mesh = scene->mMeshes[m];
        for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
            const aiFace& face = mesh->mFaces[f];
            // (a face of no vertices would also fail an assertion in the triangulation)
            if (face.mNumIndices == 0 || !face.mIndices)
                throwSceneError(loc, "a face of '" + path + "' has no vertices");
            for (unsigned k = 0; k < face.mNumIndices; ++k)
                if (face.mIndices[k] >= mesh->mNumVertices)
                    throwSceneError(loc, "a face of '" + path + "' uses vertex " +
                                             std::to_string(face.mIndices[k]) +
                                             ", but there are only " +
                                             std::to_string(mesh->mNumVertices) + " vertices");
        }
    }
}

const aiScene* readTriangulated(Assimp::Importer& importer, const std::string& path,
                                const SourceLocation& loc, const std::string& what) {
    // Read without post-processing first: assimp's triangulation trusts the face indices, so
    // they are checked before it runs (a damaged file would make it read out of bounds).
    std::FILE* readable = std::fopen(path.c_str(), "rb");
    if (!readable)
        throwSceneError(loc, "cannot read " + what + " '" + path + "': " + std::strerror(errno));
    std::fclose(readable);
    const aiScene* scene = importer.ReadFile(path, 0);
    if (!scene)
        throwSceneError(loc, "cannot read " + what + " '" + path +
                                 "': " + withoutPath(importer.GetErrorString(), path));
    checkAssimpFaces(scene, loc, path);
    scene = importer.ApplyPostProcessing(aiProcess_Triangulate);
    if (!scene)
        throwSceneError(loc, "cannot read " + what + " '" + path +
                                 "': " + withoutPath(importer.GetErrorString(), path));
    return scene;
}

namespace {

Mat4 toMat4(const aiMatrix4x4& m) {
    // assimp's matrices are row-major (a1 a2 a3 a4 is the first row); glm's are column-major.
    return Mat4(m.a1, m.b1, m.c1, m.d1, m.a2, m.b2, m.c2, m.d2, m.a3, m.b3, m.c3, m.d3, m.a4, m.b4,
                m.c4, m.d4);
}

struct Placement {
    unsigned mesh;
    Mat4 toFile;  // the mesh's node transforms, root first
};

void walkNodes(const aiNode* node, const Mat4& parent, std::vector<Placement>& out, int depth) {
    if (!node || depth > 1000) return;  // assimp's own limit is lower; a cycle must not hang
    const Mat4 here = parent * toMat4(node->mTransformation);
    for (unsigned k = 0; k < node->mNumMeshes; ++k) out.push_back({node->mMeshes[k], here});
    for (unsigned c = 0; c < node->mNumChildren; ++c)
        walkNodes(node->mChildren[c], here, out, depth + 1);
}

}  // namespace

AssimpGeometry gatherAssimpScene(const aiScene* scene, bool nodeTransforms,
                                 const SourceLocation& loc, const std::string& path) {
    std::vector<Placement> placements;
    if (nodeTransforms && scene->mRootNode) {
        walkNodes(scene->mRootNode, Mat4(1.0), placements, 0);
    } else {
        for (unsigned m = 0; m < scene->mNumMeshes; ++m) placements.push_back({m, Mat4(1.0)});
    }
    AssimpGeometry g;
    bool hasNormals = !placements.empty(), hasUVs = !placements.empty();
    size_t vertexTotal = 0;
    for (const Placement& p : placements) {
        if (p.mesh >= scene->mNumMeshes)
            throwSceneError(loc, "a node of '" + path + "' uses mesh " + std::to_string(p.mesh) +
                                     ", but there are only " + std::to_string(scene->mNumMeshes));
        const aiMesh* mesh = scene->mMeshes[p.mesh];
        vertexTotal += mesh->mNumVertices;
        hasNormals = hasNormals && mesh->HasNormals();
        hasUVs = hasUVs && mesh->HasTextureCoords(0);
    }
    g.meshCount = static_cast<unsigned>(placements.size());
    g.positions.reserve(vertexTotal);
    if (hasNormals) g.normals.reserve(vertexTotal);
    if (hasUVs) g.uvs.reserve(vertexTotal);
    for (const Placement& p : placements) {
        const aiMesh* mesh = scene->mMeshes[p.mesh];
        const uint32_t base = static_cast<uint32_t>(g.positions.size());
        const bool identity = p.toFile == Mat4(1.0);
        glm::dmat3 normalMatrix(1.0);
        if (!identity && hasNormals) {
            const double det = glm::determinant(glm::dmat3(p.toFile));
            if (!std::isfinite(det) || det == 0)
                throwSceneError(loc, "a node transform of '" + path + "' is singular");
            normalMatrix = glm::transpose(glm::inverse(glm::dmat3(p.toFile)));
        }
        for (unsigned i = 0; i < mesh->mNumVertices; ++i) {
            const aiVector3D& v = mesh->mVertices[i];
            glm::dvec3 position(v.x, v.y, v.z);
            if (!identity) position = glm::dvec3(p.toFile * glm::dvec4(position, 1.0));
            g.positions.push_back(position);
            if (hasNormals) {
                const aiVector3D& n = mesh->mNormals[i];
                glm::dvec3 normal(n.x, n.y, n.z);
                if (!identity) normal = normalMatrix * normal;
                g.normals.push_back(normal);
            }
            if (hasUVs) {
                const aiVector3D& t = mesh->mTextureCoords[0][i];
                g.uvs.push_back({t.x, t.y});
            }
        }
        g.indices.reserve(g.indices.size() + 3 * size_t(mesh->mNumFaces));
        for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
            const aiFace& face = mesh->mFaces[f];
            if (face.mNumIndices != 3) {
                ++g.skippedFaces;
                continue;
            }
            for (int k = 0; k < 3; ++k) {
                const uint32_t index = face.mIndices[k];
                if (index >= mesh->mNumVertices)
                    throwSceneError(loc, "a face of '" + path + "' uses vertex " +
                                             std::to_string(index) + ", but there are only " +
                                             std::to_string(mesh->mNumVertices) + " vertices");
                g.indices.push_back(base + index);
            }
        }
    }
    return g;
}

void storeAssimpGeometry(const BuildContext& ctx, AssimpGeometry&& g, const SourceLocation& loc,
                         const std::string& path, bool orderKept, Geometry& out) {
    if (g.skippedFaces > 0)
        ctx.diag.warning(loc, std::to_string(g.skippedFaces) + " faces of '" + path +
                                  "' are points or lines, not polygons; they are skipped");
    if (g.indices.empty()) {
        ctx.diag.warning(loc, "'" + path + "' has no triangles; nothing is rendered");
        return;
    }
    for (size_t i = 0; i < g.positions.size(); ++i)
        if (!std::isfinite(g.positions[i].x) || !std::isfinite(g.positions[i].y) ||
            !std::isfinite(g.positions[i].z))
            throwSceneError(loc,
                            "vertex " + std::to_string(i) + " of '" + path + "' is not finite");
    for (size_t i = 0; i < g.normals.size(); ++i) {
        const glm::dvec3& n = g.normals[i];
        if (!std::isfinite(n.x) || !std::isfinite(n.y) || !std::isfinite(n.z))
            throwSceneError(loc, "the normal of vertex " + std::to_string(i) + " of '" + path +
                                     "' is not finite");
        if (n == glm::dvec3(0.0))
            throwSceneError(loc, "the normal of vertex " + std::to_string(i) + " of '" + path +
                                     "' has zero length");
    }
    TriangleMesh mesh;
    mesh.origin = ctx.origin;
    storeWorldPositions(g.positions, ctx.toWorld, loc, mesh);
    if (!g.normals.empty()) {
        invertShapeTransform(ctx.shape, ctx.toWorld);
        storeWorldNormals(g.normals, ctx.toWorld, loc, mesh);
    }
    mesh.uvs.resize(g.uvs.size());
    for (size_t i = 0; i < g.uvs.size(); ++i) mesh.uvs[i] = glm::vec2(g.uvs[i]);
    mesh.indices = std::move(g.indices);
    mesh.sourceVertexCount = orderKept ? g.positions.size() : 0;
    out.meshes.push_back(std::move(mesh));
}

void buildMeshFile(const BuildContext& ctx, Geometry& out) {
    const ShapeDesc& shape = ctx.shape;
    const ParamSet& params = shape.params;
    markIgnoredCommon(params);
    const std::string filename = params.getString("filename", "");
    const SourceLocation loc = paramLocation(shape, "filename");
    if (filename.empty())
        throwSceneError(loc, "shape 'meshfile' needs parameter 'string filename'");
    std::filesystem::path path(filename);
    if (path.is_relative() && !shape.baseDirectory.empty())
        path = std::filesystem::path(shape.baseDirectory) / path;
    const std::string pathString = path.string();
    std::error_code error;
    if (!std::filesystem::is_regular_file(path, error))
        throwSceneError(
            loc, "cannot read mesh file '" + pathString + "': " +
                     (std::filesystem::exists(path, error) ? "it is not a file" : "no such file"));

    Assimp::Importer importer;
    const aiScene* scene = readTriangulated(importer, pathString, loc, "mesh file");
    if (ctx.filesRead) ctx.filesRead->push_back(pathString);
    AssimpGeometry g = gatherAssimpScene(scene, true, loc, pathString);
    storeAssimpGeometry(ctx, std::move(g), loc, pathString, true, out);
}

}  // namespace pbrt::shapes
