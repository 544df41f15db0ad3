// GL helpers; see gl_util.h.
#include "gl/gl_util.h"

#include <algorithm>
#include <sstream>
#include <utility>

namespace pbrt {

namespace {

const char* stageName(GLenum stage) {
    switch (stage) {
        case GL_VERTEX_SHADER:
            return "vertex";
        case GL_GEOMETRY_SHADER:
            return "geometry";
        case GL_FRAGMENT_SHADER:
            return "fragment";
        case GL_TESS_CONTROL_SHADER:
            return "tessellation control";
        case GL_TESS_EVALUATION_SHADER:
            return "tessellation evaluation";
        case GL_COMPUTE_SHADER:
            return "compute";
        default:
            return "unknown-stage";
    }
}

std::string trimmed(std::string s) {
    while (!s.empty() && (s.back() == '\n' || s.back() == ' ' || s.back() == '\0')) s.pop_back();
    return s;
}

std::string numbered(std::string_view source) {
    std::ostringstream out;
    int line = 1;
    size_t start = 0;
    while (start <= source.size()) {
        size_t end = source.find('\n', start);
        if (end == std::string_view::npos) end = source.size();
        if (end == source.size() && start == end) break;
        out << "  " << line++ << ": " << source.substr(start, end - start) << "\n";
        start = end + 1;
    }
    return out.str();
}

std::string shaderLog(const GladGLContext& gl, GLuint shader) {
    GLint length = 0;
    gl.GetShaderiv(shader, GL_INFO_LOG_LENGTH, &length);
    std::string log(static_cast<size_t>(std::max(length, 1)), '\0');
    gl.GetShaderInfoLog(shader, static_cast<GLsizei>(log.size()), nullptr, log.data());
    return trimmed(log);
}

std::string programLog(const GladGLContext& gl, GLuint program) {
    GLint length = 0;
    gl.GetProgramiv(program, GL_INFO_LOG_LENGTH, &length);
    std::string log(static_cast<size_t>(std::max(length, 1)), '\0');
    gl.GetProgramInfoLog(program, static_cast<GLsizei>(log.size()), nullptr, log.data());
    return trimmed(log);
}

}  // namespace

const char* glErrorName(GLenum error) {
    switch (error) {
        case GL_NO_ERROR:
            return "GL_NO_ERROR";
        case GL_INVALID_ENUM:
            return "GL_INVALID_ENUM";
        case GL_INVALID_VALUE:
            return "GL_INVALID_VALUE";
        case GL_INVALID_OPERATION:
            return "GL_INVALID_OPERATION";
        case GL_INVALID_FRAMEBUFFER_OPERATION:
            return "GL_INVALID_FRAMEBUFFER_OPERATION";
        case GL_OUT_OF_MEMORY:
            return "GL_OUT_OF_MEMORY";
        case GL_STACK_UNDERFLOW:
            return "GL_STACK_UNDERFLOW";
        case GL_STACK_OVERFLOW:
            return "GL_STACK_OVERFLOW";
        default:
            return "unknown GL error";
    }
}

const char* glFramebufferStatusName(GLenum status) {
    switch (status) {
        case GL_FRAMEBUFFER_COMPLETE:
            return "GL_FRAMEBUFFER_COMPLETE";
        case GL_FRAMEBUFFER_UNDEFINED:
            return "GL_FRAMEBUFFER_UNDEFINED";
        case GL_FRAMEBUFFER_INCOMPLETE_ATTACHMENT:
            return "GL_FRAMEBUFFER_INCOMPLETE_ATTACHMENT";
        case GL_FRAMEBUFFER_INCOMPLETE_MISSING_ATTACHMENT:
            return "GL_FRAMEBUFFER_INCOMPLETE_MISSING_ATTACHMENT";
        case GL_FRAMEBUFFER_INCOMPLETE_DRAW_BUFFER:
            return "GL_FRAMEBUFFER_INCOMPLETE_DRAW_BUFFER";
        case GL_FRAMEBUFFER_INCOMPLETE_READ_BUFFER:
            return "GL_FRAMEBUFFER_INCOMPLETE_READ_BUFFER";
        case GL_FRAMEBUFFER_UNSUPPORTED:
            return "GL_FRAMEBUFFER_UNSUPPORTED";
        case GL_FRAMEBUFFER_INCOMPLETE_MULTISAMPLE:
            return "GL_FRAMEBUFFER_INCOMPLETE_MULTISAMPLE";
        case GL_FRAMEBUFFER_INCOMPLETE_LAYER_TARGETS:
            return "GL_FRAMEBUFFER_INCOMPLETE_LAYER_TARGETS";
        default:
            return "unknown framebuffer status";
    }
}

void checkGlError(const GladGLContext& gl, std::string_view where) {
    GLenum error = gl.GetError();
    if (error == GL_NO_ERROR) return;
    std::string names;
    // A context may hold several error flags; a lost context repeats one forever, so bound it.
    for (int i = 0; i < 16 && error != GL_NO_ERROR; ++i, error = gl.GetError()) {
        names += (names.empty() ? "" : ", ") + std::string(glErrorName(error));
    }
    throw GlError("GL error after " + std::string(where) + ": " + names);
}

GLuint compileShader(const GladGLContext& gl, GLenum stage, std::string_view source,
                     std::string_view name) {
    GLuint shader = gl.CreateShader(stage);
    if (!shader) {
        throw GlError("glCreateShader(" + std::string(stageName(stage)) + ") failed for '" +
                      std::string(name) + "'");
    }
    const GLchar* text = source.data();
    const GLint length = static_cast<GLint>(source.size());
    gl.ShaderSource(shader, 1, &text, &length);
    gl.CompileShader(shader);
    GLint ok = GL_FALSE;
    gl.GetShaderiv(shader, GL_COMPILE_STATUS, &ok);
    if (ok != GL_TRUE) {
        std::string log = shaderLog(gl, shader);
        gl.DeleteShader(shader);
        throw GlError(std::string(stageName(stage)) + " shader of '" + std::string(name) +
                      "' failed to compile:\n" + log + "\nsource:\n" + numbered(source));
    }
    return shader;
}

GLuint linkProgram(const GladGLContext& gl, const std::vector<GLuint>& shaders,
                   std::string_view name) {
    GLuint program = gl.CreateProgram();
    if (!program) throw GlError("glCreateProgram failed for '" + std::string(name) + "'");
    for (GLuint shader : shaders) gl.AttachShader(program, shader);
    gl.LinkProgram(program);
    for (GLuint shader : shaders) gl.DetachShader(program, shader);
    GLint ok = GL_FALSE;
    gl.GetProgramiv(program, GL_LINK_STATUS, &ok);
    if (ok != GL_TRUE) {
        std::string log = programLog(gl, program);
        gl.DeleteProgram(program);
        throw GlError("program '" + std::string(name) + "' failed to link:\n" + log);
    }
    return program;
}

// ---------------------------------------------------------------------------------------------

GlProgram::GlProgram(const GladGLContext& gl, std::string_view name, std::string_view vertexSource,
                     std::string_view fragmentSource, std::string_view geometrySource)
    : gl_(&gl), name_(name) {
    std::vector<GLuint> shaders;
    auto deleteShaders = [&] {
        for (GLuint s : shaders) gl.DeleteShader(s);
    };
    try {
        shaders.push_back(compileShader(gl, GL_VERTEX_SHADER, vertexSource, name));
        if (!geometrySource.empty()) {
            shaders.push_back(compileShader(gl, GL_GEOMETRY_SHADER, geometrySource, name));
        }
        shaders.push_back(compileShader(gl, GL_FRAGMENT_SHADER, fragmentSource, name));
        id_ = linkProgram(gl, shaders, name);
    } catch (...) {
        deleteShaders();
        throw;
    }
    deleteShaders();
}

GlProgram::~GlProgram() {
    if (id_) gl_->DeleteProgram(id_);
}

GlProgram::GlProgram(GlProgram&& other) noexcept
    : gl_(other.gl_), id_(std::exchange(other.id_, 0)), name_(std::move(other.name_)) {}

GlProgram& GlProgram::operator=(GlProgram&& other) noexcept {
    if (this != &other) {
        if (id_) gl_->DeleteProgram(id_);
        gl_ = other.gl_;
        id_ = std::exchange(other.id_, 0);
        name_ = std::move(other.name_);
    }
    return *this;
}

void GlProgram::use() const {
    gl_->UseProgram(id_);
}

GLint GlProgram::uniformLocation(const char* uniform) const {
    return gl_->GetUniformLocation(id_, uniform);
}

GLint GlProgram::requireUniform(const char* uniform) const {
    GLint location = uniformLocation(uniform);
    if (location < 0) {
        throw GlError("program '" + name_ + "' has no active uniform '" + uniform + "'");
    }
    return location;
}

// ---------------------------------------------------------------------------------------------

GlBuffer::GlBuffer(const GladGLContext& gl, GLenum target) : gl_(&gl), target_(target) {
    gl.GenBuffers(1, &id_);
    if (!id_) throw GlError("glGenBuffers failed");
}

GlBuffer::~GlBuffer() {
    if (id_) gl_->DeleteBuffers(1, &id_);
}

GlBuffer::GlBuffer(GlBuffer&& other) noexcept
    : gl_(other.gl_),
      id_(std::exchange(other.id_, 0)),
      target_(other.target_),
      size_(std::exchange(other.size_, 0)) {}

GlBuffer& GlBuffer::operator=(GlBuffer&& other) noexcept {
    if (this != &other) {
        if (id_) gl_->DeleteBuffers(1, &id_);
        gl_ = other.gl_;
        id_ = std::exchange(other.id_, 0);
        target_ = other.target_;
        size_ = std::exchange(other.size_, 0);
    }
    return *this;
}

void GlBuffer::bind() const {
    gl_->BindBuffer(target_, id_);
}

void GlBuffer::upload(const void* data, size_t bytes, GLenum usage) {
    bind();
    gl_->BufferData(target_, static_cast<GLsizeiptr>(bytes), data, usage);
    checkGlError(*gl_, "glBufferData");
    size_ = bytes;
}

// ---------------------------------------------------------------------------------------------

GlVertexArray::GlVertexArray(const GladGLContext& gl) : gl_(&gl) {
    gl.GenVertexArrays(1, &id_);
    if (!id_) throw GlError("glGenVertexArrays failed");
}

GlVertexArray::~GlVertexArray() {
    if (id_) gl_->DeleteVertexArrays(1, &id_);
}

GlVertexArray::GlVertexArray(GlVertexArray&& other) noexcept
    : gl_(other.gl_), id_(std::exchange(other.id_, 0)) {}

GlVertexArray& GlVertexArray::operator=(GlVertexArray&& other) noexcept {
    if (this != &other) {
        if (id_) gl_->DeleteVertexArrays(1, &id_);
        gl_ = other.gl_;
        id_ = std::exchange(other.id_, 0);
    }
    return *this;
}

void GlVertexArray::bind() const {
    gl_->BindVertexArray(id_);
}

// ---------------------------------------------------------------------------------------------

int bytesPerPixel(GlColorFormat format) {
    return format == GlColorFormat::R8 ? 1 : 4;
}

GlFramebuffer::GlFramebuffer(const GladGLContext& gl, int width, int height, GlColorFormat format,
                             bool depth)
    : gl_(&gl), width_(width), height_(height), format_(format) {
    GLint maxSize = 0;
    gl.GetIntegerv(GL_MAX_RENDERBUFFER_SIZE, &maxSize);
    GLint maxTexture = 0;
    gl.GetIntegerv(GL_MAX_TEXTURE_SIZE, &maxTexture);
    maxSize = std::min(maxSize, maxTexture);
    if (width < 1 || height < 1 || width > maxSize || height > maxSize) {
        throw GlError("framebuffer size " + std::to_string(width) + "x" + std::to_string(height) +
                      " is out of range (1 to " + std::to_string(maxSize) + " per side)");
    }
    try {
        gl.GenFramebuffers(1, &framebuffer_);
        gl.BindFramebuffer(GL_FRAMEBUFFER, framebuffer_);

        gl.GenTextures(1, &color_);
        gl.BindTexture(GL_TEXTURE_2D, color_);
        const bool r8 = format == GlColorFormat::R8;
        gl.TexImage2D(GL_TEXTURE_2D, 0, r8 ? GL_R8 : GL_RGBA8, width, height, 0,
                      r8 ? GL_RED : GL_RGBA, GL_UNSIGNED_BYTE, nullptr);
        gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
        gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
        gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAX_LEVEL, 0);
        gl.BindTexture(GL_TEXTURE_2D, 0);
        gl.FramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, color_, 0);

        if (depth) {
            gl.GenRenderbuffers(1, &depth_);
            gl.BindRenderbuffer(GL_RENDERBUFFER, depth_);
            gl.RenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT32F, width, height);
            gl.BindRenderbuffer(GL_RENDERBUFFER, 0);
            gl.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER,
                                       depth_);
        }
        const GLenum drawBuffer = GL_COLOR_ATTACHMENT0;
        gl.DrawBuffers(1, &drawBuffer);
        gl.ReadBuffer(GL_COLOR_ATTACHMENT0);
        checkGlError(gl, "creating a framebuffer");
        GLenum status = gl.CheckFramebufferStatus(GL_FRAMEBUFFER);
        if (status != GL_FRAMEBUFFER_COMPLETE) {
            throw GlError(std::string("framebuffer ") + std::to_string(width) + "x" +
                          std::to_string(height) + " (" + (r8 ? "R8" : "RGBA8") +
                          (depth ? " + depth" : "") +
                          ") is incomplete: " + glFramebufferStatusName(status));
        }
    } catch (...) {
        release();
        throw;
    }
}

void GlFramebuffer::release() {
    if (!gl_) return;
    if (framebuffer_) gl_->DeleteFramebuffers(1, &framebuffer_);
    if (color_) gl_->DeleteTextures(1, &color_);
    if (depth_) gl_->DeleteRenderbuffers(1, &depth_);
    framebuffer_ = color_ = depth_ = 0;
}

GlFramebuffer::~GlFramebuffer() {
    release();
}

GlFramebuffer::GlFramebuffer(GlFramebuffer&& other) noexcept
    : gl_(other.gl_),
      framebuffer_(std::exchange(other.framebuffer_, 0)),
      color_(std::exchange(other.color_, 0)),
      depth_(std::exchange(other.depth_, 0)),
      width_(other.width_),
      height_(other.height_),
      format_(other.format_) {}

GlFramebuffer& GlFramebuffer::operator=(GlFramebuffer&& other) noexcept {
    if (this != &other) {
        release();
        gl_ = other.gl_;
        framebuffer_ = std::exchange(other.framebuffer_, 0);
        color_ = std::exchange(other.color_, 0);
        depth_ = std::exchange(other.depth_, 0);
        width_ = other.width_;
        height_ = other.height_;
        format_ = other.format_;
    }
    return *this;
}

void GlFramebuffer::bind() const {
    gl_->BindFramebuffer(GL_FRAMEBUFFER, framebuffer_);
    gl_->Viewport(0, 0, width_, height_);
}

void GlFramebuffer::read(int x, int y, int w, int h, uint8_t* out) const {
    if (x < 0 || y < 0 || w < 0 || h < 0 || x + w > width_ || y + h > height_) {
        throw GlError("framebuffer readback region is outside the " + std::to_string(width_) + "x" +
                      std::to_string(height_) + " target");
    }
    GLint alignment = 4, packBuffer = 0;
    gl_->GetIntegerv(GL_PACK_ALIGNMENT, &alignment);
    gl_->GetIntegerv(GL_PIXEL_PACK_BUFFER_BINDING, &packBuffer);
    gl_->BindBuffer(GL_PIXEL_PACK_BUFFER, 0);
    gl_->PixelStorei(GL_PACK_ALIGNMENT, 1);
    gl_->BindFramebuffer(GL_READ_FRAMEBUFFER, framebuffer_);
    gl_->ReadBuffer(GL_COLOR_ATTACHMENT0);
    gl_->ReadPixels(x, y, w, h, format_ == GlColorFormat::R8 ? GL_RED : GL_RGBA, GL_UNSIGNED_BYTE,
                    out);
    gl_->PixelStorei(GL_PACK_ALIGNMENT, alignment);
    gl_->BindBuffer(GL_PIXEL_PACK_BUFFER, static_cast<GLuint>(packBuffer));
    checkGlError(*gl_, "glReadPixels");
}

std::vector<uint8_t> GlFramebuffer::read() const {
    std::vector<uint8_t> pixels(static_cast<size_t>(width_) * static_cast<size_t>(height_) *
                                static_cast<size_t>(bytesPerPixel(format_)));
    read(0, 0, width_, height_, pixels.data());
    return pixels;
}

}  // namespace pbrt
