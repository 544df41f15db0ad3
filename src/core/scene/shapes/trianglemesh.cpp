// trianglemesh and bilinearmesh, and the checks every mesh-like shape shares.
//
//   trianglemesh  point3 P            required
//                 integer indices     3 a triangle; optional when P has exactly 3 vertices
//                 normal N            optional, one a vertex
//                 float uv / float st optional, 2 floats a vertex (v2); or point2 uv (v4)
//                 vector S, float/texture alpha, shadowalpha, integer faceIndices: ignored
//   bilinearmesh  point3 P            required
//                 integer indices     4 a patch (p00 p10 p01 p11); optional for 4 vertices
//                 normal N, point2 uv optional; integer faceIndices ignored
//
// Positions are transformed in double and stored as float; normals by the inverse transpose,
// normalized. Vertex order is the file's, so sourceVertexCount is the vertex count.
#include <cmath>
#include <cstdio>

#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>
#include <glm/matrix.hpp>

#include "core/scene/shapes/shape_builders.h"

namespace pbrt::shapes {

namespace {

std::string num(double v) {
    char buf[32];
    if (v == std::floor(v) && std::abs(v) < 1e15)
        std::snprintf(buf, sizeof buf, "%.0f", v);
    else
        std::snprintf(buf, sizeof buf, "%.9g", v);
    return buf;
}

std::string vec(const glm::dvec3& v) {
    return "(" + num(v.x) + ", " + num(v.y) + ", " + num(v.z) + ")";
}

bool finite3(const glm::dvec3& v) {
    return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

bool finite3(const glm::vec3& v) {
    return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

std::string needs(const ShapeDesc& shape, const char* declaration) {
    return "shape '" + shape.type + "' needs parameter '" + declaration + "'";
}

}  // namespace

SourceLocation paramLocation(const ShapeDesc& shape, const char* name) {
    const Param* p = shape.params.find(name);
    return p && p->location.valid() ? p->location : shape.location;
}

void markIgnoredCommon(const ParamSet& params) {
    params.markUsed("alpha");
    params.markUsed("shadowalpha");
}

std::vector<glm::dvec3> readPositions(const ShapeDesc& shape) {
    std::vector<glm::dvec3> positions = shape.params.getPoint3s("P");
    if (positions.empty()) throwSceneError(paramLocation(shape, "P"), needs(shape, "point3 P"));
    for (size_t i = 0; i < positions.size(); ++i)
        if (!finite3(positions[i]))
            throwSceneError(paramLocation(shape, "P"), "'point3 P' vertex " + std::to_string(i) +
                                                           " is not finite " + vec(positions[i]));
    return positions;
}

void checkIndexRange(const std::vector<uint32_t>& indices, size_t vertexCount,
                     const SourceLocation& loc, const std::string& what) {
    for (size_t i = 0; i < indices.size(); ++i)
        if (indices[i] >= vertexCount)
            throwSceneError(loc, what + " entry " + std::to_string(i) + " is " +
                                     std::to_string(indices[i]) + ", but there are only " +
                                     std::to_string(vertexCount) + " vertices (0 to " +
                                     std::to_string(vertexCount - 1) + ")");
}

std::vector<uint32_t> readIndices(const ShapeDesc& shape, size_t vertexCount, int groupSize) {
    const Param* param = shape.params.find("indices");
    if (!param) {
        if (vertexCount == static_cast<size_t>(groupSize)) {
            std::vector<uint32_t> implicit(groupSize);
            for (int i = 0; i < groupSize; ++i) implicit[i] = i;
            return implicit;
        }
        throwSceneError(shape.location, needs(shape, "integer indices"));
    }
    // Values are checked as written: getInts would cast huge or fractional values to int first.
    if (param->type != ParamType::Integer) shape.params.getInts("indices");  // throws type error
    shape.params.markUsed("indices");
    const std::vector<double>& raw = param->numbers;
    const SourceLocation& loc = param->location;
    if (raw.empty())
        throwSceneError(loc, "'integer indices' of shape '" + shape.type + "' is empty");
    if (raw.size() % groupSize != 0)
        throwSceneError(loc, "'integer indices' of shape '" + shape.type + "' has " +
                                 std::to_string(raw.size()) + " entries, not a multiple of " +
                                 std::to_string(groupSize));
    std::vector<uint32_t> indices(raw.size());
    for (size_t i = 0; i < raw.size(); ++i) {
        double v = raw[i];
        if (v < 0)
            throwSceneError(loc, "'integer indices' entry " + std::to_string(i) + " is " + num(v) +
                                     " (negative); there are " + std::to_string(vertexCount) +
                                     " vertices (0 to " + std::to_string(vertexCount - 1) + ")");
        if (!(v < static_cast<double>(vertexCount)) || v != std::floor(v))
            throwSceneError(loc, "'integer indices' entry " + std::to_string(i) + " is " + num(v) +
                                     ", but there are only " + std::to_string(vertexCount) +
                                     " vertices (0 to " + std::to_string(vertexCount - 1) + ")");
        indices[i] = static_cast<uint32_t>(v);
    }
    return indices;
}

std::vector<glm::dvec3> readNormals(const ShapeDesc& shape, size_t vertexCount) {
    std::vector<glm::dvec3> normals = shape.params.getNormal3s("N");
    if (!shape.params.has("N")) return normals;
    const SourceLocation loc = paramLocation(shape, "N");
    if (normals.size() != vertexCount)
        throwSceneError(loc, "'normal N' has " + std::to_string(normals.size()) +
                                 " normals, but 'point3 P' has " + std::to_string(vertexCount) +
                                 " vertices");
    for (size_t i = 0; i < normals.size(); ++i) {
        if (!finite3(normals[i]))
            throwSceneError(loc, "'normal N' of vertex " + std::to_string(i) + " is not finite " +
                                     vec(normals[i]));
        if (normals[i] == glm::dvec3(0.0))
            throwSceneError(loc, "'normal N' of vertex " + std::to_string(i) + " has zero length");
    }
    return normals;
}

std::vector<glm::dvec2> readUVs(const ShapeDesc& shape, size_t vertexCount) {
    const bool hasUV = shape.params.has("uv");
    if (!hasUV && !shape.params.has("st")) return {};
    const char* name = hasUV ? "uv" : "st";
    if (hasUV) shape.params.markUsed("st");  // both given: uv wins, as in pbrt
    std::vector<glm::dvec2> uvs = shape.params.getPoint2s(name);
    const Param* p = shape.params.find(name);
    if (uvs.size() != vertexCount)
        throwSceneError(p->location, "'" + p->declaration() + "' has " +
                                         std::to_string(uvs.size()) +
                                         " pairs, but 'point3 P' has " +
                                         std::to_string(vertexCount) + " vertices");
    for (size_t i = 0; i < uvs.size(); ++i)
        if (!std::isfinite(uvs[i].x) || !std::isfinite(uvs[i].y))
            throwSceneError(p->location, "'" + p->declaration() + "' of vertex " +
                                             std::to_string(i) + " is not finite");
    return uvs;
}

Mat4 invertShapeTransform(const ShapeDesc& shape, const Mat4& toWorld) {
    if (!isFinite(toWorld))
        throwSceneError(shape.location,
                        "the transform of shape '" + shape.type + "' is not finite");
    double det = glm::determinant(glm::dmat3(toWorld));
    if (!(std::abs(det) > 0) || !std::isfinite(det))
        throwSceneError(shape.location,
                        "the transform of shape '" + shape.type + "' is singular (a zero scale?)");
    Mat4 inverse = glm::inverse(toWorld);
    if (!isFinite(inverse))
        throwSceneError(shape.location,
                        "the transform of shape '" + shape.type + "' cannot be inverted");
    return inverse;
}

void storeWorldPositions(const std::vector<glm::dvec3>& positions, const Mat4& toWorld,
                         const SourceLocation& where, TriangleMesh& mesh) {
    if (!isFinite(toWorld)) throwSceneError(where, "the transform of this shape is not finite");
    mesh.positions.resize(positions.size());
    const bool affine =
        toWorld[0][3] == 0 && toWorld[1][3] == 0 && toWorld[2][3] == 0 && toWorld[3][3] == 1;
    for (size_t i = 0; i < positions.size(); ++i) {
        glm::dvec3 w = affine ? glm::dvec3(toWorld * glm::dvec4(positions[i], 1.0))
                              : transformPoint(toWorld, positions[i]);
        glm::vec3 f(w);
        if (!finite3(f))
            throwSceneError(where, "vertex " + std::to_string(i) + " " + vec(positions[i]) +
                                       " is outside the float range once transformed to world "
                                       "space " +
                                       vec(w));
        mesh.positions[i] = f;
    }
}

void storeWorldNormals(const std::vector<glm::dvec3>& normals, const Mat4& toWorld,
                       const SourceLocation& where, TriangleMesh& mesh) {
    if (normals.empty()) return;
    glm::dmat3 m = glm::transpose(glm::inverse(glm::dmat3(toWorld)));
    mesh.normals.resize(normals.size());
    for (size_t i = 0; i < normals.size(); ++i) {
        glm::dvec3 n = m * normals[i];
        double len = glm::length(n);
        if (!(len > 0) || !std::isfinite(len))
            throwSceneError(where, "the normal of vertex " + std::to_string(i) + " " +
                                       vec(normals[i]) +
                                       " has no direction once transformed to world space");
        mesh.normals[i] = glm::vec3(n / len);
    }
}

namespace {

// Shared by trianglemesh and bilinearmesh once the triangles are known.
void finishMesh(const BuildContext& ctx, const std::vector<glm::dvec3>& positions,
                const std::vector<glm::dvec3>& normals, const std::vector<glm::dvec2>& uvs,
                std::vector<uint32_t> indices, Geometry& out) {
    TriangleMesh mesh;
    mesh.origin = ctx.origin;
    storeWorldPositions(positions, ctx.toWorld, paramLocation(ctx.shape, "P"), mesh);
    if (!normals.empty()) {
        invertShapeTransform(ctx.shape, ctx.toWorld);
        storeWorldNormals(normals, ctx.toWorld, paramLocation(ctx.shape, "N"), mesh);
    }
    mesh.uvs.resize(uvs.size());
    for (size_t i = 0; i < uvs.size(); ++i) mesh.uvs[i] = glm::vec2(uvs[i]);
    mesh.indices = std::move(indices);
    mesh.sourceVertexCount = positions.size();
    out.meshes.push_back(std::move(mesh));
}

}  // namespace

void buildTriangleMesh(const BuildContext& ctx, Geometry& out) {
    const ParamSet& params = ctx.shape.params;
    markIgnoredCommon(params);
    params.markUsed("S");
    params.markUsed("faceIndices");
    std::vector<glm::dvec3> positions = readPositions(ctx.shape);
    std::vector<uint32_t> indices = readIndices(ctx.shape, positions.size(), 3);
    std::vector<glm::dvec3> normals = readNormals(ctx.shape, positions.size());
    std::vector<glm::dvec2> uvs = readUVs(ctx.shape, positions.size());
    finishMesh(ctx, positions, normals, uvs, std::move(indices), out);
}

void buildBilinearMesh(const BuildContext& ctx, Geometry& out) {
    const ParamSet& params = ctx.shape.params;
    markIgnoredCommon(params);
    params.markUsed("faceIndices");
    std::vector<glm::dvec3> positions = readPositions(ctx.shape);
    std::vector<uint32_t> patches = readIndices(ctx.shape, positions.size(), 4);
    std::vector<glm::dvec3> normals = readNormals(ctx.shape, positions.size());
    std::vector<glm::dvec2> uvs = readUVs(ctx.shape, positions.size());
    // Patch (p00, p10, p01, p11): its boundary runs p00 -> p10 -> p11 -> p01, and the
    // triangles (p00, p10, p11), (p00, p11, p01) keep the orientation of dp/du x dp/dv.
    std::vector<uint32_t> indices;
    indices.reserve(patches.size() / 4 * 6);
    for (size_t i = 0; i < patches.size(); i += 4) {
        uint32_t p00 = patches[i], p10 = patches[i + 1], p01 = patches[i + 2], p11 = patches[i + 3];
        indices.insert(indices.end(), {p00, p10, p11, p00, p11, p01});
    }
    finishMesh(ctx, positions, normals, uvs, std::move(indices), out);
}

}  // namespace pbrt::shapes
