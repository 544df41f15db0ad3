#include "gl/gl_mesh_image.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include <glm/geometric.hpp>
#include <glm/mat4x4.hpp>
#include <glm/matrix.hpp>

#include "core/plugin/camera_util.h"
#include "core/runtime/suggest.h"

namespace pbrt {

namespace {

constexpr const char* kVertexShader = R"(#version 330 core
layout(location = 0) in vec3 position;
layout(location = 1) in vec3 colour;
uniform mat4 clipFromScene;
smooth out vec3 vertexColour;
void main() {
    vertexColour = colour;
    gl_Position = clipFromScene * vec4(position, 1.0);
}
)";

// Perspective-correct ("smooth") interpolation of the vertex colours; alpha 1 marks coverage.
constexpr const char* kFragmentShader = R"(#version 330 core
smooth in vec3 vertexColour;
layout(location = 0) out vec4 radiance;
void main() { radiance = vec4(vertexColour, 1.0); }
)";

// The rows of perspective.cpp's parameter table that the view reads, with the same defaults:
// computeScreenWindow reads "frameaspectratio" and "screenwindow" through PluginParams.
const PluginInfo& perspectiveViewParams() {
    static const PluginInfo kInfo{
        PluginCategory::Camera,
        "perspective",
        "the perspective camera's view, for the GL mesh image renderer",
        {{"float", "fov", "90", "field of view in degrees, across the shorter image axis"},
         {"float", "halffov", "", "half the field of view (pbrt-v1); used if fov is absent"},
         {"float", "frameaspectratio", "", "overrides the film's aspect ratio"},
         {"float", "screenwindow", "", "xmin xmax ymin ymax of the screen window"}},
        {},
        {}};
    return kInfo;
}

}  // namespace

glm::dvec3 PerspectiveView::cameraDirection(double rasterX, double rasterY) const {
    // perspective.cpp's generateRays, pinhole case.
    const ScreenWindow window{screenWindow[0], screenWindow[1], screenWindow[2], screenWindow[3]};
    ImageGeometry film;
    film.xResolution = width;
    film.yResolution = height;
    const double tanHalfFov = std::tan(fovDegrees * M_PI / 360.0);
    const glm::dvec2 screen = window.fromRaster(rasterX, rasterY, film);
    return {screen.x * tanHalfFov, screen.y * tanHalfFov, 1.0};
}

PerspectiveView perspectiveViewFromParams(const ParamSet& cameraParams, const ImageGeometry& film,
                                          const Mat4& cameraToWorld,
                                          const SourceLocation& directive) {
    const PluginParams params(cameraParams, perspectiveViewParams(), directive);
    // The fov rule of PerspectiveCamera::create (perspective.cpp); keep the two the same.
    double fov = params.getFloat("fov");
    if (!params.has("fov") && params.has("halffov")) fov = 2 * params.getFloat("halffov");
    if (!(fov > 0 && fov < 180))
        params.fail(params.has("fov") ? "fov" : "halffov",
                    "field of view must be between 0 and 180 degrees, got " + std::to_string(fov));
    if (film.xResolution <= 0 || film.yResolution <= 0)
        throwSceneError(directive, "the GL mesh image needs a film with pixels, got " +
                                       std::to_string(film.xResolution) + "x" +
                                       std::to_string(film.yResolution));
    const ScreenWindow window = computeScreenWindow(params, film);  // the camera's own code
    PerspectiveView view;
    view.cameraToWorld = cameraToWorld;
    view.fovDegrees = fov;
    view.screenWindow[0] = window.x0;
    view.screenWindow[1] = window.x1;
    view.screenWindow[2] = window.y0;
    view.screenWindow[3] = window.y1;
    view.width = film.xResolution;
    view.height = film.yResolution;
    return view;
}

PerspectiveView perspectiveViewFromCamera(const CameraSpec& camera, const ImageGeometry& film) {
    return perspectiveViewFromParams(camera.params, film, camera.cameraToWorld, camera.location);
}

GlMeshImageRenderer::GlMeshImageRenderer(const GlContext& context)
    : GlMeshImageRenderer(context, Options{}) {}

GlMeshImageRenderer::GlMeshImageRenderer(const GlContext& context, const Options& options)
    : context_(context), options_(options) {
    const GladGLContext& gl = context_.gl();
    program_ = GlProgram(gl, "mesh image", kVertexShader, kFragmentShader);
    matrixUniform_ = program_.requireUniform("clipFromScene");
    vertexArray_ = GlVertexArray(gl);
    positions_ = GlBuffer(gl, GL_ARRAY_BUFFER);
    colours_ = GlBuffer(gl, GL_ARRAY_BUFFER);
    indices_ = GlBuffer(gl, GL_ELEMENT_ARRAY_BUFFER);
    vertexArray_.bind();
    positions_.bind();
    gl.EnableVertexAttribArray(0);
    gl.VertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 3 * sizeof(float), nullptr);
    colours_.bind();
    gl.EnableVertexAttribArray(1);
    gl.VertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, 3 * sizeof(float), nullptr);
    indices_.bind();  // part of the vertex array's state
    gl.BindVertexArray(0);
    checkGlError(gl, "GL mesh image set-up");
}

GlMeshImageRenderer::~GlMeshImageRenderer() {
    releaseTarget();
}

void GlMeshImageRenderer::releaseTarget() {
    const GladGLContext& gl = context_.gl();
    if (framebuffer_) gl.DeleteFramebuffers(1, &framebuffer_);
    if (colorTexture_) gl.DeleteTextures(1, &colorTexture_);
    if (depthRenderbuffer_) gl.DeleteRenderbuffers(1, &depthRenderbuffer_);
    framebuffer_ = colorTexture_ = depthRenderbuffer_ = 0;
    targetWidth_ = targetHeight_ = 0;
}

void GlMeshImageRenderer::upload(const Geometry& geometry) {
    const GladGLContext& gl = context_.gl();
    bounds_ = geometry.surfaceBounds();  // unused vertices do not move the origin
    centre_ = bounds_.empty() ? glm::dvec3(0.0) : 0.5 * (bounds_.lower + bounds_.upper);
    std::vector<float> positions;
    std::vector<uint32_t> indices;
    meshVertexCounts_.clear();
    for (const TriangleMesh& mesh : geometry.meshes) {
        const size_t base = positions.size() / 3;
        if (base + mesh.positions.size() > std::numeric_limits<uint32_t>::max())
            throw GlError("GL mesh image: more than 2^32 vertices");
        for (const glm::vec3& p : mesh.positions) {
            const glm::dvec3 q = glm::dvec3(p) - centre_;
            positions.push_back(static_cast<float>(q.x));
            positions.push_back(static_cast<float>(q.y));
            positions.push_back(static_cast<float>(q.z));
        }
        for (uint32_t i : mesh.indices) indices.push_back(static_cast<uint32_t>(base + i));
        meshVertexCounts_.push_back(mesh.positions.size());
    }
    if (indices.size() > static_cast<size_t>(std::numeric_limits<GLsizei>::max()))
        throw GlError("GL mesh image: too many triangles for one draw call");
    vertexCount_ = positions.size() / 3;
    indexCount_ = static_cast<GLsizei>(indices.size());
    vertexArray_.bind();
    positions_.upload(positions.data(), positions.size() * sizeof(float));
    indices_.upload(indices.data(), indices.size() * sizeof(uint32_t));
    gl.BindVertexArray(0);
    checkGlError(gl, "GL mesh image upload");
}

void GlMeshImageRenderer::ensureTarget(int width, int height) {
    if (framebuffer_ && width == targetWidth_ && height == targetHeight_) return;
    const GladGLContext& gl = context_.gl();
    GLint maxTexture = 0, maxRenderbuffer = 0, maxViewport[2] = {0, 0};
    gl.GetIntegerv(GL_MAX_TEXTURE_SIZE, &maxTexture);
    gl.GetIntegerv(GL_MAX_RENDERBUFFER_SIZE, &maxRenderbuffer);
    gl.GetIntegerv(GL_MAX_VIEWPORT_DIMS, maxViewport);
    const int maxWidth = std::min({maxTexture, maxRenderbuffer, maxViewport[0]});
    const int maxHeight = std::min({maxTexture, maxRenderbuffer, maxViewport[1]});
    if (width <= 0 || height <= 0 || width > maxWidth || height > maxHeight)
        throw GlError("GL mesh image: a " + std::to_string(width) + "x" + std::to_string(height) +
                      " film does not fit the GL's largest target (" + std::to_string(maxWidth) +
                      "x" + std::to_string(maxHeight) + ")");
    releaseTarget();
    gl.GenTextures(1, &colorTexture_);
    gl.BindTexture(GL_TEXTURE_2D, colorTexture_);
    gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAX_LEVEL, 0);
    gl.TexImage2D(GL_TEXTURE_2D, 0, GL_RGBA32F, width, height, 0, GL_RGBA, GL_FLOAT, nullptr);
    gl.BindTexture(GL_TEXTURE_2D, 0);
    gl.GenRenderbuffers(1, &depthRenderbuffer_);
    gl.BindRenderbuffer(GL_RENDERBUFFER, depthRenderbuffer_);
    gl.RenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT32F, width, height);
    gl.BindRenderbuffer(GL_RENDERBUFFER, 0);
    gl.GenFramebuffers(1, &framebuffer_);
    gl.BindFramebuffer(GL_FRAMEBUFFER, framebuffer_);
    gl.FramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, colorTexture_, 0);
    gl.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER,
                               depthRenderbuffer_);
    const GLenum drawBuffer = GL_COLOR_ATTACHMENT0;
    gl.DrawBuffers(1, &drawBuffer);
    gl.ReadBuffer(GL_COLOR_ATTACHMENT0);
    const GLenum status = gl.CheckFramebufferStatus(GL_FRAMEBUFFER);
    gl.BindFramebuffer(GL_FRAMEBUFFER, 0);
    if (status != GL_FRAMEBUFFER_COMPLETE) {
        releaseTarget();
        throw GlError(std::string("GL mesh image: the RGBA32F + DEPTH32F framebuffer is "
                                  "incomplete: ") +
                      glFramebufferStatusName(status));
    }
    checkGlError(gl, "GL mesh image target");
    targetWidth_ = width;
    targetHeight_ = height;
}

std::vector<glm::vec4> GlMeshImageRenderer::render(
    const std::vector<std::vector<glm::vec3>>& colours, const PerspectiveView& view) {
    const GladGLContext& gl = context_.gl();
    if (colours.size() != meshVertexCounts_.size())
        throw GlError("GL mesh image: colours for " +
                      counted(static_cast<long long>(colours.size()), "mesh", "meshes") + ", but " +
                      std::to_string(meshVertexCounts_.size()) + " were uploaded");
    for (size_t m = 0; m < colours.size(); ++m)
        if (colours[m].size() != meshVertexCounts_[m])
            throw GlError("GL mesh image: mesh " + std::to_string(m) + " has " +
                          std::to_string(meshVertexCounts_[m]) + " vertices but " +
                          std::to_string(colours[m].size()) + " colours");
    const double x0 = view.screenWindow[0], x1 = view.screenWindow[1], y0 = view.screenWindow[2],
                 y1 = view.screenWindow[3];
    const double tanHalfFov = std::tan(view.fovDegrees * M_PI / 360.0);
    if (!(x1 != x0) || !(y1 != y0) || !(tanHalfFov > 0) || !std::isfinite(tanHalfFov) ||
        !isFinite(view.cameraToWorld))
        throw GlError("GL mesh image: invalid view (screen window, fov or camera transform)");
    ensureTarget(view.width, view.height);

    // Camera space from scene-relative positions (world = scene + centre), in double.
    const Mat4 worldToCamera = glm::inverse(view.cameraToWorld);
    const Mat4 cameraFromScene = worldToCamera * translateMatrix(centre_);

    // Near and far planes from the surface bounds (see the header).
    double farPlane = 0, minDepth = std::numeric_limits<double>::infinity();
    if (!bounds_.empty()) {
        const glm::dvec3 eye = transformPoint(view.cameraToWorld, glm::dvec3(0.0));
        for (int c = 0; c < 8; ++c) {
            const glm::dvec3 corner((c & 1) ? bounds_.upper.x : bounds_.lower.x,
                                    (c & 2) ? bounds_.upper.y : bounds_.lower.y,
                                    (c & 4) ? bounds_.upper.z : bounds_.lower.z);
            farPlane = std::max(farPlane, glm::length(corner - eye));
            minDepth = std::min(minDepth, transformPoint(worldToCamera, corner).z);
        }
    }
    farPlane *= 1.01;
    if (!(farPlane > 0) || !std::isfinite(farPlane)) farPlane = 1;
    double nearPlane = farPlane * 1e-5;
    if (minDepth > 0 && std::isfinite(minDepth)) nearPlane = std::max(nearPlane, 0.5 * minDepth);
    const bool reversed =
        options_.reversedDepth && context_.atLeast(4, 5) && gl.ClipControl != nullptr;

    // Clip from camera space. NDC x = 2 rx / W - 1 and NDC y = 2 ry / H - 1 for the raster
    // position (rx, ry) of the camera's ray through the point: with (sx, sy) = (x / (z tan),
    // y / (z tan)) on the screen window, rx = W (sx - x0) / (x1 - x0), ry = H (y1 - sy) /
    // (y1 - y0). GL's window y is then raster y: its bottom row is the image's top row.
    glm::dmat4 projection(0.0);  // column-major: projection[column][row]
    projection[0][0] = 2.0 / ((x1 - x0) * tanHalfFov);
    projection[2][0] = -(2.0 * x0 / (x1 - x0) + 1.0);
    projection[1][1] = -2.0 / ((y1 - y0) * tanHalfFov);
    projection[2][1] = 2.0 * y1 / (y1 - y0) - 1.0;
    projection[2][3] = 1.0;  // w = camera z
    const double n = nearPlane, f = farPlane;
    if (reversed) {  // depth n/(f-n) (f/z - 1): 1 at the near plane, 0 at the far plane
        projection[2][2] = -n / (f - n);
        projection[3][2] = n * f / (f - n);
    } else {  // NDC z -1 at the near plane, 1 at the far plane
        projection[2][2] = (f + n) / (f - n);
        projection[3][2] = -2.0 * n * f / (f - n);
    }
    const glm::mat4 clipFromScene(projection * cameraFromScene);

    // This render's colours, in the uploaded vertex order.
    std::vector<float> flat;
    flat.reserve(3 * vertexCount_);
    for (const std::vector<glm::vec3>& mesh : colours)
        for (const glm::vec3& c : mesh) {
            flat.push_back(c.x);
            flat.push_back(c.y);
            flat.push_back(c.z);
        }
    colours_.upload(flat.data(), flat.size() * sizeof(float), GL_STREAM_DRAW);

    gl.BindFramebuffer(GL_FRAMEBUFFER, framebuffer_);
    gl.Viewport(0, 0, view.width, view.height);
    gl.Disable(GL_SCISSOR_TEST);
    gl.Disable(GL_BLEND);
    gl.Disable(GL_CULL_FACE);
    gl.Disable(GL_DEPTH_CLAMP);
    gl.Disable(GL_POLYGON_OFFSET_FILL);
    gl.Disable(GL_RASTERIZER_DISCARD);
    gl.Disable(GL_MULTISAMPLE);
    gl.PolygonMode(GL_FRONT_AND_BACK, GL_FILL);
    gl.ColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
    gl.DepthMask(GL_TRUE);
    gl.Enable(GL_DEPTH_TEST);
    if (reversed) {
        gl.ClipControl(GL_LOWER_LEFT, GL_ZERO_TO_ONE);
        gl.DepthFunc(GL_GREATER);
    } else {
        gl.DepthFunc(GL_LESS);
    }
    gl.DepthRange(0.0, 1.0);
    const GLfloat clearColour[4] = {0, 0, 0, 0};
    const GLfloat clearDepth = reversed ? 0.0f : 1.0f;
    gl.ClearBufferfv(GL_COLOR, 0, clearColour);
    gl.ClearBufferfv(GL_DEPTH, 0, &clearDepth);
    if (indexCount_ > 0) {
        program_.use();
        gl.UniformMatrix4fv(matrixUniform_, 1, GL_FALSE, &clipFromScene[0][0]);
        vertexArray_.bind();
        gl.DrawElements(GL_TRIANGLES, indexCount_, GL_UNSIGNED_INT, nullptr);
        gl.BindVertexArray(0);
    }
    // Leave the defaults for other renderers sharing the context.
    if (reversed) gl.ClipControl(GL_LOWER_LEFT, GL_NEGATIVE_ONE_TO_ONE);
    gl.DepthFunc(GL_LESS);
    gl.Disable(GL_DEPTH_TEST);

    std::vector<glm::vec4> image(static_cast<size_t>(view.width) * view.height);
    GLint packAlignment = 4, packBuffer = 0;
    gl.GetIntegerv(GL_PACK_ALIGNMENT, &packAlignment);
    gl.GetIntegerv(GL_PIXEL_PACK_BUFFER_BINDING, &packBuffer);
    gl.BindBuffer(GL_PIXEL_PACK_BUFFER, 0);
    gl.PixelStorei(GL_PACK_ALIGNMENT, 4);
    gl.ReadBuffer(GL_COLOR_ATTACHMENT0);
    // Rows bottom (GL y = 0) first, which is raster row 0: the top of the image.
    gl.ReadPixels(0, 0, view.width, view.height, GL_RGBA, GL_FLOAT, image.data());
    gl.PixelStorei(GL_PACK_ALIGNMENT, packAlignment);
    gl.BindBuffer(GL_PIXEL_PACK_BUFFER, static_cast<GLuint>(packBuffer));
    gl.BindFramebuffer(GL_FRAMEBUFFER, 0);
    checkGlError(gl, "GL mesh image render");

    lastNear_ = nearPlane;
    lastFar_ = farPlane;
    lastReversed_ = reversed;
    return image;
}

}  // namespace pbrt
