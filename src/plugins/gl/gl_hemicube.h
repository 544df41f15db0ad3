// Renders hemicube visibility with OpenGL: the faces of many frames into one R8 target, read
// back once per batch (the seed's limitation was six readbacks per hemicube).
//
// Geometry is uploaded once per scene (world positions relative to the scene's centre, so that
// float precision is spent near the geometry). Each face is drawn with the hemicube definition
// of src/core/hemicube/hemicube.h: view rows (sAxis, tAxis, -forward) of cubeFaceBasis in the
// frame's axes and a 90-degree square frustum, so that NDC (x, y) = (sc, tc) and glReadPixels pixel
// (i, j) (row 0 at the bottom) is texel (i, j). A fragment means "blocked": the target is
// cleared to 0 and every triangle drawn with 1, with no depth test (visibility is binary, the
// nearest occluder does not matter).
//
// Near plane: by default there is none. Clip-space z is 0, so only the four side planes clip,
// and they also remove everything behind the eye (w <= 0): every triangle in front of the eye
// is drawn, as a ray from the eye would hit it, and nothing close to the eye is lost. With
// `nearPlane` > 0, geometry nearer than that distance along the face's axis is clipped away
// (the classic hemicube near plane; it lets occluders closer than about near * sqrt(3) vanish
// at the face corners).
//
// Local frames draw only the texels above the horizon (the top face and, by scissor, the upper
// halves of the four side faces); global frames all six faces.
//
// Culling (Options::cull, on by default): the index buffer is laid out in meshlets
// (meshoptimizer: up to 64 vertices and 124 triangles, spatially compact), each with a bounding
// sphere computed in double precision from the uploaded float positions and padded for the
// float error of the GL's clip coordinates. A face draws, with one glMultiDrawElements of the
// merged runs, only the meshlets whose sphere is not wholly outside one of its four side
// planes (or behind the eye) and, for a local frame, not wholly below the horizon (every drawn
// texel's centre lies strictly above it). A skipped triangle lies outside that plane by more
// than the GL's rounding can move its vertices, so the GL would have clipped it away or kept
// it off every drawn texel: every map is bit-identical to drawing everything (cull = false,
// the reference, in scene order). No back-face or cone culling: both sides of a triangle
// block.
#pragma once

#include <cstdint>
#include <vector>

#include "core/geometry/mesh.h"
#include "core/geometry/transform.h"
#include "core/hemicube/hemicube.h"
#include "gl/gl_context.h"
#include "gl/gl_util.h"

namespace pbrt {

class GlHemicubeRenderer {
  public:
    struct Options {
        int resolution = 32;   // texels per face side (even)
        bool global = false;   // world axes, six faces; else local, five (upper halves)
        double nearPlane = 0;  // scene units; 0 = no near plane
        int maxBatch = 64;     // frames per target and readback
        bool cull = true;      // per-face meshlet culling; false draws every triangle per face
        // The plain way (the benchmarks' baseline, and a test's reference): each face of each
        // frame drawn whole and read back on its own; no batching, no culling.
        bool perFaceReadback = false;
        // Meshlet limits (meshoptimizer's: 3..255 vertices, triangles a multiple of 4 up to
        // 512). Tests use 3 and 4 for one-triangle meshlets, with spheres tight on each one.
        int meshletVertices = 64;
        int meshletTriangles = 124;
    };

    // Uploads the geometry (on the context's thread). Throws GlError.
    GlHemicubeRenderer(const GlContext& context, const Geometry& geometry, const Options& options);

    int faceCount() const { return options_.global ? 6 : 5; }
    int resolution() const { return options_.resolution; }
    // Frames that fit in one target (and readback): at most maxBatch, limited by the GL's
    // largest texture.
    int batchCapacity() const { return capacity_; }

    // For each frame (its camera-to-world: columns x, y, z = view, origin), faceCount() faces of
    // R*R bytes, face-major and row-major (index (face * R + j) * R + i), 1 where blocked. Below
    // the horizon of a local frame: 0 (never drawn). Any number of frames; one readback per
    // batchCapacity() of them.
    std::vector<std::vector<uint8_t>> render(const std::vector<Mat4>& cameraToWorld);

    size_t triangleCount() const { return indexCount_ / 3; }
    size_t meshletCount() const { return meshlets_.size(); }
    // Triangles submitted to the GL, summed over every face of every render so far.
    int64_t trianglesDrawn() const { return trianglesDrawn_; }

  private:
    // A run of the index buffer with a sphere (scene-relative) holding all its vertices, the
    // radius already padded for float rounding (kFloatPad in gl_hemicube.cpp).
    struct Meshlet {
        glm::dvec3 centre{0.0};
        double radius = 0;
        GLsizei firstIndex = 0, indexCount = 0;
    };

    // Fills meshlets_ and rewrites `indices` (3 per triangle) in meshlet order.
    void buildMeshlets(const std::vector<float>& positions, std::vector<uint32_t>& indices);
    void renderBatch(const Mat4* frames, size_t count, std::vector<std::vector<uint8_t>>& out);
    void renderPerFace(const Mat4& frame, std::vector<uint8_t>& out);
    // The frame's axes (world axes for a global frame) and its origin relative to centre_.
    void frameAxes(const Mat4& frame, glm::dvec3 axes[3], glm::dvec3* eye) const;
    // The face's clip-from-scene matrix, and its s, t and forward axes in scene coordinates.
    glm::mat4 faceMatrix(const glm::dvec3 axes[3], const glm::dvec3& eye, CubeFace face,
                         glm::dvec3* s, glm::dvec3* t, glm::dvec3* forward) const;

    const GlContext& context_;
    Options options_;
    glm::dvec3 centre_{0.0};
    GlProgram program_;
    GlVertexArray vertexArray_;
    GlBuffer vertices_, indices_;
    GLsizei indexCount_ = 0;
    std::vector<Meshlet> meshlets_;  // in index-buffer order, covering it
    int64_t trianglesDrawn_ = 0;
    // Per-face scratch: which meshlets survive the horizon, and the merged ranges drawn.
    std::vector<uint8_t> aboveHorizon_;
    std::vector<GLsizei> drawCounts_;
    std::vector<const void*> drawOffsets_;
    GlFramebuffer target_;
    GLint matrixUniform_ = -1;
    int capacity_ = 1;
};

}  // namespace pbrt
