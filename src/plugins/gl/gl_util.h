// GL helpers for the GL plugins: readable shader errors, RAII programs, buffers, vertex arrays
// and off-screen framebuffers (an R8 or RGBA8 colour attachment plus a depth attachment) with
// readback. Everything here takes the context's function table (GlContext::gl()), needs that
// context current, and follows the thread rule of gl_context.h: create, use and destroy these
// objects on the thread that created the context, before the context is destroyed.
//
// For hemicubes: make one framebuffer that holds all faces side by side (e.g. 6*res x res, or
// many vertices' faces in a grid), draw each face into its own glViewport, and read the whole
// target back once.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "gl/gl_context.h"

namespace pbrt {

// "GL_INVALID_ENUM", ...; "GL_FRAMEBUFFER_INCOMPLETE_ATTACHMENT", ...
const char* glErrorName(GLenum error);
const char* glFramebufferStatusName(GLenum status);

// Throws GlError naming `where` and every pending GL error; does nothing if there is none.
void checkGlError(const GladGLContext& gl, std::string_view where);

// Compiles one stage (GL_VERTEX_SHADER, GL_GEOMETRY_SHADER, GL_FRAGMENT_SHADER, ...). On failure
// throws GlError with the shader's name, the stage, the driver's log and the numbered source.
GLuint compileShader(const GladGLContext& gl, GLenum stage, std::string_view source,
                     std::string_view name);
// Links compiled shaders (not deleted here). On failure throws GlError with the log.
GLuint linkProgram(const GladGLContext& gl, const std::vector<GLuint>& shaders,
                   std::string_view name);

// A linked program that owns its GL object.
class GlProgram {
  public:
    GlProgram() = default;
    // `name` is used in error messages ("hemicube faces"). An empty geometry source means none.
    GlProgram(const GladGLContext& gl, std::string_view name, std::string_view vertexSource,
              std::string_view fragmentSource, std::string_view geometrySource = {});
    ~GlProgram();
    GlProgram(GlProgram&& other) noexcept;
    GlProgram& operator=(GlProgram&& other) noexcept;
    GlProgram(const GlProgram&) = delete;
    GlProgram& operator=(const GlProgram&) = delete;

    GLuint id() const { return id_; }
    void use() const;
    // -1 when `uniform` is not an active uniform (unused ones may be optimised away).
    GLint uniformLocation(const char* uniform) const;
    // Throws GlError when `uniform` is not an active uniform.
    GLint requireUniform(const char* uniform) const;

  private:
    const GladGLContext* gl_ = nullptr;
    GLuint id_ = 0;
    std::string name_;
};

// A buffer object (GL_ARRAY_BUFFER, GL_ELEMENT_ARRAY_BUFFER, GL_UNIFORM_BUFFER, ...).
class GlBuffer {
  public:
    GlBuffer() = default;
    GlBuffer(const GladGLContext& gl, GLenum target);
    ~GlBuffer();
    GlBuffer(GlBuffer&& other) noexcept;
    GlBuffer& operator=(GlBuffer&& other) noexcept;
    GlBuffer(const GlBuffer&) = delete;
    GlBuffer& operator=(const GlBuffer&) = delete;

    GLuint id() const { return id_; }
    GLenum target() const { return target_; }
    void bind() const;
    // Binds and replaces the contents (glBufferData).
    void upload(const void* data, size_t bytes, GLenum usage = GL_STATIC_DRAW);
    size_t size() const { return size_; }

  private:
    const GladGLContext* gl_ = nullptr;
    GLuint id_ = 0;
    GLenum target_ = 0;
    size_t size_ = 0;
};

// A vertex array object (core profile draws need one bound).
class GlVertexArray {
  public:
    GlVertexArray() = default;
    explicit GlVertexArray(const GladGLContext& gl);
    ~GlVertexArray();
    GlVertexArray(GlVertexArray&& other) noexcept;
    GlVertexArray& operator=(GlVertexArray&& other) noexcept;
    GlVertexArray(const GlVertexArray&) = delete;
    GlVertexArray& operator=(const GlVertexArray&) = delete;

    GLuint id() const { return id_; }
    void bind() const;

  private:
    const GladGLContext* gl_ = nullptr;
    GLuint id_ = 0;
};

enum class GlColorFormat { R8, RGBA8 };
int bytesPerPixel(GlColorFormat format);  // 1 or 4

// An off-screen render target: a colour texture (attachment 0) and optionally a 32-bit float
// depth renderbuffer.
class GlFramebuffer {
  public:
    GlFramebuffer() = default;
    // Throws GlError when the size is out of range or the framebuffer is incomplete.
    GlFramebuffer(const GladGLContext& gl, int width, int height, GlColorFormat format,
                  bool depth = true);
    ~GlFramebuffer();
    GlFramebuffer(GlFramebuffer&& other) noexcept;
    GlFramebuffer& operator=(GlFramebuffer&& other) noexcept;
    GlFramebuffer(const GlFramebuffer&) = delete;
    GlFramebuffer& operator=(const GlFramebuffer&) = delete;

    // Binds as GL_FRAMEBUFFER (draw and read) and sets the viewport to the whole target.
    void bind() const;

    // Reads [x, x+w) x [y, y+h) of the colour attachment into `out` (w*h*bytesPerPixel bytes):
    // tightly packed rows, the bottom row (lowest y, GL's convention) first. Leaves this
    // framebuffer bound for reading; restores the pack alignment and pack buffer binding.
    void read(int x, int y, int w, int h, uint8_t* out) const;
    std::vector<uint8_t> read() const;  // the whole target

    int width() const { return width_; }
    int height() const { return height_; }
    GlColorFormat format() const { return format_; }
    GLuint id() const { return framebuffer_; }
    GLuint colorTexture() const { return color_; }
    GLuint depthRenderbuffer() const { return depth_; }

  private:
    void release();

    const GladGLContext* gl_ = nullptr;
    GLuint framebuffer_ = 0, color_ = 0, depth_ = 0;
    int width_ = 0, height_ = 0;
    GlColorFormat format_ = GlColorFormat::RGBA8;
};

}  // namespace pbrt
