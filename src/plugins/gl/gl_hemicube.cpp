#include "gl/gl_hemicube.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include <meshoptimizer.h>
#include <glm/geometric.hpp>
#include <glm/matrix.hpp>

#include "core/hemicube/hemicube.h"

namespace pbrt {

namespace {

constexpr const char* kVertexShader = R"(#version 330 core
layout(location = 0) in vec3 position;
uniform mat4 faceFromScene;
void main() { gl_Position = faceFromScene * vec4(position, 1.0); }
)";

constexpr const char* kFragmentShader = R"(#version 330 core
layout(location = 0) out vec4 blocked;
void main() { blocked = vec4(1.0); }
)";

// Triangles per meshopt_buildMeshlets call: bounds its scratch memory on huge scenes.
constexpr size_t kMeshletChunkTriangles = size_t(1) << 20;

// Padding of the culling spheres. The sphere itself is exact up to double rounding (relative
// pad). The GL computes clip coordinates in float from float positions (|p| <= |centre| +
// radius, scene-relative) and a float matrix whose translation is about |eye|: each clip
// coordinate can be off by a few 2^-24 of |p| + |eye|, which near the eye is enough to move a
// vertex across a plane. kFloatPad (about 64 * 2^-24) of those magnitudes keeps every
// triangle the GL could draw inside the padded sphere's reach.
constexpr double kRelativePad = 1e-5;
constexpr double kFloatPad = 4e-6;

// Whether a sphere (centre relative to the eye) lies wholly on the negative side of the plane
// through the eye with unit normal n.
bool outside(const glm::dvec3& n, const glm::dvec3& centre, double radius) {
    return glm::dot(n, centre) < -radius;
}

}  // namespace

GlHemicubeRenderer::GlHemicubeRenderer(const GlContext& context, const Geometry& geometry,
                                       const Options& options)
    : context_(context), options_(options) {
    const GladGLContext& gl = context_.gl();
    std::string problem = validateHemicubeResolution(options_.resolution);
    if (!problem.empty()) throw GlError("GL hemicube: " + problem);

    Bounds3 bounds = geometry.surfaceBounds();  // unused vertices do not move the origin
    if (!bounds.empty()) centre_ = 0.5 * (bounds.lower + bounds.upper);
    std::vector<float> positions;
    std::vector<uint32_t> indices;
    for (const TriangleMesh& mesh : geometry.meshes) {
        uint32_t base = static_cast<uint32_t>(positions.size() / 3);
        for (const glm::vec3& p : mesh.positions) {
            glm::dvec3 q = glm::dvec3(p) - centre_;
            positions.push_back(static_cast<float>(q.x));
            positions.push_back(static_cast<float>(q.y));
            positions.push_back(static_cast<float>(q.z));
        }
        for (uint32_t i : mesh.indices) indices.push_back(base + i);
    }
    // Without culling the triangles stay in scene order: the reference shares nothing with the
    // culled path but the triangles themselves.
    if (options_.cull && !options_.perFaceReadback) buildMeshlets(positions, indices);
    indexCount_ = static_cast<GLsizei>(indices.size());

    program_ = GlProgram(gl, "hemicube faces", kVertexShader, kFragmentShader);
    matrixUniform_ = program_.requireUniform("faceFromScene");
    vertexArray_ = GlVertexArray(gl);
    vertexArray_.bind();
    vertices_ = GlBuffer(gl, GL_ARRAY_BUFFER);
    vertices_.upload(positions.data(), positions.size() * sizeof(float));
    indices_ = GlBuffer(gl, GL_ELEMENT_ARRAY_BUFFER);
    indices_.upload(indices.data(), indices.size() * sizeof(uint32_t));
    gl.EnableVertexAttribArray(0);
    gl.VertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 3 * sizeof(float), nullptr);

    GLint maxSize = 0;
    gl.GetIntegerv(GL_MAX_TEXTURE_SIZE, &maxSize);
    const int R = options_.resolution;
    if (faceCount() * R > maxSize)
        throw GlError("GL hemicube: " + std::to_string(faceCount()) + " faces of " +
                      std::to_string(R) + " texels do not fit the GL's largest texture (" +
                      std::to_string(maxSize) + ")");
    capacity_ = std::max(1, std::min(options_.maxBatch, maxSize / R));
    target_ = GlFramebuffer(gl, faceCount() * R, capacity_ * R, GlColorFormat::R8,
                            /*depth=*/false);
    checkGlError(gl, "GL hemicube set-up");
}

void GlHemicubeRenderer::buildMeshlets(const std::vector<float>& positions,
                                       std::vector<uint32_t>& indices) {
    const int maxVertices = options_.meshletVertices, maxTriangles = options_.meshletTriangles;
    if (maxVertices < 3 || maxVertices > 255 || maxTriangles < 4 || maxTriangles > 512 ||
        maxTriangles % 4 != 0)
        throw GlError("GL hemicube: meshlets of " + std::to_string(maxVertices) + " vertices and " +
                      std::to_string(maxTriangles) +
                      " triangles: meshoptimizer takes 3 to 255 vertices and a multiple of 4 up "
                      "to 512 triangles");
    const size_t vertexCount = positions.size() / 3;
    // meshoptimizer clusters in float with squared distances, which overflow for huge scenes
    // (it then returns no meshlets): give it the positions scaled by a power of two that brings
    // the largest coordinate near 1. Only the grouping depends on them.
    float largest = 0;
    for (float x : positions) largest = std::max(largest, std::abs(x));
    std::vector<float> scaled;
    const float* clusterPositions = positions.data();
    if (largest > 0 && std::isfinite(largest) && (largest < 0.5f || largest >= 2.0f)) {
        const float scale = std::ldexp(1.0f, -std::ilogb(largest));
        scaled.resize(positions.size());
        for (size_t k = 0; k < positions.size(); ++k) scaled[k] = positions[k] * scale;
        clusterPositions = scaled.data();
    }
    auto position = [&](uint32_t v) {
        return glm::dvec3(positions[3 * v], positions[3 * v + 1], positions[3 * v + 2]);
    };
    std::vector<uint32_t> ordered;
    ordered.reserve(indices.size());
    // A meshlet of the triangles appended to `ordered` since firstIndex, with its sphere.
    auto addMeshlet = [&](size_t firstIndex) {
        Meshlet out;
        out.firstIndex = static_cast<GLsizei>(firstIndex);
        out.indexCount = static_cast<GLsizei>(ordered.size() - firstIndex);
        Bounds3 box;
        for (size_t k = firstIndex; k < ordered.size(); ++k) box.extend(position(ordered[k]));
        out.centre = 0.5 * (box.lower + box.upper);
        for (size_t k = firstIndex; k < ordered.size(); ++k)
            out.radius = std::max(out.radius, glm::length(position(ordered[k]) - out.centre));
        out.radius +=
            kRelativePad * out.radius + kFloatPad * (glm::length(out.centre) + out.radius);
        meshlets_.push_back(out);
    };
    std::vector<meshopt_Meshlet> meshlets;
    std::vector<unsigned int> meshletVertices;
    std::vector<unsigned char> meshletTriangles;
    for (size_t start = 0; start < indices.size(); start += 3 * kMeshletChunkTriangles) {
        const size_t count = std::min(indices.size() - start, 3 * kMeshletChunkTriangles);
        const size_t bound = meshopt_buildMeshletsBound(count, maxVertices, maxTriangles);
        meshlets.resize(bound);
        meshletVertices.resize(bound * maxVertices);
        meshletTriangles.resize(bound * maxTriangles * 3);
        const size_t built = meshopt_buildMeshlets(
            meshlets.data(), meshletVertices.data(), meshletTriangles.data(),
            indices.data() + start, count, clusterPositions, vertexCount, 3 * sizeof(float),
            maxVertices, maxTriangles, /*cone_weight=*/0.0f);
        // meshoptimizer keeps every triangle (degenerate ones too) and each one's vertex order;
        // should it ever drop one, the chunk falls back to runs of consecutive triangles.
        size_t covered = 0;
        for (size_t m = 0; m < built; ++m)
            covered += 3 * static_cast<size_t>(meshlets[m].triangle_count);
        if (covered != count) {
            for (size_t first = 0; first < count; first += 3 * maxTriangles) {
                const size_t firstIndex = ordered.size();
                const size_t end = std::min(count, first + 3 * maxTriangles);
                ordered.insert(ordered.end(), indices.begin() + start + first,
                               indices.begin() + start + end);
                addMeshlet(firstIndex);
            }
            continue;
        }
        for (size_t m = 0; m < built; ++m) {
            const meshopt_Meshlet& ml = meshlets[m];
            const size_t firstIndex = ordered.size();
            // Global vertex indices, each triangle's vertices in their original order.
            for (size_t k = 0; k < 3 * static_cast<size_t>(ml.triangle_count); ++k)
                ordered.push_back(
                    meshletVertices[ml.vertex_offset + meshletTriangles[ml.triangle_offset + k]]);
            addMeshlet(firstIndex);
        }
    }
    indices.swap(ordered);
}

glm::mat4 GlHemicubeRenderer::faceMatrix(const glm::dvec3 axes[3], const glm::dvec3& eye,
                                         CubeFace face, glm::dvec3* sOut, glm::dvec3* tOut,
                                         glm::dvec3* fwOut) const {
    const CubeFaceBasis basis = cubeFaceBasis(face);
    // The face's basis vectors in scene (world) coordinates.
    auto toWorld = [&](const Vec3& v) { return axes[0] * v.x + axes[1] * v.y + axes[2] * v.z; };
    const glm::dvec3 s = toWorld(basis.sAxis), t = toWorld(basis.tAxis),
                     fw = toWorld(basis.forward);
    // clip = (s.d, t.d, z, fw.d) with d = p - eye; z = 0 (no near plane) or w - 2 near.
    glm::dmat4 m(0.0);  // column-major: m[column][row]
    for (int c = 0; c < 3; ++c) {
        m[c][0] = s[c];
        m[c][1] = t[c];
        m[c][3] = fw[c];
    }
    m[3][0] = -glm::dot(s, eye);
    m[3][1] = -glm::dot(t, eye);
    m[3][3] = -glm::dot(fw, eye);
    if (options_.nearPlane > 0) {
        for (int c = 0; c < 4; ++c) m[c][2] = m[c][3];
        m[3][2] -= 2 * options_.nearPlane;
    }
    *sOut = s;
    *tOut = t;
    *fwOut = fw;
    return glm::mat4(m);
}

void GlHemicubeRenderer::frameAxes(const Mat4& frame, glm::dvec3 axes[3], glm::dvec3* eye) const {
    // Scene-relative frame origin; world -> frame rotation (the frame's axes as rows).
    *eye = glm::dvec3(frame[3]) - centre_;
    for (int a = 0; a < 3; ++a) axes[a] = options_.global ? glm::dvec3(0.0) : glm::dvec3(frame[a]);
    if (options_.global) axes[0].x = axes[1].y = axes[2].z = 1.0;
}

void GlHemicubeRenderer::renderPerFace(const Mat4& frame, std::vector<uint8_t>& out) {
    // The plain way, the benchmarks' baseline: every triangle for every face, and a readback
    // (a wait for the GL) per face.
    const GladGLContext& gl = context_.gl();
    const int R = options_.resolution;
    target_.bind();
    gl.Disable(GL_DEPTH_TEST);
    gl.Disable(GL_CULL_FACE);
    gl.Disable(GL_BLEND);
    gl.Disable(GL_SCISSOR_TEST);
    program_.use();
    vertexArray_.bind();
    glm::dvec3 axes[3], eye;
    frameAxes(frame, axes, &eye);
    out.assign(static_cast<size_t>(faceCount()) * R * R, 0);
    std::vector<uint8_t> pixels(static_cast<size_t>(R) * R);
    for (int f = 0; f < faceCount(); ++f) {
        const CubeFace face = *cubeFaceFromIndex(f);
        glm::dvec3 s, t, fw;
        const glm::mat4 mf = faceMatrix(axes, eye, face, &s, &t, &fw);
        gl.Disable(GL_SCISSOR_TEST);
        gl.ClearColor(0, 0, 0, 0);
        gl.Clear(GL_COLOR_BUFFER_BIT);
        const TexelRange range = options_.global ? fullTexelRange(R) : localTexelRange(face, R);
        gl.Enable(GL_SCISSOR_TEST);
        gl.Viewport(0, 0, R, R);
        gl.Scissor(range.i0, range.j0, range.i1 - range.i0, range.j1 - range.j0);
        gl.UniformMatrix4fv(matrixUniform_, 1, GL_FALSE, &mf[0][0]);
        gl.DrawElements(GL_TRIANGLES, indexCount_, GL_UNSIGNED_INT, nullptr);
        trianglesDrawn_ += indexCount_ / 3;
        gl.Disable(GL_SCISSOR_TEST);
        target_.read(0, 0, R, R, pixels.data());
        for (int j = 0; j < R; ++j)
            for (int i = 0; i < R; ++i)
                out[(static_cast<size_t>(f) * R + j) * R + i] =
                    range.contains(i, j) && pixels[static_cast<size_t>(j) * R + i] ? 1 : 0;
    }
    checkGlError(gl, "GL hemicube render (per face)");
}

std::vector<std::vector<uint8_t>> GlHemicubeRenderer::render(const std::vector<Mat4>& frames) {
    std::vector<std::vector<uint8_t>> out(frames.size());
    if (options_.perFaceReadback) {
        for (size_t k = 0; k < frames.size(); ++k) renderPerFace(frames[k], out[k]);
        return out;
    }
    for (size_t start = 0; start < frames.size(); start += capacity_) {
        size_t count = std::min(frames.size() - start, static_cast<size_t>(capacity_));
        std::vector<std::vector<uint8_t>> batch;
        renderBatch(frames.data() + start, count, batch);
        for (size_t k = 0; k < count; ++k) out[start + k] = std::move(batch[k]);
    }
    return out;
}

void GlHemicubeRenderer::renderBatch(const Mat4* frames, size_t count,
                                     std::vector<std::vector<uint8_t>>& out) {
    const GladGLContext& gl = context_.gl();
    const int R = options_.resolution;
    const int faces = faceCount();
    target_.bind();
    gl.Disable(GL_DEPTH_TEST);
    gl.Disable(GL_CULL_FACE);
    gl.Disable(GL_BLEND);
    gl.Disable(GL_SCISSOR_TEST);
    gl.ClearColor(0, 0, 0, 0);
    gl.Clear(GL_COLOR_BUFFER_BIT);
    gl.Enable(GL_SCISSOR_TEST);
    program_.use();
    vertexArray_.bind();

    const size_t meshletCount = meshlets_.size();
    for (size_t k = 0; k < count; ++k) {
        glm::dvec3 axes[3], eye;
        frameAxes(frames[k], axes, &eye);
        // The translation of the face matrices is about |eye|: its float error pads every
        // sphere of this frame.
        const double eyePad = kFloatPad * glm::length(eye);
        if (options_.cull) {
            // Every drawn texel of a local frame looks strictly above the horizon (the side
            // faces are scissored to their upper halves): a meshlet wholly below it is never
            // drawn. Global frames keep all.
            aboveHorizon_.assign(meshletCount, 1);
            if (!options_.global) {
                const glm::dvec3 up = glm::normalize(axes[2]);
                for (size_t m = 0; m < meshletCount; ++m)
                    aboveHorizon_[m] =
                        !outside(up, meshlets_[m].centre - eye, meshlets_[m].radius + eyePad);
            }
        }
        for (int f = 0; f < faces; ++f) {
            const CubeFace face = *cubeFaceFromIndex(f);
            glm::dvec3 s, t, fw;
            const glm::mat4 mf = faceMatrix(axes, eye, face, &s, &t, &fw);
            gl.UniformMatrix4fv(matrixUniform_, 1, GL_FALSE, &mf[0][0]);
            const int x0 = f * R, y0 = static_cast<int>(k) * R;
            gl.Viewport(x0, y0, R, R);
            TexelRange range = options_.global ? fullTexelRange(R) : localTexelRange(face, R);
            gl.Scissor(x0 + range.i0, y0 + range.j0, range.i1 - range.i0, range.j1 - range.j0);
            if (!options_.cull) {
                gl.DrawElements(GL_TRIANGLES, indexCount_, GL_UNSIGNED_INT, nullptr);
                trianglesDrawn_ += indexCount_ / 3;
                continue;
            }
            // The face's frustum: fw.d >= |s.d| and fw.d >= |t.d| (hence fw.d >= 0), the planes
            // the GL clips against (x = +-w, y = +-w, w = 0).
            const glm::dvec3 planes[5] = {glm::normalize(fw - s), glm::normalize(fw + s),
                                          glm::normalize(fw - t), glm::normalize(fw + t),
                                          glm::normalize(fw)};
            drawCounts_.clear();
            drawOffsets_.clear();
            GLsizei end = -1;  // where the last range drawn ends
            for (size_t m = 0; m < meshletCount; ++m) {
                const Meshlet& ml = meshlets_[m];
                if (!aboveHorizon_[m]) continue;
                const glm::dvec3 c = ml.centre - eye;
                const double r = ml.radius + eyePad;
                bool visible = true;
                for (const glm::dvec3& n : planes) visible = visible && !outside(n, c, r);
                if (!visible) continue;
                if (ml.firstIndex == end) {
                    drawCounts_.back() += ml.indexCount;
                } else {
                    drawCounts_.push_back(ml.indexCount);
                    drawOffsets_.push_back(reinterpret_cast<const void*>(
                        static_cast<uintptr_t>(ml.firstIndex) * sizeof(uint32_t)));
                }
                end = ml.firstIndex + ml.indexCount;
                trianglesDrawn_ += ml.indexCount / 3;
            }
            if (drawCounts_.empty()) continue;
            gl.MultiDrawElements(GL_TRIANGLES, drawCounts_.data(), GL_UNSIGNED_INT,
                                 drawOffsets_.data(), static_cast<GLsizei>(drawCounts_.size()));
        }
    }
    gl.Disable(GL_SCISSOR_TEST);
    std::vector<uint8_t> pixels(static_cast<size_t>(faces) * R * R * count);
    target_.read(0, 0, faces * R, static_cast<int>(count) * R, pixels.data());
    checkGlError(gl, "GL hemicube render");

    // Rows of the atlas (bottom first) hold, for frame k, row j of every face side by side.
    // Only the scissored texels are read: llvmpipe has been seen to write outside the scissor
    // for a triangle within a float ulp of the eye (the below-horizon halves of side faces),
    // and those texels are 0 by definition.
    TexelRange ranges[kCubeFaceCount];
    for (int f = 0; f < faces; ++f)
        ranges[f] = options_.global ? fullTexelRange(R) : localTexelRange(*cubeFaceFromIndex(f), R);
    const size_t rowBytes = static_cast<size_t>(faces) * R;
    out.assign(count, std::vector<uint8_t>(static_cast<size_t>(faces) * R * R));
    for (size_t k = 0; k < count; ++k)
        for (int j = 0; j < R; ++j) {
            const uint8_t* row = pixels.data() + (k * R + j) * rowBytes;
            for (int f = 0; f < faces; ++f)
                for (int i = 0; i < R; ++i)
                    out[k][(static_cast<size_t>(f) * R + j) * R + i] =
                        ranges[f].contains(i, j) && row[f * R + i] ? 1 : 0;
        }
}

}  // namespace pbrt
