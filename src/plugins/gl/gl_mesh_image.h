// Rasterizes a scene's triangle meshes, coloured per vertex, through a pbrt perspective camera
// into a float image: the GL half of the `opengl_prt` integrator, which shades each vertex by
// precomputed radiance transfer and must agree with the ray tracer's image of the same
// per-vertex colours, interpolated barycentrically at each pixel centre.
//
// The view (PerspectiveView) is the perspective camera's (src/plugins/cameras/perspective.cpp):
// a camera-space ray through raster position (x, y) has direction (sx tan(fov/2), sy tan(fov/2),
// 1), with (sx, sy) = ScreenWindow::fromRaster(x, y) (src/core/plugin/camera_util.h): the screen
// window spans [-1, 1] on the shorter image axis, raster y grows downwards, camera +z looks
// forward. The projection maps that camera-space point to raster (x, y) exactly, so GL's sample at
// the centre of pixel (i, j) is the ray through raster (i + 0.5, j + 0.5), and GL's
// perspective-correct interpolation gives the colour at the ray's barycentric coordinates on the
// nearest triangle. The projection also flips y, so GL's row 0 (its bottom row) is raster row 0
// (the top of the image): the readback is already in raster order.
//
// Depth: a 32-bit float depth buffer. With GL 4.5 (glClipControl, GL_ZERO_TO_ONE) the depth is
// reversed (1 at the near plane, 0 at the far plane, GL_GREATER): float depth then resolves about
// 2^-24 of the distance at every distance, whatever the near plane. Without glClipControl the
// standard mapping ([-1, 1], GL_LESS) is used; it resolves far less far away (see near below).
//
// Near and far planes come from the scene bounds (Geometry::surfaceBounds) at each render:
//   far  = 1.01 * the distance from the eye to the farthest corner of the bounds, so no surface
//          is ever clipped by it (every surface point is nearer than its farthest corner);
//   near = max(far * 1e-5, 0.5 * the smallest camera-space depth of the eight corners). The
//          second term is positive only when the whole scene lies in front of the eye; then no
//          surface is nearer than it, and the larger near plane helps the standard depth
//          mapping. Otherwise surfaces nearer than far * 1e-5 along the view axis are clipped
//          away (the ray tracer would still see them): the one disagreement by design.
// Both are reported by lastNear() / lastFar().
//
// Everything here runs on the context's thread (gl_context.h); the GL objects die with the
// renderer, which must be destroyed before the context.
#pragma once

#include <cstdint>
#include <vector>

#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include "core/geometry/mesh.h"
#include "core/geometry/transform.h"
#include "core/plugin/plugin.h"
#include "core/runtime/error.h"
#include "core/scene/params.h"
#include "core/scene/scene_description.h"
#include "gl/gl_context.h"
#include "gl/gl_util.h"

namespace pbrt {

// What the perspective camera needs to turn a raster position into a ray.
struct PerspectiveView {
    Mat4 cameraToWorld{1.0};  // pbrt's camera-to-world (camera looks down +z)
    double fovDegrees = 90;   // across the shorter image axis (of the screen window)
    double screenWindow[4] = {-1, 1, -1, 1};  // x0 x1 y0 y1, as the camera computes it
    int width = 0, height = 0;                // film resolution (the full image)

    // The camera-space direction (not normalized, z = 1) through raster position (x, y),
    // computed as the perspective camera computes it.
    glm::dvec3 cameraDirection(double rasterX, double rasterY) const;
};

// The view the perspective camera builds from its directive's parameters ("fov" or "halffov",
// "frameaspectratio", "screenwindow"), the film and the camera's placement. The screen window is
// camera_util's computeScreenWindow (the camera's own code); the fov rule (fov, else 2 halffov,
// in (0, 180)) is perspective.cpp's and must stay as it is there. Invalid values throw
// SceneError at `directive` (or at the parameter), with the camera's messages.
PerspectiveView perspectiveViewFromParams(const ParamSet& cameraParams, const ImageGeometry& film,
                                          const Mat4& cameraToWorld,
                                          const SourceLocation& directive = {});
// The same from the scene's Camera directive (its parameters and placement).
PerspectiveView perspectiveViewFromCamera(const CameraSpec& camera, const ImageGeometry& film);

class GlMeshImageRenderer {
  public:
    struct Options {
        // Reversed float depth through glClipControl where the context has it (GL 4.5); false
        // always uses the standard mapping (the fallback's test).
        bool reversedDepth = true;
    };

    // Compiles the program on the context's thread. The context's back end is the caller's
    // choice, as for the hemicube renderer: parse `string glbackend` (kGlBackendParam) with
    // parseGlBackend and pass it to GlContext::create. Throws GlError.
    explicit GlMeshImageRenderer(const GlContext& context);
    GlMeshImageRenderer(const GlContext& context, const Options& options);

    // Uploads every TriangleMesh of the geometry (quadrics by their tessellation meshes),
    // positions relative to the centre of the surface bounds. Replaces an earlier upload.
    void upload(const Geometry& geometry);

    // colours[m][v] is the RGB of vertex v of mesh m (one entry per uploaded mesh, one colour
    // per position of that mesh). Returns view.width * view.height RGBA values, pixel (x, y) at
    // y * width + x with row 0 the top of the image: the colour interpolated (perspective
    // correct) at the pixel centre on the nearest triangle, either side, with alpha 1; (0, 0, 0,
    // 0) where no triangle covers the centre. One sample per pixel, a GL_RGBA32F target.
    // Throws GlError for mismatched colours, a film the GL cannot hold, or a GL error.
    std::vector<glm::vec4> render(const std::vector<std::vector<glm::vec3>>& colours,
                                  const PerspectiveView& view);

    size_t triangleCount() const { return indexCount_ / 3; }
    // The planes used by the last render (scene units along the camera's z), and whether its
    // depth was reversed.
    double lastNear() const { return lastNear_; }
    double lastFar() const { return lastFar_; }
    bool lastReversedDepth() const { return lastReversed_; }

    ~GlMeshImageRenderer();
    GlMeshImageRenderer(const GlMeshImageRenderer&) = delete;
    GlMeshImageRenderer& operator=(const GlMeshImageRenderer&) = delete;

  private:
    void ensureTarget(int width, int height);
    void releaseTarget();

    const GlContext& context_;
    Options options_;
    GlProgram program_;
    GlVertexArray vertexArray_;
    GlBuffer positions_, colours_, indices_;
    GLsizei indexCount_ = 0;
    std::vector<size_t> meshVertexCounts_;
    size_t vertexCount_ = 0;
    glm::dvec3 centre_{0.0};
    Bounds3 bounds_;  // surface bounds, world space
    GLint matrixUniform_ = -1;
    // The float colour target and its depth renderbuffer (gl_util's GlFramebuffer has 8-bit
    // colour only).
    GLuint framebuffer_ = 0, colorTexture_ = 0, depthRenderbuffer_ = 0;
    int targetWidth_ = 0, targetHeight_ = 0;
    double lastNear_ = 0, lastFar_ = 0;
    bool lastReversed_ = false;
};

}  // namespace pbrt
