// Renders hemicube visibility with OpenGL: the faces of many frames into one R8 target, read
// back once per batch (the seed's limitation was six readbacks per hemicube).
//
// Geometry is uploaded once per scene (world positions relative to the scene's centre, so that
// float precision is spent near the geometry). Each face is drawn with the hemicube definition
// of src/core/hemicube.h: view rows (sAxis, tAxis, -forward) of cubeFaceBasis in the frame's
// axes and a 90-degree square frustum, so that NDC (x, y) = (sc, tc) and glReadPixels pixel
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
#pragma once

#include <cstdint>
#include <vector>

#include "core/mesh.h"
#include "core/transform.h"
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

  private:
    void renderBatch(const Mat4* frames, size_t count, std::vector<std::vector<uint8_t>>& out);

    const GlContext& context_;
    Options options_;
    glm::dvec3 centre_{0.0};
    GlProgram program_;
    GlVertexArray vertexArray_;
    GlBuffer vertices_, indices_;
    GLsizei indexCount_ = 0;
    GlFramebuffer target_;
    GLint matrixUniform_ = -1;
    int capacity_ = 1;
};

}  // namespace pbrt
