// Tests of the GL support library (src/plugins/gl): both back ends start here (Mesa llvmpipe),
// render a known scene into a framebuffer with exact results, the back-end choice follows the
// parameter and PBRT_GL_BACKEND, and failures say what was tried.
//
// The "only loads its own back end" tests run in a fresh process each (threadsafe death tests,
// which re-execute this binary), since the other tests of one gl_tests run load both libEGL
// and libOSMesa -- which works here, as the coexistence test checks.
#include "gl/gl_context.h"

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "gl/gl_util.h"

namespace pbrt {
namespace {

// Every variable the library reads; cleared for each test and restored after.
const char* const kGlEnvironment[] = {"PBRT_GL_BACKEND", "PBRT_GL_EGL_DEVICE",
                                      "PBRT_GL_TEST_HIDE_EGL", "PBRT_GL_TEST_HIDE_OSMESA"};

class GlEnvironmentTest : public ::testing::Test {
  protected:
    void SetUp() override {
        for (const char* name : kGlEnvironment) {
            const char* value = std::getenv(name);
            saved_.emplace_back(name, value ? std::optional<std::string>(value) : std::nullopt);
            unsetenv(name);
        }
    }
    void TearDown() override {
        for (const auto& [name, value] : saved_) {
            if (value) {
                setenv(name.c_str(), value->c_str(), 1);
            } else {
                unsetenv(name.c_str());
            }
        }
    }
    static void set(const char* name, const char* value) { setenv(name, value, 1); }

  private:
    std::vector<std::pair<std::string, std::optional<std::string>>> saved_;
};

// No GPU device node: EGL can only reach Mesa's software rasteriser (llvmpipe), as on the CPU
// machines this project is developed on. On a GPU machine the EGL checks that name llvmpipe or
// Mesa's software device are skipped; every pixel check still applies.
bool softwareOnlyMachine() {
    std::error_code error;
    return !std::filesystem::exists("/dev/dri", error) &&
           !std::filesystem::exists("/dev/nvidiactl", error);
}

bool expectLlvmpipe(GlBackend backend) {
    return backend == GlBackend::OSMesa || softwareOnlyMachine();
}

bool endsWith(const std::string& s, const std::string& suffix) {
    return s.size() >= suffix.size() &&
           s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

// ---------------------------------------------------------------------------------------------
// The test scene, 16x16 pixels, in pixel coordinates with (0,0) the bottom-left corner:
//   A: the triangle (0,0) (16,0) (0,15), near (z = -0.5), colour kA;
//   B: the rectangle [0,8) x [0,16), far (z = +0.5), colour kB, drawn after A.
// With the depth test on, A wins where both cover a pixel. No pixel centre lies on an edge
// (15(x+.5) + 16(y+.5) = 240 has no integer solution), so every pixel is exact. The image is
// asymmetric under flips in x, in y and under transposition.
constexpr int kSize = 16;
constexpr uint8_t kA[4] = {200, 10, 30, 255};
constexpr uint8_t kB[4] = {100, 50, 250, 128};
constexpr uint8_t kClear[4] = {0, 0, 0, 0};

const uint8_t* expectedColor(int x, int y) {
    bool inA = 15 * (2 * x + 1) + 16 * (2 * y + 1) < 480;
    bool inB = x < 8;
    return inA ? kA : inB ? kB : kClear;
}

constexpr const char* kVertexShader = R"(#version 330 core
layout(location = 0) in vec3 position;
void main() { gl_Position = vec4(position, 1.0); }
)";
constexpr const char* kFragmentShader = R"(#version 330 core
uniform vec4 color;
out vec4 fragColor;
void main() { fragColor = color; }
)";

float ndc(float pixel) {
    return pixel / (kSize / 2.0f) - 1.0f;
}

// Renders the scene into a fresh framebuffer of `format` and reads it back (bottom row first).
std::vector<uint8_t> renderScene(const GladGLContext& gl, GlColorFormat format) {
    GlProgram program(gl, "test scene", kVertexShader, kFragmentShader);
    GlFramebuffer target(gl, kSize, kSize, format, /*depth=*/true);
    const float vertices[] = {// A
                              ndc(0), ndc(0), -0.5f, ndc(16), ndc(0), -0.5f, ndc(0), ndc(15), -0.5f,
                              // B
                              ndc(0), ndc(0), 0.5f, ndc(8), ndc(0), 0.5f, ndc(8), ndc(16), 0.5f,  //
                              ndc(0), ndc(0), 0.5f, ndc(8), ndc(16), 0.5f, ndc(0), ndc(16), 0.5f};
    GlVertexArray vao(gl);
    vao.bind();
    GlBuffer buffer(gl, GL_ARRAY_BUFFER);
    buffer.upload(vertices, sizeof(vertices));
    gl.EnableVertexAttribArray(0);
    gl.VertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 3 * sizeof(float), nullptr);

    target.bind();
    gl.Enable(GL_DEPTH_TEST);
    gl.DepthFunc(GL_LESS);
    gl.Disable(GL_CULL_FACE);
    gl.Disable(GL_BLEND);
    gl.ClearColor(kClear[0] / 255.0f, kClear[1] / 255.0f, kClear[2] / 255.0f, kClear[3] / 255.0f);
    gl.ClearDepth(1.0);
    gl.Clear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    program.use();
    const GLint color = program.requireUniform("color");
    gl.Uniform4f(color, kA[0] / 255.0f, kA[1] / 255.0f, kA[2] / 255.0f, kA[3] / 255.0f);
    gl.DrawArrays(GL_TRIANGLES, 0, 3);
    gl.Uniform4f(color, kB[0] / 255.0f, kB[1] / 255.0f, kB[2] / 255.0f, kB[3] / 255.0f);
    gl.DrawArrays(GL_TRIANGLES, 3, 6);
    checkGlError(gl, "drawing the test scene");
    std::vector<uint8_t> pixels = target.read();
    gl.BindFramebuffer(GL_FRAMEBUFFER, 0);
    gl.BindVertexArray(0);
    return pixels;
}

// Checks every pixel; returns the number of wrong ones (and reports the first few).
int countWrongPixels(const std::vector<uint8_t>& pixels, GlColorFormat format) {
    const int channels = bytesPerPixel(format);
    EXPECT_EQ(pixels.size(), static_cast<size_t>(kSize * kSize * channels));
    if (pixels.size() != static_cast<size_t>(kSize * kSize * channels)) return kSize * kSize;
    int wrong = 0;
    for (int y = 0; y < kSize; ++y) {
        for (int x = 0; x < kSize; ++x) {
            const uint8_t* want = expectedColor(x, y);
            const uint8_t* got = &pixels[static_cast<size_t>((y * kSize + x) * channels)];
            for (int c = 0; c < channels; ++c) {
                if (got[c] != want[c]) {
                    if (++wrong <= 5) {
                        ADD_FAILURE() << "pixel (" << x << ", " << y << ") channel " << c
                                      << ": got " << int(got[c]) << ", want " << int(want[c]);
                    }
                    break;
                }
            }
        }
    }
    return wrong;
}

std::unique_ptr<GlContext> mustCreate(GlBackend backend,
                                      const GlContextOptions& options = GlContextOptions{}) {
    std::string report;
    auto context = GlContext::create(backend, options, &report);
    EXPECT_TRUE(context) << report;
    return context;
}

// ---------------------------------------------------------------------------------------------

TEST(GlBackendName, ParsesTheThreeNames) {
    EXPECT_EQ(parseGlBackend("auto"), GlBackend::Auto);
    EXPECT_EQ(parseGlBackend("egl"), GlBackend::Egl);
    EXPECT_EQ(parseGlBackend("osmesa"), GlBackend::OSMesa);
    EXPECT_EQ(parseGlBackend("OSMesa"), GlBackend::OSMesa);
    EXPECT_EQ(parseGlBackend("EGL"), GlBackend::Egl);
    for (GlBackend b : {GlBackend::Auto, GlBackend::Egl, GlBackend::OSMesa}) {
        EXPECT_EQ(parseGlBackend(glBackendName(b)), b);
    }
}

TEST(GlBackendName, RejectsOtherNames) {
    for (const char* name : {"", "gl", "opengl", "glx", "egl ", "os mesa", "automatic"}) {
        EXPECT_EQ(parseGlBackend(name), std::nullopt) << name;
    }
}

using GlBackendChoice = GlEnvironmentTest;

TEST_F(GlBackendChoice, EnvironmentReplacesAutoOnly) {
    EXPECT_EQ(resolveGlBackend(GlBackend::Auto), GlBackend::Auto);
    set("PBRT_GL_BACKEND", "osmesa");
    EXPECT_EQ(resolveGlBackend(GlBackend::Auto), GlBackend::OSMesa);
    EXPECT_EQ(resolveGlBackend(GlBackend::Egl), GlBackend::Egl);  // explicit wins
    set("PBRT_GL_BACKEND", "egl");
    EXPECT_EQ(resolveGlBackend(GlBackend::OSMesa), GlBackend::OSMesa);
    set("PBRT_GL_BACKEND", "auto");
    EXPECT_EQ(resolveGlBackend(GlBackend::Auto), GlBackend::Auto);
}

TEST_F(GlBackendChoice, InvalidEnvironmentValueIsAnError) {
    set("PBRT_GL_BACKEND", "vulkan");
    std::string error;
    EXPECT_EQ(resolveGlBackend(GlBackend::Auto, &error), std::nullopt);
    EXPECT_NE(error.find("PBRT_GL_BACKEND=\"vulkan\""), std::string::npos) << error;
    // Not consulted when the back end is explicit.
    EXPECT_EQ(resolveGlBackend(GlBackend::OSMesa, &error), GlBackend::OSMesa);

    std::string report;
    EXPECT_FALSE(GlContext::create(GlBackend::Auto, &report));
    EXPECT_NE(report.find("PBRT_GL_BACKEND=\"vulkan\" is not a GL back end"), std::string::npos)
        << report;
    EXPECT_TRUE(endsWith(report, kGlNoBackendAdvice)) << report;
}

// ---------------------------------------------------------------------------------------------
// Each back end on its own.

class GlBackendTest : public GlEnvironmentTest, public ::testing::WithParamInterface<GlBackend> {};

TEST_P(GlBackendTest, CreatesAnLlvmpipeCoreContext) {
    auto context = mustCreate(GetParam());
    ASSERT_TRUE(context);
    EXPECT_EQ(context->backend(), GetParam());
    EXPECT_EQ(context->backendName(), glBackendName(GetParam()));
    // Mesa 22.3 gives llvmpipe with OpenGL 4.5 core through both back ends here.
    if (expectLlvmpipe(GetParam())) {
        EXPECT_NE(context->renderer().find("llvmpipe"), std::string::npos) << context->summary();
        EXPECT_TRUE(context->atLeast(4, 5)) << context->summary();
    } else {
        EXPECT_TRUE(context->atLeast(4, 3)) << context->summary();
    }
    EXPECT_NE(context->version().find("Core Profile"), std::string::npos) << context->version();
    EXPECT_EQ(context->ownerThread(), std::this_thread::get_id());
    EXPECT_TRUE(context->notes().empty()) << context->notes();
    const GladGLContext& gl = context->gl();
    EXPECT_TRUE(gl.DrawArrays && gl.ReadPixels && gl.GenFramebuffers && gl.CreateShader);
    EXPECT_TRUE(gl.ClipControl) << "4.5 entry points are loaded";
    std::printf("[ context  ] %s\n", context->summary().c_str());
}

TEST_P(GlBackendTest, RendersTheSceneExactlyIntoRgba8AndR8) {
    auto context = mustCreate(GetParam());
    ASSERT_TRUE(context);
    EXPECT_EQ(
        countWrongPixels(renderScene(context->gl(), GlColorFormat::RGBA8), GlColorFormat::RGBA8),
        0);
    EXPECT_EQ(countWrongPixels(renderScene(context->gl(), GlColorFormat::R8), GlColorFormat::R8),
              0);
}

TEST_P(GlBackendTest, MakeCurrentAgainAndFromAnotherThread) {
    auto context = mustCreate(GetParam());
    ASSERT_TRUE(context);
    context->doneCurrent();
    context->makeCurrent();
    EXPECT_EQ(
        countWrongPixels(renderScene(context->gl(), GlColorFormat::RGBA8), GlColorFormat::RGBA8),
        0);
    std::string error;
    std::thread other([&] {
        try {
            context->makeCurrent();
        } catch (const GlError& e) {
            error = e.what();
        }
    });
    other.join();
    EXPECT_NE(error.find("thread that created the context"), std::string::npos) << error;
}

TEST_P(GlBackendTest, ShaderAndFramebufferErrorsAreReadable) {
    auto context = mustCreate(GetParam());
    ASSERT_TRUE(context);
    const GladGLContext& gl = context->gl();
    try {
        GlProgram program(gl, "broken", kVertexShader,
                          "#version 330 core\nout vec4 c;\nvoid main() { c = nosuch; }\n");
        ADD_FAILURE() << "a broken shader compiled";
    } catch (const GlError& e) {
        std::string what = e.what();
        EXPECT_NE(what.find("fragment shader of 'broken' failed to compile"), std::string::npos)
            << what;
        EXPECT_NE(what.find("nosuch"), std::string::npos) << what;
        EXPECT_NE(what.find("  3: void main() { c = nosuch; }"), std::string::npos) << what;
    }
    try {
        // The vertex stage writes `v`, which the fragment stage reads as a different type.
        GlProgram program(gl, "mismatch",
                          "#version 330 core\nout vec2 v;\nvoid main() { v = vec2(0); "
                          "gl_Position = vec4(0); }\n",
                          "#version 330 core\nin vec3 v;\nout vec4 c;\nvoid main() { c = "
                          "vec4(v, 1); }\n");
        ADD_FAILURE() << "mismatched stages linked";
    } catch (const GlError& e) {
        EXPECT_NE(std::string(e.what()).find("program 'mismatch' failed to link"),
                  std::string::npos)
            << e.what();
    }
    GlProgram program(gl, "scene", kVertexShader, kFragmentShader);
    EXPECT_GE(program.requireUniform("color"), 0);
    EXPECT_EQ(program.uniformLocation("nosuch"), -1);
    EXPECT_THROW(program.requireUniform("nosuch"), GlError);
    EXPECT_THROW(GlFramebuffer(gl, 0, 16, GlColorFormat::R8), GlError);
    GlFramebuffer target(gl, 8, 4, GlColorFormat::R8, false);
    std::vector<uint8_t> out(64);
    EXPECT_THROW(target.read(4, 0, 8, 4, out.data()), GlError);
    EXPECT_NO_THROW(checkGlError(gl, "nothing"));
    gl.Enable(0x1234);  // not a capability
    try {
        checkGlError(gl, "glEnable(0x1234)");
        ADD_FAILURE() << "no GL error";
    } catch (const GlError& e) {
        EXPECT_NE(std::string(e.what()).find("GL_INVALID_ENUM"), std::string::npos) << e.what();
    }
}

INSTANTIATE_TEST_SUITE_P(Backends, GlBackendTest,
                         ::testing::Values(GlBackend::Egl, GlBackend::OSMesa),
                         [](const auto& info) {
                             return std::string(info.param == GlBackend::Egl ? "Egl" : "OSMesa");
                         });

// ---------------------------------------------------------------------------------------------
// Both back ends, and the choice between them.

using GlContextChoice = GlEnvironmentTest;

// Verifies that libEGL and libOSMesa coexist in one process: contexts of both alive, made
// current in turn on one thread (without doneCurrent in between), each GL call reaching the
// context whose table it came from, both giving the same bytes.
TEST_F(GlContextChoice, BothBackendsCoexistAndGiveIdenticalBytes) {
    std::vector<std::unique_ptr<GlContext>> contexts;
    for (GlBackend b : {GlBackend::Egl, GlBackend::OSMesa, GlBackend::Egl, GlBackend::OSMesa}) {
        contexts.push_back(mustCreate(b));
        ASSERT_TRUE(contexts.back());
        // A per-context state, to see which context a call reaches.
        contexts.back()->gl().PixelStorei(GL_UNPACK_ALIGNMENT, 1 << (contexts.size() - 1));
    }
    auto expectOwnState = [&](size_t i) {
        GLint alignment = 0;
        contexts[i]->gl().GetIntegerv(GL_UNPACK_ALIGNMENT, &alignment);
        EXPECT_EQ(alignment, 1 << i)
            << "context " << i << " (" << contexts[i]->backendName() << ")";
    };
    for (GlColorFormat format : {GlColorFormat::RGBA8, GlColorFormat::R8}) {
        std::vector<uint8_t> first;
        int step = 0;
        for (size_t i : {0, 0, 1, 1, 0, 2, 3, 1, 3, 2, 0}) {
            SCOPED_TRACE("format " + std::to_string(bytesPerPixel(format)) + " byte(s), step " +
                         std::to_string(step++) + ", context " + std::to_string(i));
            contexts[i]->makeCurrent();
            expectOwnState(i);
            std::vector<uint8_t> pixels = renderScene(contexts[i]->gl(), format);
            expectOwnState(i);
            if (first.empty()) {
                first = pixels;
                EXPECT_EQ(countWrongPixels(first, format), 0);
            }
            EXPECT_EQ(pixels, first)
                << "context " << i << " (" << contexts[i]->backendName() << ")";
        }
    }
    contexts[1].reset();
    contexts[0]->makeCurrent();
    expectOwnState(0);
}

// One context per thread, of both back ends, rendering at the same time.
TEST_F(GlContextChoice, ContextsOnSeveralThreadsAtOnce) {
    std::vector<std::string> errors(4);
    std::vector<int> wrong(4, -1);
    std::vector<std::thread> threads;
    for (int t = 0; t < 4; ++t) {
        threads.emplace_back([&, t] {
            try {
                std::string report;
                auto context =
                    GlContext::create(t % 2 ? GlBackend::OSMesa : GlBackend::Egl, &report);
                if (!context) throw GlError(report);
                wrong[t] = 0;
                for (int i = 0; i < 10; ++i) {
                    wrong[t] += countWrongPixels(renderScene(context->gl(), GlColorFormat::RGBA8),
                                                 GlColorFormat::RGBA8);
                }
            } catch (const std::exception& e) {
                errors[t] = e.what();
            }
        });
    }
    for (std::thread& thread : threads) thread.join();
    for (int t = 0; t < 4; ++t) {
        EXPECT_EQ(errors[t], "") << "thread " << t;
        EXPECT_EQ(wrong[t], 0) << "thread " << t;
    }
}

TEST_F(GlContextChoice, AutoPrefersEgl) {
    auto context = mustCreate(GlBackend::Auto);
    ASSERT_TRUE(context);
    EXPECT_EQ(context->backend(), GlBackend::Egl);
    EXPECT_EQ(context->description().rfind("EGL ", 0), 0u) << context->description();
    std::printf("[ auto     ] %s\n", context->summary().c_str());
}

TEST_F(GlContextChoice, EnvironmentMakesAutoPickOSMesa) {
    set("PBRT_GL_BACKEND", "osmesa");
    auto context = mustCreate(GlBackend::Auto);
    ASSERT_TRUE(context);
    EXPECT_EQ(context->backend(), GlBackend::OSMesa);
    EXPECT_EQ(
        countWrongPixels(renderScene(context->gl(), GlColorFormat::RGBA8), GlColorFormat::RGBA8),
        0);
}

TEST_F(GlContextChoice, ExplicitBackendWinsOverEnvironment) {
    set("PBRT_GL_BACKEND", "osmesa");
    auto egl = mustCreate(GlBackend::Egl);
    ASSERT_TRUE(egl);
    EXPECT_EQ(egl->backend(), GlBackend::Egl);
    set("PBRT_GL_BACKEND", "egl");
    auto osmesa = mustCreate(GlBackend::OSMesa);
    ASSERT_TRUE(osmesa);
    EXPECT_EQ(osmesa->backend(), GlBackend::OSMesa);
}

TEST_F(GlContextChoice, EglDevicePlatformPicksMesasSoftwareDevice) {
    if (!softwareOnlyMachine()) GTEST_SKIP() << "a GPU device node exists";
    GlContextOptions options;
    options.eglPlatforms = {EglPlatform::Device};
    auto context = mustCreate(GlBackend::Egl, options);
    ASSERT_TRUE(context);
    EXPECT_EQ(context->description().rfind("EGL device platform, device 0 of ", 0), 0u)
        << context->description();
    EXPECT_NE(context->description().find("EGL_MESA_device_software"), std::string::npos)
        << context->description();
    EXPECT_NE(context->renderer().find("llvmpipe"), std::string::npos);
    EXPECT_EQ(
        countWrongPixels(renderScene(context->gl(), GlColorFormat::RGBA8), GlColorFormat::RGBA8),
        0);
    std::printf("[ device   ] %s\n", context->summary().c_str());
}

TEST_F(GlContextChoice, EglSurfacelessPlatform) {
    GlContextOptions options;
    options.eglPlatforms = {EglPlatform::Surfaceless};
    auto context = mustCreate(GlBackend::Egl, options);
    ASSERT_TRUE(context);
    EXPECT_EQ(context->description(), "EGL surfaceless platform");
    if (softwareOnlyMachine()) {
        EXPECT_NE(context->renderer().find("llvmpipe"), std::string::npos);
    }
    EXPECT_EQ(
        countWrongPixels(renderScene(context->gl(), GlColorFormat::RGBA8), GlColorFormat::RGBA8),
        0);
    std::printf("[ surfless ] %s\n", context->summary().c_str());
}

TEST_F(GlContextChoice, EglDeviceFromEnvironment) {
    set("PBRT_GL_EGL_DEVICE", "0");
    auto context = mustCreate(GlBackend::Egl);
    ASSERT_TRUE(context);
    EXPECT_EQ(context->description().rfind("EGL device platform, device 0 of ", 0), 0u)
        << context->description();

    set("PBRT_GL_EGL_DEVICE", "99");
    std::string report;
    EXPECT_FALSE(GlContext::create(GlBackend::Egl, &report));
    EXPECT_NE(report.find("EGL: device platform: PBRT_GL_EGL_DEVICE=99 names no device"),
              std::string::npos)
        << report;
    EXPECT_EQ(report.find("surfaceless"), std::string::npos) << report;
}

// ---------------------------------------------------------------------------------------------
// Failures.

using GlContextFailure = GlEnvironmentTest;

TEST_F(GlContextFailure, MissingLibrariesAreReportedWithTheAlternative) {
    GlContextOptions options;
    options.eglLibrary = "libEGL-missing.so.1";
    options.osmesaLibrary = "libOSMesa-missing.so.8";
    std::string report;
    EXPECT_FALSE(GlContext::create(GlBackend::Auto, options, &report));
    EXPECT_NE(report.find("no OpenGL context could be created (glbackend \"auto\"); tried EGL, "
                          "then OSMesa:"),
              std::string::npos)
        << report;
    EXPECT_NE(report.find("\n  EGL: libEGL-missing.so.1 not found ("), std::string::npos) << report;
    EXPECT_NE(report.find("\n  OSMesa: libOSMesa-missing.so.8 not found ("), std::string::npos)
        << report;
    EXPECT_TRUE(endsWith(report, "\nthe 'visibility' integrator computes the same maps without GL"))
        << report;

    // An explicit back end tries only that one.
    EXPECT_FALSE(GlContext::create(GlBackend::OSMesa, options, &report));
    EXPECT_EQ(report.find("EGL:"), std::string::npos) << report;
    EXPECT_NE(report.find("OSMesa: libOSMesa-missing.so.8 not found"), std::string::npos);
    EXPECT_TRUE(endsWith(report, kGlNoBackendAdvice)) << report;
}

TEST_F(GlContextFailure, NotALibraryIsReported) {
    GlContextOptions options;
    options.osmesaLibrary = PBRT_GL_TEST_NOT_A_LIBRARY;  // this source file
    std::string report;
    EXPECT_FALSE(GlContext::create(GlBackend::OSMesa, options, &report));
    EXPECT_NE(report.find("could not be loaded"), std::string::npos) << report;
    EXPECT_TRUE(endsWith(report, kGlNoBackendAdvice)) << report;
}

TEST_F(GlContextFailure, NoEglPlatformAccepted) {
    GlContextOptions options;
    options.eglPlatforms = {};
    std::string report;
    EXPECT_FALSE(GlContext::create(GlBackend::Egl, options, &report));
    EXPECT_NE(report.find("EGL: no EGL platform to try"), std::string::npos) << report;
}

TEST_F(GlContextFailure, HiddenEglFallsBackToOSMesaAndSaysSo) {
    set("PBRT_GL_TEST_HIDE_EGL", "1");
    std::string notes;
    auto context = GlContext::create(GlBackend::Auto, &notes);
    ASSERT_TRUE(context) << notes;
    EXPECT_EQ(context->backend(), GlBackend::OSMesa);
    EXPECT_EQ(notes, "EGL: libEGL.so.1 not found (hidden by PBRT_GL_TEST_HIDE_EGL)");
    EXPECT_EQ(context->notes(), notes);
}

TEST_F(GlContextFailure, BothHiddenGivesTheFullReport) {
    set("PBRT_GL_TEST_HIDE_EGL", "1");
    set("PBRT_GL_TEST_HIDE_OSMESA", "1");
    set("PBRT_GL_BACKEND", "auto");
    std::string report;
    EXPECT_FALSE(GlContext::create(GlBackend::Auto, &report));
    EXPECT_EQ(report,
              "no OpenGL context could be created (glbackend \"auto\", PBRT_GL_BACKEND=auto); "
              "tried EGL, then OSMesa:\n"
              "  EGL: libEGL.so.1 not found (hidden by PBRT_GL_TEST_HIDE_EGL)\n"
              "  OSMesa: libOSMesa.so.8 not found (hidden by PBRT_GL_TEST_HIDE_OSMESA)\n"
              "the 'visibility' integrator computes the same maps without GL");
}

TEST_F(GlContextFailure, UseEnvironmentFalseIgnoresTheVariables) {
    set("PBRT_GL_TEST_HIDE_EGL", "1");
    set("PBRT_GL_BACKEND", "osmesa");
    GlContextOptions options;
    options.useEnvironment = false;
    auto context = mustCreate(GlBackend::Auto, options);
    ASSERT_TRUE(context);
    EXPECT_EQ(context->backend(), GlBackend::Egl);
}

// ---------------------------------------------------------------------------------------------
// Each in a fresh process: a process only loads the back end it uses, and never libGL or
// libOpenGL.

// The shared libraries mapped into this process whose path contains `part`.
bool mapped(const std::string& part) {
    std::ifstream maps("/proc/self/maps");
    std::string line;
    while (std::getline(maps, line)) {
        if (line.find(part) != std::string::npos) return true;
    }
    return false;
}

// Runs in the death-test child; its exit code is the number of failed checks.
int backendAloneChild(GlBackend backend) {
    int failures = 0;
    auto check = [&](bool ok, const char* what) {
        if (!ok) {
            std::fprintf(stderr, "check failed: %s\n", what);
            ++failures;
        }
    };
    std::string report;
    check(!mapped("/libEGL") && !mapped("/libOSMesa"), "no back end loaded before create()");
    {
        auto context = GlContext::create(backend, &report);
        check(context != nullptr, report.c_str());
        if (context) {
            std::vector<uint8_t> pixels = renderScene(context->gl(), GlColorFormat::RGBA8);
            int wrong = 0;
            for (int y = 0; y < kSize; ++y) {
                for (int x = 0; x < kSize; ++x) {
                    const uint8_t* want = expectedColor(x, y);
                    for (int c = 0; c < 4; ++c) {
                        wrong += pixels[static_cast<size_t>((y * kSize + x) * 4 + c)] != want[c];
                    }
                }
            }
            check(wrong == 0, "exact pixels");
        }
        if (backend == GlBackend::Egl) {
            check(mapped("/libEGL.so.1"), "libEGL loaded");
            check(!mapped("/libOSMesa"), "libOSMesa not loaded");
        } else {
            check(mapped("/libOSMesa.so.8"), "libOSMesa loaded");
            check(!mapped("/libEGL"), "no libEGL* loaded");
        }
        check(!mapped("/libGL.so") && !mapped("/libOpenGL.so") && !mapped("/libGLX"),
              "no libGL, libOpenGL or libGLX loaded");
    }
    std::fflush(stderr);
    return failures;
}

class GlProcessDeathTest : public GlEnvironmentTest {
  protected:
    void SetUp() override {
        GlEnvironmentTest::SetUp();
        GTEST_FLAG_SET(death_test_style, "threadsafe");
    }
};

TEST_F(GlProcessDeathTest, EglProcessLoadsOnlyEgl) {
    EXPECT_EXIT(std::_Exit(backendAloneChild(GlBackend::Egl)), ::testing::ExitedWithCode(0), "");
}

TEST_F(GlProcessDeathTest, OSMesaProcessLoadsOnlyOSMesa) {
    EXPECT_EXIT(std::_Exit(backendAloneChild(GlBackend::OSMesa)), ::testing::ExitedWithCode(0), "");
}

// A driver that cannot start, in a fresh process (an initialised display stays initialised).
int brokenEglChild() {
    setenv("GALLIUM_DRIVER", "nosuch", 1);  // Mesa then cannot create a screen
    std::string report;
    int failures = GlContext::create(GlBackend::Egl, &report) != nullptr;
    const char* lines[] = {
        "\n  EGL: device platform, device 0 of 1 (software, EGL_MESA_device_software): "
        "eglInitialize failed: EGL_NOT_INITIALIZED\n",
        "\n  EGL: surfaceless platform: eglInitialize failed: EGL_NOT_INITIALIZED\n"};
    for (const char* line : lines) failures += report.find(line) == std::string::npos;
    failures += !endsWith(report, kGlNoBackendAdvice);
    if (failures) std::fprintf(stderr, "report:\n%s\n", report.c_str());
    std::fflush(stderr);
    return failures;
}

TEST_F(GlProcessDeathTest, BrokenEglDriverIsReported) {
    if (!softwareOnlyMachine()) GTEST_SKIP() << "a GPU device node exists";
    EXPECT_EXIT(std::_Exit(brokenEglChild()), ::testing::ExitedWithCode(0), "");
}

}  // namespace
}  // namespace pbrt
