// Headless GL contexts through EGL and OSMesa; see gl_context.h.
#include "gl/gl_context.h"

#include <dlfcn.h>

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <cstring>
#include <map>
#include <mutex>
#include <sstream>
#include <type_traits>
#include <utility>

// Types and constants only: every EGL and OSMesa function is reached through dlsym or the
// back end's GetProcAddress, never through a link-time symbol.
#define EGL_EGL_PROTOTYPES 0
#define EGL_NO_PLATFORM_SPECIFIC_TYPES 1
#include <EGL/egl.h>
#include <EGL/eglext.h>
// glad's gl.h (through gl_context.h) has defined __gl_h_, so the <GL/gl.h> that osmesa.h
// includes is skipped and glad's GL types are used. Its prototypes are only used for decltype.
#include <GL/osmesa.h>

namespace pbrt {

// What a back end does for a GlContext.
class GlContext::Impl {
  public:
    virtual ~Impl() = default;
    // Makes the context current on the calling thread; false with *why set on failure.
    virtual bool makeCurrent(std::string* why) = 0;
    virtual void doneCurrent() = 0;
    // A GL entry point, through the back end's GetProcAddress.
    virtual GLADapiproc proc(const char* name) = 0;
};

namespace {

// ---------------------------------------------------------------------------------------------
// Small helpers.

std::string lowerCase(std::string_view s) {
    std::string out(s);
    for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return out;
}

const char* env(const GlContextOptions& options, const char* name) {
    if (!options.useEnvironment) return nullptr;
    const char* value = std::getenv(name);
    return value && *value ? value : nullptr;
}

bool envFlag(const GlContextOptions& options, const char* name) {
    const char* value = env(options, name);
    return value && std::strcmp(value, "0") != 0;
}

// Whether the space-separated extension list holds `name` as a whole word.
bool hasExtension(const char* list, std::string_view name) {
    if (!list) return false;
    std::string_view rest(list);
    while (!rest.empty()) {
        size_t end = rest.find(' ');
        std::string_view word = rest.substr(0, end);
        if (word == name) return true;
        if (end == std::string_view::npos) break;
        rest.remove_prefix(end + 1);
    }
    return false;
}

template <typename F>
F symbol(void* library, const char* name) {
    void* p = dlsym(library, name);
    F f;
    static_assert(sizeof(f) == sizeof(p), "function and object pointers differ in size");
    std::memcpy(&f, &p, sizeof(f));
    return f;
}

// Opens a back end's library once per process and never closes it (unloading a GL driver
// under live contexts or atexit handlers is not safe).
void* openLibrary(const std::string& name, std::string* why) {
    static std::mutex mutex;
    static std::map<std::string, void*> opened;
    std::lock_guard<std::mutex> lock(mutex);
    auto it = opened.find(name);
    if (it != opened.end()) return it->second;
    dlerror();
    void* handle = dlopen(name.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (!handle) {
        const char* error = dlerror();
        std::string detail = error ? error : "dlopen failed";
        bool missing = detail.find("No such file") != std::string::npos;
        *why = name + (missing ? " not found (" : " could not be loaded (") + detail + ")";
        return nullptr;
    }
    opened.emplace(name, handle);
    return handle;
}

// Switching between the back ends on one thread. Both drive the same Mesa dispatch (libglapi),
// and each keeps its own idea of what is current: making an OSMesa context current while an
// EGL context is current leaves EGL believing its context is still current, so a later
// eglMakeCurrent of that context is skipped as a no-op and its GL calls silently reach the
// OSMesa context; and OSMesaGetCurrentContext reports an EGL context as current, so it cannot be
// used to tell. Verified with Mesa 22.3 (tests/gl). Hence:
//  - before an OSMesa context is made current, the thread's current EGL context, if any, is
//    released (libEGL looked up with RTLD_NOLOAD, which also covers a copy of this library in
//    another plugin that loaded it);
//  - an EGL context is made current by releasing the thread's current EGL context first, so
//    that eglMakeCurrent always really binds, whatever OSMesa did in between.
void releaseCurrentEgl() {
    void* library = dlopen("libEGL.so.1", RTLD_LAZY | RTLD_LOCAL | RTLD_NOLOAD);
    if (!library) return;
    auto bindApi = symbol<PFNEGLBINDAPIPROC>(library, "eglBindAPI");
    auto currentContext = symbol<PFNEGLGETCURRENTCONTEXTPROC>(library, "eglGetCurrentContext");
    auto currentDisplay = symbol<PFNEGLGETCURRENTDISPLAYPROC>(library, "eglGetCurrentDisplay");
    auto makeCurrent = symbol<PFNEGLMAKECURRENTPROC>(library, "eglMakeCurrent");
    if (bindApi && currentContext && currentDisplay && makeCurrent && bindApi(EGL_OPENGL_API) &&
        currentContext() != EGL_NO_CONTEXT) {
        makeCurrent(currentDisplay(), EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    }
    dlclose(library);
}

// ---------------------------------------------------------------------------------------------
// EGL.

const char* eglErrorName(EGLint error) {
    switch (error) {
        case EGL_SUCCESS:
            return "EGL_SUCCESS";
        case EGL_NOT_INITIALIZED:
            return "EGL_NOT_INITIALIZED";
        case EGL_BAD_ACCESS:
            return "EGL_BAD_ACCESS";
        case EGL_BAD_ALLOC:
            return "EGL_BAD_ALLOC";
        case EGL_BAD_ATTRIBUTE:
            return "EGL_BAD_ATTRIBUTE";
        case EGL_BAD_CONFIG:
            return "EGL_BAD_CONFIG";
        case EGL_BAD_CONTEXT:
            return "EGL_BAD_CONTEXT";
        case EGL_BAD_CURRENT_SURFACE:
            return "EGL_BAD_CURRENT_SURFACE";
        case EGL_BAD_DISPLAY:
            return "EGL_BAD_DISPLAY";
        case EGL_BAD_MATCH:
            return "EGL_BAD_MATCH";
        case EGL_BAD_NATIVE_PIXMAP:
            return "EGL_BAD_NATIVE_PIXMAP";
        case EGL_BAD_NATIVE_WINDOW:
            return "EGL_BAD_NATIVE_WINDOW";
        case EGL_BAD_PARAMETER:
            return "EGL_BAD_PARAMETER";
        case EGL_BAD_SURFACE:
            return "EGL_BAD_SURFACE";
        case EGL_CONTEXT_LOST:
            return "EGL_CONTEXT_LOST";
        case EGL_BAD_DEVICE_EXT:
            return "EGL_BAD_DEVICE_EXT";
        default:
            return "unknown EGL error";
    }
}

// The EGL entry points this library uses, resolved once per library name.
struct EglApi {
    PFNEGLGETPROCADDRESSPROC GetProcAddress = nullptr;
    PFNEGLGETERRORPROC GetError = nullptr;
    PFNEGLQUERYSTRINGPROC QueryString = nullptr;
    PFNEGLINITIALIZEPROC Initialize = nullptr;
    PFNEGLBINDAPIPROC BindAPI = nullptr;
    PFNEGLCHOOSECONFIGPROC ChooseConfig = nullptr;
    PFNEGLCREATECONTEXTPROC CreateContext = nullptr;
    PFNEGLDESTROYCONTEXTPROC DestroyContext = nullptr;
    PFNEGLMAKECURRENTPROC MakeCurrent = nullptr;
    PFNEGLGETCURRENTCONTEXTPROC GetCurrentContext = nullptr;
    // Client extensions (through GetProcAddress); null when not offered.
    PFNEGLGETPLATFORMDISPLAYEXTPROC GetPlatformDisplayEXT = nullptr;
    PFNEGLQUERYDEVICESEXTPROC QueryDevicesEXT = nullptr;
    PFNEGLQUERYDEVICESTRINGEXTPROC QueryDeviceStringEXT = nullptr;
    std::string clientExtensions;

    std::string error() const { return eglErrorName(GetError()); }
};

const EglApi* loadEgl(const std::string& library, std::string* why) {
    static std::mutex mutex;
    static std::map<std::string, EglApi> loaded;
    std::lock_guard<std::mutex> lock(mutex);
    auto it = loaded.find(library);
    if (it != loaded.end()) return &it->second;

    void* handle = openLibrary(library, why);
    if (!handle) return nullptr;
    EglApi api;
    const char* missing = nullptr;
    auto need = [&](auto& f, const char* name) {
        f = symbol<std::remove_reference_t<decltype(f)>>(handle, name);
        if (!f && !missing) missing = name;
    };
    need(api.GetProcAddress, "eglGetProcAddress");
    need(api.GetError, "eglGetError");
    need(api.QueryString, "eglQueryString");
    need(api.Initialize, "eglInitialize");
    need(api.BindAPI, "eglBindAPI");
    need(api.ChooseConfig, "eglChooseConfig");
    need(api.CreateContext, "eglCreateContext");
    need(api.DestroyContext, "eglDestroyContext");
    need(api.MakeCurrent, "eglMakeCurrent");
    need(api.GetCurrentContext, "eglGetCurrentContext");
    if (missing) {
        *why = library + " lacks " + missing;
        return nullptr;
    }
    // Client extensions need EGL 1.5 or EGL_EXT_client_extensions; null otherwise.
    const char* client = api.QueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
    if (client) api.clientExtensions = client;
    auto proc = [&](auto& f, const char* name) {
        f = reinterpret_cast<std::remove_reference_t<decltype(f)>>(api.GetProcAddress(name));
    };
    if (hasExtension(client, "EGL_EXT_platform_base")) {
        proc(api.GetPlatformDisplayEXT, "eglGetPlatformDisplayEXT");
    }
    if (hasExtension(client, "EGL_EXT_device_enumeration") ||
        hasExtension(client, "EGL_EXT_device_base")) {
        proc(api.QueryDevicesEXT, "eglQueryDevicesEXT");
    }
    if (hasExtension(client, "EGL_EXT_device_query") ||
        hasExtension(client, "EGL_EXT_device_base")) {
        proc(api.QueryDeviceStringEXT, "eglQueryDeviceStringEXT");
    }
    return &loaded.emplace(library, api).first->second;
}

class EglImpl final : public GlContext::Impl {
  public:
    EglImpl(const EglApi& egl, EGLDisplay display, EGLContext context)
        : egl_(egl), display_(display), context_(context) {}
    ~EglImpl() override {
        if (egl_.GetCurrentContext() == context_) {
            egl_.MakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
        }
        egl_.DestroyContext(display_, context_);
        // The display stays initialised: see "Coexistence" in gl_context.h.
    }
    bool makeCurrent(std::string* why) override {
        if (!egl_.BindAPI(EGL_OPENGL_API)) {
            *why = std::string("eglBindAPI(EGL_OPENGL_API) failed: ") + egl_.error();
            return false;
        }
        // Release first, so that the bind is never skipped (see releaseCurrentEgl).
        if (egl_.GetCurrentContext() != EGL_NO_CONTEXT) {
            egl_.MakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
        }
        if (!egl_.MakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, context_)) {
            *why = std::string("eglMakeCurrent failed: ") + egl_.error();
            return false;
        }
        return true;
    }
    void doneCurrent() override {
        if (egl_.GetCurrentContext() == context_) {
            egl_.MakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
        }
    }
    GLADapiproc proc(const char* name) override {
        return reinterpret_cast<GLADapiproc>(egl_.GetProcAddress(name));
    }

  private:
    const EglApi& egl_;
    EGLDisplay display_;
    EGLContext context_;
};

// Makes a current OpenGL core context on an EGL display; null with *why set otherwise.
std::unique_ptr<GlContext::Impl> eglContextOn(const EglApi& egl, EGLDisplay display,
                                              std::string* why) {
    if (display == EGL_NO_DISPLAY) {
        *why = "eglGetPlatformDisplayEXT failed: " + egl.error();
        return nullptr;
    }
    EGLint eglMajor = 0, eglMinor = 0;
    if (!egl.Initialize(display, &eglMajor, &eglMinor)) {
        *why = "eglInitialize failed: " + egl.error();
        return nullptr;
    }
    const char* extensions = egl.QueryString(display, EGL_EXTENSIONS);
    const char* apis = egl.QueryString(display, EGL_CLIENT_APIS);
    if (!hasExtension(apis, "OpenGL")) {
        *why = std::string("the display offers no desktop OpenGL (EGL_CLIENT_APIS: ") +
               (apis ? apis : "none") + ")";
        return nullptr;
    }
    bool eglAtLeast15 = eglMajor > 1 || (eglMajor == 1 && eglMinor >= 5);
    if (!eglAtLeast15 && !hasExtension(extensions, "EGL_KHR_create_context")) {
        *why = "the display lacks EGL_KHR_create_context";
        return nullptr;
    }
    if (!hasExtension(extensions, "EGL_KHR_surfaceless_context")) {
        *why = "the display lacks EGL_KHR_surfaceless_context";
        return nullptr;
    }
    if (!egl.BindAPI(EGL_OPENGL_API)) {
        *why = "eglBindAPI(EGL_OPENGL_API) failed: " + egl.error();
        return nullptr;
    }
    EGLConfig config = EGL_NO_CONFIG_KHR;
    if (!hasExtension(extensions, "EGL_KHR_no_config_context")) {
        // Any config that can render OpenGL; no surface is ever made from it.
        const EGLint attributes[] = {EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_SURFACE_TYPE,
                                     EGL_DONT_CARE, EGL_NONE};
        EGLint count = 0;
        if (!egl.ChooseConfig(display, attributes, &config, 1, &count) || count < 1) {
            *why = "eglChooseConfig found no OpenGL config: " + egl.error();
            return nullptr;
        }
    }
    std::string refusals;
    for (auto [major, minor] : {std::pair{4, 5}, std::pair{4, 3}}) {
        const EGLint attributes[] = {EGL_CONTEXT_MAJOR_VERSION_KHR,
                                     major,
                                     EGL_CONTEXT_MINOR_VERSION_KHR,
                                     minor,
                                     EGL_CONTEXT_OPENGL_PROFILE_MASK_KHR,
                                     EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT_KHR,
                                     EGL_NONE};
        EGLContext context = egl.CreateContext(display, config, EGL_NO_CONTEXT, attributes);
        if (context == EGL_NO_CONTEXT) {
            refusals += (refusals.empty() ? "" : ", ") + std::to_string(major) + "." +
                        std::to_string(minor) + " core: " + egl.error();
            continue;
        }
        auto impl = std::make_unique<EglImpl>(egl, display, context);
        if (!impl->makeCurrent(why)) return nullptr;  // ~EglImpl destroys the context
        return impl;
    }
    *why = "eglCreateContext failed (" + refusals + ")";
    return nullptr;
}

struct EglDevice {
    EGLDeviceEXT device;
    int index;
    int rank;           // 0 NVIDIA, 1 other hardware, 2 software
    std::string label;  // "device 0 of 2 (NVIDIA, /dev/dri/card1)"
};

std::vector<EglDevice> eglDevices(const EglApi& egl, std::string* why) {
    if (!hasExtension(egl.clientExtensions.c_str(), "EGL_EXT_platform_device") ||
        !egl.GetPlatformDisplayEXT || !egl.QueryDevicesEXT) {
        *why = "libEGL does not offer EGL_EXT_platform_device with device enumeration";
        return {};
    }
    EGLint count = 0;
    if (!egl.QueryDevicesEXT(0, nullptr, &count)) {
        *why = "eglQueryDevicesEXT failed: " + egl.error();
        return {};
    }
    std::vector<EGLDeviceEXT> handles(static_cast<size_t>(std::max(count, 0)));
    if (count > 0 && !egl.QueryDevicesEXT(count, handles.data(), &count)) {
        *why = "eglQueryDevicesEXT failed: " + egl.error();
        return {};
    }
    handles.resize(static_cast<size_t>(std::max(count, 0)));
    if (handles.empty()) {
        *why = "eglQueryDevicesEXT lists no device";
        return {};
    }
    std::vector<EglDevice> devices;
    for (size_t i = 0; i < handles.size(); ++i) {
        const char* extensions = egl.QueryDeviceStringEXT
                                     ? egl.QueryDeviceStringEXT(handles[i], EGL_EXTENSIONS)
                                     : nullptr;
        std::vector<std::string> traits;
        int rank = 1;
        if (hasExtension(extensions, "EGL_NV_device_cuda")) {
            rank = 0;
            traits.push_back("NVIDIA");
        } else if (hasExtension(extensions, "EGL_MESA_device_software")) {
            rank = 2;
            traits.push_back("software, EGL_MESA_device_software");
        }
        if (hasExtension(extensions, "EGL_EXT_device_drm")) {
            const char* file = egl.QueryDeviceStringEXT(handles[i], EGL_DRM_DEVICE_FILE_EXT);
            if (file) traits.push_back(file);
        }
        std::string label = "device " + std::to_string(i) + " of " + std::to_string(handles.size());
        if (!traits.empty()) {
            label += " (";
            for (size_t t = 0; t < traits.size(); ++t) label += (t ? ", " : "") + traits[t];
            label += ")";
        }
        devices.push_back({handles[i], static_cast<int>(i), rank, label});
    }
    std::stable_sort(devices.begin(), devices.end(),
                     [](const EglDevice& a, const EglDevice& b) { return a.rank < b.rank; });
    return devices;
}

struct Attempt {
    std::unique_ptr<GlContext::Impl> impl;
    std::string description;
};

Attempt createEgl(const GlContextOptions& options, std::vector<std::string>* failures) {
    auto fail = [&](const std::string& what) { failures->push_back("EGL: " + what); };
    if (envFlag(options, "PBRT_GL_TEST_HIDE_EGL")) {
        fail(options.eglLibrary + " not found (hidden by PBRT_GL_TEST_HIDE_EGL)");
        return {};
    }
    std::string why;
    const EglApi* egl = loadEgl(options.eglLibrary, &why);
    if (!egl) {
        fail(why);
        return {};
    }
    // PBRT_GL_EGL_DEVICE=<index> restricts EGL to that device of the device platform.
    const char* deviceChoice = env(options, "PBRT_GL_EGL_DEVICE");
    std::vector<EglPlatform> platforms = options.eglPlatforms;
    if (deviceChoice) platforms = {EglPlatform::Device};
    if (platforms.empty()) fail("no EGL platform to try");

    for (EglPlatform platform : platforms) {
        if (platform == EglPlatform::Surfaceless) {
            if (!hasExtension(egl->clientExtensions.c_str(), "EGL_MESA_platform_surfaceless") ||
                !egl->GetPlatformDisplayEXT) {
                fail("surfaceless platform: libEGL does not offer EGL_MESA_platform_surfaceless");
                continue;
            }
            EGLDisplay display = egl->GetPlatformDisplayEXT(EGL_PLATFORM_SURFACELESS_MESA,
                                                            EGL_DEFAULT_DISPLAY, nullptr);
            if (auto impl = eglContextOn(*egl, display, &why)) {
                return {std::move(impl), "EGL surfaceless platform"};
            }
            fail("surfaceless platform: " + why);
            continue;
        }
        std::vector<EglDevice> devices = eglDevices(*egl, &why);
        if (devices.empty()) {
            fail("device platform: " + why);
            continue;
        }
        if (deviceChoice) {
            char* end = nullptr;
            long wanted = std::strtol(deviceChoice, &end, 10);
            auto it = std::find_if(devices.begin(), devices.end(),
                                   [&](const EglDevice& d) { return d.index == wanted; });
            if (*end != '\0' || it == devices.end()) {
                fail(std::string("device platform: PBRT_GL_EGL_DEVICE=") + deviceChoice +
                     " names no device (libEGL lists " + std::to_string(devices.size()) +
                     ", numbered from 0)");
                continue;
            }
            devices = {*it};
        }
        for (const EglDevice& device : devices) {
            EGLDisplay display =
                egl->GetPlatformDisplayEXT(EGL_PLATFORM_DEVICE_EXT, device.device, nullptr);
            if (auto impl = eglContextOn(*egl, display, &why)) {
                return {std::move(impl), "EGL device platform, " + device.label};
            }
            fail("device platform, " + device.label + ": " + why);
        }
    }
    return {};
}

// ---------------------------------------------------------------------------------------------
// OSMesa.

struct OSMesaApi {
    decltype(&OSMesaCreateContextAttribs) CreateContextAttribs = nullptr;
    decltype(&OSMesaDestroyContext) DestroyContext = nullptr;
    decltype(&OSMesaMakeCurrent) MakeCurrent = nullptr;
    decltype(&OSMesaGetCurrentContext) GetCurrentContext = nullptr;
    decltype(&OSMesaGetProcAddress) GetProcAddress = nullptr;
};

const OSMesaApi* loadOSMesa(const std::string& library, std::string* why) {
    static std::mutex mutex;
    static std::map<std::string, OSMesaApi> loaded;
    std::lock_guard<std::mutex> lock(mutex);
    auto it = loaded.find(library);
    if (it != loaded.end()) return &it->second;

    void* handle = openLibrary(library, why);
    if (!handle) return nullptr;
    OSMesaApi api;
    const char* missing = nullptr;
    auto need = [&](auto& f, const char* name) {
        f = symbol<std::remove_reference_t<decltype(f)>>(handle, name);
        if (!f && !missing) missing = name;
    };
    need(api.CreateContextAttribs, "OSMesaCreateContextAttribs");
    need(api.DestroyContext, "OSMesaDestroyContext");
    need(api.MakeCurrent, "OSMesaMakeCurrent");
    need(api.GetCurrentContext, "OSMesaGetCurrentContext");
    need(api.GetProcAddress, "OSMesaGetProcAddress");
    if (missing) {
        *why = library + " lacks " + missing + " (OSMesa 11.2 or later is needed)";
        return nullptr;
    }
    return &loaded.emplace(library, api).first->second;
}

class OSMesaImpl final : public GlContext::Impl {
  public:
    // The buffer OSMesaMakeCurrent needs; rendering goes to framebuffer objects.
    static constexpr int kBufferSize = 4;

    OSMesaImpl(const OSMesaApi& osmesa, OSMesaContext context)
        : osmesa_(osmesa), context_(context), buffer_(std::malloc(kBufferSize * kBufferSize * 4)) {}
    ~OSMesaImpl() override {
        if (osmesa_.GetCurrentContext() == context_) {
            osmesa_.MakeCurrent(nullptr, nullptr, 0, 0, 0);
        }
        osmesa_.DestroyContext(context_);
        std::free(buffer_);
    }
    bool makeCurrent(std::string* why) override {
        releaseCurrentEgl();
        if (!buffer_ ||
            !osmesa_.MakeCurrent(context_, buffer_, GL_UNSIGNED_BYTE, kBufferSize, kBufferSize)) {
            *why = "OSMesaMakeCurrent failed";
            return false;
        }
        return true;
    }
    void doneCurrent() override {
        if (osmesa_.GetCurrentContext() == context_) {
            osmesa_.MakeCurrent(nullptr, nullptr, 0, 0, 0);
        }
    }
    GLADapiproc proc(const char* name) override {
        return reinterpret_cast<GLADapiproc>(osmesa_.GetProcAddress(name));
    }

  private:
    const OSMesaApi& osmesa_;
    OSMesaContext context_;
    void* buffer_;
};

Attempt createOSMesa(const GlContextOptions& options, std::vector<std::string>* failures) {
    auto fail = [&](const std::string& what) { failures->push_back("OSMesa: " + what); };
    if (envFlag(options, "PBRT_GL_TEST_HIDE_OSMESA")) {
        fail(options.osmesaLibrary + " not found (hidden by PBRT_GL_TEST_HIDE_OSMESA)");
        return {};
    }
    std::string why;
    const OSMesaApi* osmesa = loadOSMesa(options.osmesaLibrary, &why);
    if (!osmesa) {
        fail(why);
        return {};
    }
    for (auto [major, minor] : {std::pair{4, 5}, std::pair{3, 3}}) {
        const int attributes[] = {OSMESA_FORMAT,
                                  OSMESA_RGBA,
                                  OSMESA_DEPTH_BITS,
                                  0,
                                  OSMESA_STENCIL_BITS,
                                  0,
                                  OSMESA_ACCUM_BITS,
                                  0,
                                  OSMESA_PROFILE,
                                  OSMESA_CORE_PROFILE,
                                  OSMESA_CONTEXT_MAJOR_VERSION,
                                  major,
                                  OSMESA_CONTEXT_MINOR_VERSION,
                                  minor,
                                  0};
        OSMesaContext context = osmesa->CreateContextAttribs(attributes, nullptr);
        if (!context) continue;
        auto impl = std::make_unique<OSMesaImpl>(*osmesa, context);
        if (!impl->makeCurrent(&why)) {
            fail(why);
            return {};
        }
        return {std::move(impl),
                "OSMesa " + std::to_string(major) + "." + std::to_string(minor) + " core"};
    }
    fail("context creation failed (OSMesaCreateContextAttribs refused OpenGL 4.5 and 3.3 core)");
    return {};
}

GLADapiproc loadGlProc(void* impl, const char* name) {
    return static_cast<GlContext::Impl*>(impl)->proc(name);
}

std::string glString(const GladGLContext& gl, GLenum name) {
    const GLubyte* s = gl.GetString(name);
    return s ? reinterpret_cast<const char*>(s) : "";
}

}  // namespace

// ---------------------------------------------------------------------------------------------

std::optional<GlBackend> parseGlBackend(std::string_view name) {
    std::string n = lowerCase(name);
    if (n == "auto") return GlBackend::Auto;
    if (n == "egl") return GlBackend::Egl;
    if (n == "osmesa") return GlBackend::OSMesa;
    return std::nullopt;
}

const char* glBackendName(GlBackend backend) {
    switch (backend) {
        case GlBackend::Auto:
            return "auto";
        case GlBackend::Egl:
            return "egl";
        case GlBackend::OSMesa:
            return "osmesa";
    }
    return "?";
}

std::optional<GlBackend> resolveGlBackend(GlBackend requested, std::string* error) {
    if (requested != GlBackend::Auto) return requested;
    const char* value = std::getenv(kGlBackendEnv);
    if (!value || !*value) return GlBackend::Auto;
    if (auto parsed = parseGlBackend(value)) return parsed;
    if (error) {
        *error = std::string(kGlBackendEnv) + "=\"" + value +
                 "\" is not a GL back end (use \"egl\", \"osmesa\" or \"auto\")";
    }
    return std::nullopt;
}

std::unique_ptr<GlContext> GlContext::create(GlBackend requested, std::string* failureReport) {
    return create(requested, GlContextOptions{}, failureReport);
}

std::unique_ptr<GlContext> GlContext::create(GlBackend requested, const GlContextOptions& options,
                                             std::string* failureReport) {
    std::vector<std::string> failures;
    std::string request = std::string("glbackend \"") + glBackendName(requested) + "\"";
    GlBackend backend = requested;
    if (requested == GlBackend::Auto && options.useEnvironment) {
        std::string error;
        std::optional<GlBackend> resolved = resolveGlBackend(requested, &error);
        if (const char* value = std::getenv(kGlBackendEnv); value && *value) {
            request += std::string(", ") + kGlBackendEnv + "=" + value;
        }
        if (!resolved) failures.push_back(error);
        backend = resolved.value_or(GlBackend::Auto);
    }
    std::vector<GlBackend> order;
    if (failures.empty()) {
        if (backend == GlBackend::Auto) {
            order = {GlBackend::Egl, GlBackend::OSMesa};
        } else {
            order = {backend};
        }
    }

    for (GlBackend candidate : order) {
        Attempt attempt = candidate == GlBackend::Egl ? createEgl(options, &failures)
                                                      : createOSMesa(options, &failures);
        if (!attempt.impl) continue;
        std::unique_ptr<GlContext> context(new GlContext());
        context->impl_ = std::move(attempt.impl);
        const char* prefix = candidate == GlBackend::Egl ? "EGL: " : "OSMesa: ";
        int loaded = gladLoadGLContextUserPtr(&context->gl_, &loadGlProc, context->impl_.get());
        if (!loaded || !context->gl_.GetString || !context->gl_.GetIntegerv) {
            failures.push_back(std::string(prefix) + attempt.description +
                               ": glad could not load the GL entry points");
            continue;
        }
        context->backend_ = candidate;
        context->description_ = attempt.description;
        context->owner_ = std::this_thread::get_id();
        context->renderer_ = glString(context->gl_, GL_RENDERER);
        context->vendor_ = glString(context->gl_, GL_VENDOR);
        context->version_ = glString(context->gl_, GL_VERSION);
        context->gl_.GetIntegerv(GL_MAJOR_VERSION, &context->major_);
        context->gl_.GetIntegerv(GL_MINOR_VERSION, &context->minor_);
        for (const std::string& f : failures) {
            context->notes_ += (context->notes_.empty() ? "" : "\n") + f;
        }
        if (failureReport) *failureReport = context->notes_;
        return context;
    }

    if (failureReport) {
        std::ostringstream report;
        report << "no OpenGL context could be created (" << request << ")";
        if (!order.empty()) {
            report << "; tried ";
            for (size_t i = 0; i < order.size(); ++i) {
                report << (i ? ", then " : "") << (order[i] == GlBackend::Egl ? "EGL" : "OSMesa");
            }
        }
        report << ":\n";
        for (const std::string& f : failures) report << "  " << f << "\n";
        report << kGlNoBackendAdvice;
        *failureReport = report.str();
    }
    return nullptr;
}

GlContext::~GlContext() = default;

void GlContext::makeCurrent() {
    if (std::this_thread::get_id() != owner_) {
        throw GlError(
            "GlContext::makeCurrent called from a thread other than the one that created the "
            "context; GL plugins make every GL call on the thread that created the context");
    }
    std::string why;
    if (!impl_->makeCurrent(&why)) throw GlError(backendName() + ": " + why);
}

void GlContext::doneCurrent() {
    if (std::this_thread::get_id() != owner_) {
        throw GlError(
            "GlContext::doneCurrent called from a thread other than the one that created the "
            "context");
    }
    impl_->doneCurrent();
}

std::string GlContext::summary() const {
    return backendName() + " (" + description_ + "): " + renderer_ + ", OpenGL " + version_;
}

}  // namespace pbrt
