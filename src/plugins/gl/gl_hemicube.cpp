#include "gl/gl_hemicube.h"

#include <algorithm>
#include <cstring>

#include <glm/matrix.hpp>

#include "core/hemicube.h"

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

std::vector<std::vector<uint8_t>> GlHemicubeRenderer::render(const std::vector<Mat4>& frames) {
    std::vector<std::vector<uint8_t>> out(frames.size());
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

    for (size_t k = 0; k < count; ++k) {
        const Mat4& frame = frames[k];
        // Scene-relative frame origin; world -> frame rotation (the frame's axes as rows).
        glm::dvec3 eye = glm::dvec3(frame[3]) - centre_;
        glm::dvec3 axes[3];
        for (int a = 0; a < 3; ++a)
            axes[a] = options_.global ? glm::dvec3(0.0) : glm::dvec3(frame[a]);
        if (options_.global) axes[0].x = axes[1].y = axes[2].z = 1.0;
        for (int f = 0; f < faces; ++f) {
            const CubeFace face = *cubeFaceFromIndex(f);
            const CubeFaceBasis basis = cubeFaceBasis(face);
            // The face's basis vectors in scene (world) coordinates.
            auto toWorld = [&](const Vec3& v) {
                return axes[0] * v.x + axes[1] * v.y + axes[2] * v.z;
            };
            glm::dvec3 s = toWorld(basis.sAxis), t = toWorld(basis.tAxis),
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
            glm::mat4 mf(m);
            gl.UniformMatrix4fv(matrixUniform_, 1, GL_FALSE, &mf[0][0]);
            const int x0 = f * R, y0 = static_cast<int>(k) * R;
            gl.Viewport(x0, y0, R, R);
            TexelRange range = options_.global ? fullTexelRange(R) : localTexelRange(face, R);
            gl.Scissor(x0 + range.i0, y0 + range.j0, range.i1 - range.i0, range.j1 - range.j0);
            gl.DrawElements(GL_TRIANGLES, indexCount_, GL_UNSIGNED_INT, nullptr);
        }
    }
    gl.Disable(GL_SCISSOR_TEST);
    std::vector<uint8_t> pixels(static_cast<size_t>(faces) * R * R * count);
    target_.read(0, 0, faces * R, static_cast<int>(count) * R, pixels.data());
    checkGlError(gl, "GL hemicube render");

    // Rows of the atlas (bottom first) hold, for frame k, row j of every face side by side.
    const size_t rowBytes = static_cast<size_t>(faces) * R;
    out.assign(count, std::vector<uint8_t>(static_cast<size_t>(faces) * R * R));
    for (size_t k = 0; k < count; ++k)
        for (int j = 0; j < R; ++j) {
            const uint8_t* row = pixels.data() + (k * R + j) * rowBytes;
            for (int f = 0; f < faces; ++f)
                for (int i = 0; i < R; ++i)
                    out[k][(static_cast<size_t>(f) * R + j) * R + i] = row[f * R + i] ? 1 : 0;
        }
}

}  // namespace pbrt
