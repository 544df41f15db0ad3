// pbrt_gl: the GL support library shared by every GL plugin.
//
// What it is
//   A static, position-independent library (target `pbrt_gl`) that GL plugins link privately.
//   It creates a headless OpenGL core-profile context -- no display, no window system, no
//   default framebuffer to draw into -- and gives the caller that context's own table of GL
//   entry points (a glad `GladGLContext`). Plugins render into framebuffer objects (gl_util.h)
//   and read the result back. The core (src/core) includes no GL header; only GL plugins include
//   this one.
//
// Back ends (parameter `string glbackend`: "egl", "osmesa" or "auto"; the default is "auto")
//   egl     libEGL.so.1, opened with dlopen at run time. Platforms are tried in this order:
//             1. the device platform (EGL_EXT_platform_device): the devices returned by
//                eglQueryDevicesEXT, NVIDIA devices (EGL_NV_device_cuda) first, then other
//                hardware (DRM) devices, then software devices (EGL_MESA_device_software), each
//                in enumeration order. PBRT_GL_EGL_DEVICE=<index> restricts EGL to that
//                device (index into eglQueryDevicesEXT's list; surfaceless is then not tried).
//             2. the surfaceless platform (EGL_MESA_platform_surfaceless).
//           Device first is what a GPU machine wants (the NVIDIA driver's headless path is the
//           device platform; glvnd may list Mesa's software device beside the GPU, hence the
//           ranking); on a Mesa-only machine the list holds Mesa's software device (llvmpipe),
//           and surfaceless gives the same renderer. On each display: eglInitialize,
//           eglBindAPI(EGL_OPENGL_API), an OpenGL 4.5 core context (4.3 if 4.5 is refused)
//           through EGL_KHR_create_context, made current with no surface
//           (EGL_KHR_surfaceless_context). description() says which platform and device won.
//   osmesa  libOSMesa.so.8, opened with dlopen at run time: OSMesaCreateContextAttribs with a
//           4.5 core profile (3.3 core if 4.5 fails), made current on a small malloc'd buffer
//           that is never drawn to. OSMesa is removed from Mesa 25.1, so EGL is the long-term
//           default.
//   auto    EGL, then OSMesa if EGL cannot start.
//
//   The environment variable PBRT_GL_BACKEND ("egl", "osmesa", "auto") replaces `auto` only: a
//   back end named explicitly by the parameter wins over the environment. An invalid value of
//   PBRT_GL_BACKEND is an error, not ignored.
//
// GL entry points
//   Every GL function is resolved through the active back end (eglGetProcAddress or
//   OSMesaGetProcAddress) into the context's own GladGLContext; the loader is generated at build
//   time by glad 2 (Debian's python3-glad, multi-context `--mx` C generator, gl:core=4.5). Never
//   link libGL or libOpenGL into a process that uses OSMesa: its exported gl* symbols would win
//   and GL calls would silently do nothing. This library links neither (nor libEGL/libOSMesa),
//   and a process only loads the back end(s) it actually tries.
//
//   Coexistence, verified here (Debian 12, Mesa 22.3 llvmpipe; tests/gl): yes. libEGL (glvnd +
//   Mesa) and libOSMesa can be loaded in one process, and EGL and OSMesa contexts can exist
//   together and be made current in turn on one thread, each call reaching the context whose
//   table it came from, with identical rendering. One trap, handled in makeCurrent(): both back
//   ends drive the same Mesa dispatch, so making an OSMesa context current behind EGL's back
//   leaves EGL believing its context is still current, and a later eglMakeCurrent of it is
//   skipped -- GL calls then silently reach the OSMesa context. So OSMesa's makeCurrent first
//   releases the thread's EGL context, and EGL's releases before binding. Both libraries end up
//   in one process with `auto` only when EGL fails after libEGL was loaded (or when a program
//   asks for both). Library handles are never closed, and EGL displays are initialised once
//   per process and never terminated (eglTerminate would kill the contexts of every other user
//   of the same display, e.g. another GL plugin holding its own copy of this library).
//
// Thread rule
//   A context is current on one thread: the thread that called GlContext::create, where it is
//   left current. GL plugins make every GL call -- and create and destroy every GL object and the
//   context itself -- on that thread. makeCurrent() from any other thread throws GlError.
//
// Failure
//   When no back end can start, create() returns null and the report lists each back end tried,
//   what failed and why ("EGL: libEGL.so.1 not found (...)", "EGL: surfaceless platform:
//   eglInitialize failed: EGL_NOT_INITIALIZED", "OSMesa: context creation failed ..."), and ends
//   with the line kGlNoBackendAdvice. Plugins turn that report into their error.
//
// Test hooks: PBRT_GL_TEST_HIDE_EGL=1 / PBRT_GL_TEST_HIDE_OSMESA=1 make that back end's library
// count as not found, so the failure paths can be exercised on a machine that has both.
#pragma once

#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

#include <glad/gl.h>

namespace pbrt {

enum class GlBackend { Auto, Egl, OSMesa };

// "auto", "egl", "osmesa" (any letter case); nullopt for anything else.
std::optional<GlBackend> parseGlBackend(std::string_view name);
// "auto", "egl", "osmesa".
const char* glBackendName(GlBackend backend);

// The plugin parameter and the environment variable that choose the back end.
inline constexpr const char* kGlBackendParam = "glbackend";
inline constexpr const char* kGlBackendDefault = "auto";
inline constexpr const char* kGlBackendParamDescription =
    "GL back end: \"egl\", \"osmesa\" or \"auto\" (EGL, then OSMesa; the environment variable "
    "PBRT_GL_BACKEND replaces \"auto\")";
inline constexpr const char* kGlBackendEnv = "PBRT_GL_BACKEND";
// The last line of every failure report.
inline constexpr const char* kGlNoBackendAdvice =
    "the 'visibility' integrator computes the same maps without GL";

// Errors of this library and of gl_util.h (GL errors, shader compilation, framebuffers).
class GlError : public std::runtime_error {
  public:
    using std::runtime_error::runtime_error;
};

enum class EglPlatform { Device, Surfaceless };

// How create() looks for a back end. The defaults are what plugins use.
struct GlContextOptions {
    std::string eglLibrary = "libEGL.so.1";
    std::string osmesaLibrary = "libOSMesa.so.8";
    // EGL platforms, in the order tried.
    std::vector<EglPlatform> eglPlatforms = {EglPlatform::Device, EglPlatform::Surfaceless};
    // Read PBRT_GL_BACKEND, PBRT_GL_EGL_DEVICE and the test hooks.
    bool useEnvironment = true;
};

// The back end create() will try: `requested` unless it is Auto, then PBRT_GL_BACKEND if set.
// nullopt (with *error set) when PBRT_GL_BACKEND holds an invalid name.
std::optional<GlBackend> resolveGlBackend(GlBackend requested, std::string* error = nullptr);

class GlContext {
  public:
    // Creates a context, loads its GL entry points and leaves it current on the calling thread,
    // which becomes its owner thread. Returns null when no back end could start; then
    // *failureReport (if given) says what was tried and why each failed. On success
    // *failureReport is set to notes() (attempts that failed before the one that worked).
    static std::unique_ptr<GlContext> create(GlBackend requested,
                                             std::string* failureReport = nullptr);
    static std::unique_ptr<GlContext> create(GlBackend requested, const GlContextOptions& options,
                                             std::string* failureReport = nullptr);

    // Destroy on the owner thread, after the GL objects made in it (gl_util.h wrappers).
    ~GlContext();
    GlContext(const GlContext&) = delete;
    GlContext& operator=(const GlContext&) = delete;

    // Makes the context current on the calling thread, which must be the owner thread.
    // Throws GlError otherwise, or if the back end refuses.
    void makeCurrent();
    // Releases the context from the calling (owner) thread.
    void doneCurrent();

    // The context's own GL entry points; valid while the context is current.
    const GladGLContext& gl() const { return gl_; }

    GlBackend backend() const { return backend_; }
    // "egl" or "osmesa".
    std::string backendName() const { return glBackendName(backend_); }
    // The winning platform/device, e.g. "EGL device platform, device 0 of 1 (software,
    // EGL_MESA_device_software)", "EGL surfaceless platform", "OSMesa 4.5 core".
    std::string description() const { return description_; }
    std::string renderer() const { return renderer_; }  // GL_RENDERER
    std::string vendor() const { return vendor_; }      // GL_VENDOR
    std::string version() const { return version_; }    // GL_VERSION
    int majorVersion() const { return major_; }
    int minorVersion() const { return minor_; }
    bool atLeast(int major, int minor) const {
        return major_ > major || (major_ == major && minor_ >= minor);
    }
    // One line for logs: backend, description, renderer, version.
    std::string summary() const;
    // Attempts that failed before this context was made (empty if the first one worked).
    const std::string& notes() const { return notes_; }
    std::thread::id ownerThread() const { return owner_; }

    // Back-end specifics (defined in gl_context.cpp).
    class Impl;

  private:
    GlContext() = default;

    std::unique_ptr<Impl> impl_;
    GladGLContext gl_{};
    GlBackend backend_ = GlBackend::Egl;
    std::string description_, renderer_, vendor_, version_, notes_;
    int major_ = 0, minor_ = 0;
    std::thread::id owner_;
};

}  // namespace pbrt
