#include "core/scene/parser.h"

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>
#include <glm/matrix.hpp>

#include "core/geometry/transform.h"
#include "core/runtime/error.h"
#include "core/scene/scene_builder.h"
#include "core/scene/scene_description.h"

namespace pbrt {
namespace {

namespace fs = std::filesystem;

// --- helpers ---------------------------------------------------------------------------------

// Collects warnings without printing them.
struct QuietDiagnostics : Diagnostics {
    QuietDiagnostics() { setQuiet(true); }
};

SceneDescription parse(const std::string& text, Diagnostics* diag = nullptr) {
    QuietDiagnostics local;
    return parseSceneString(text, "test.pbrt", diag ? *diag : local);
}

SceneError parseError(const std::string& text, const std::string& name = "bad.pbrt") {
    QuietDiagnostics diag;
    try {
        parseSceneString(text, name, diag);
    } catch (const SceneError& e) {
        return e;
    }
    ADD_FAILURE() << "no SceneError for:\n" << text;
    return SceneError(SourceLocation(), "none");
}

std::vector<std::string> splitLines(const std::string& s) {
    std::vector<std::string> out;
    size_t start = 0;
    for (;;) {
        size_t nl = s.find('\n', start);
        out.push_back(s.substr(start, nl == std::string::npos ? std::string::npos : nl - start));
        if (nl == std::string::npos) break;
        start = nl + 1;
    }
    return out;
}

// what() = "file:line:col: error: <message>\n    <source line>\n    <caret under col>".
void expectErrorAt(const SceneError& e, const std::string& file, int line, int column,
                   const std::string& sourceLine, const std::string& messagePart) {
    std::string what = e.what();
    std::string prefix =
        file + ":" + std::to_string(line) + ":" + std::to_string(column) + ": error: ";
    EXPECT_EQ(what.rfind(prefix, 0), 0u) << what;
    EXPECT_NE(e.message().find(messagePart), std::string::npos)
        << "message: " << e.message() << "\nexpected to contain: " << messagePart;
    std::vector<std::string> l = splitLines(what);
    ASSERT_EQ(l.size(), 3u) << what;
    EXPECT_EQ(l[1], "    " + sourceLine) << what;
    EXPECT_EQ(l[2], "    " + std::string(static_cast<size_t>(column - 1), ' ') + "^") << what;
}

void expectErrorAt(const std::string& text, int line, int column, const std::string& sourceLine,
                   const std::string& messagePart) {
    SceneError e = parseError(text);
    expectErrorAt(e, "bad.pbrt", line, column, sourceLine, messagePart);
}

void expectMatNear(const Mat4& a, const Mat4& b, double eps = 1e-9) {
    for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r)
            EXPECT_NEAR(a[c][r], b[c][r], eps) << "element [col " << c << "][row " << r << "]";
}

void expectVecNear(const Vec3& a, const Vec3& b, double eps = 1e-9) {
    EXPECT_NEAR(a.x, b.x, eps);
    EXPECT_NEAR(a.y, b.y, eps);
    EXPECT_NEAR(a.z, b.z, eps);
}

// A fresh directory under the system temp directory, removed at the end of the test.
class TempDir {
  public:
    TempDir() {
        static int counter = 0;
        path_ = fs::temp_directory_path() / ("pbrt_parser_test_" + std::to_string(::getpid()) +
                                             "_" + std::to_string(counter++));
        fs::remove_all(path_);
        fs::create_directories(path_);
    }
    ~TempDir() {
        std::error_code ec;
        fs::remove_all(path_, ec);
    }
    std::string write(const std::string& relative, const std::string& text) const {
        fs::path p = path_ / relative;
        fs::create_directories(p.parent_path());
        std::ofstream(p, std::ios::binary) << text;
        return p.string();
    }
    std::string path(const std::string& relative = "") const {
        return relative.empty() ? path_.string() : (path_ / relative).string();
    }

  private:
    fs::path path_;
};

// Paths are reported lexically normalized (PBRT_SHARED_SCENES_DIR contains "..").
std::string sharedScene(const std::string& relative) {
    return (fs::path(PBRT_SHARED_SCENES_DIR) / relative).lexically_normal().string();
}

size_t countShapes(const SceneDescription& s, const std::string& type) {
    size_t n = 0;
    for (const ShapeDesc& shape : s.shapes) n += shape.type == type;
    return n;
}

// A ParserTarget that only records the calls: the parser alone, without graphics state.
class RecordingTarget : public ParserTarget {
  public:
    std::vector<std::string> calls;

    static std::string num(double v) {
        char buf[32];
        std::snprintf(buf, sizeof buf, "%g", v);
        return buf;
    }
    static std::string vec(const Vec3& v) { return num(v.x) + "," + num(v.y) + "," + num(v.z); }
    static std::string params(const ParamSet& ps) {
        std::string out;
        for (const Param& p : ps.params()) out += " " + p.declaration();
        return out;
    }
    void add(std::string s, const SourceLocation& loc) {
        calls.push_back(std::to_string(loc.line) + ":" + std::to_string(loc.column) + " " + s);
    }

    void option(Param p, const SourceLocation& l) override { add("Option " + p.declaration(), l); }
    void colorSpace(const std::string& n, const SourceLocation& l) override {
        add("ColorSpace " + n, l);
    }
    void camera(const std::string& t, ParamSet p, const SourceLocation& l) override {
        add("Camera " + t + params(p), l);
    }
    void film(const std::string& t, ParamSet p, const SourceLocation& l) override {
        add("Film " + t + params(p), l);
    }
    void sampler(const std::string& t, ParamSet p, const SourceLocation& l) override {
        add("Sampler " + t + params(p), l);
    }
    void pixelFilter(const std::string& t, ParamSet p, const SourceLocation& l) override {
        add("PixelFilter " + t + params(p), l);
    }
    void accelerator(const std::string& t, ParamSet p, const SourceLocation& l) override {
        add("Accelerator " + t + params(p), l);
    }
    void renderer(const std::string& t, ParamSet p, const SourceLocation& l) override {
        add("Renderer " + t + params(p), l);
    }
    void surfaceIntegrator(const std::string& d, const std::string& t, ParamSet p,
                           const SourceLocation& l) override {
        add(d + " " + t + params(p), l);
    }
    void volumeIntegrator(const std::string& t, ParamSet p, const SourceLocation& l) override {
        add("VolumeIntegrator " + t + params(p), l);
    }
    void identity(const SourceLocation& l) override { add("Identity", l); }
    void translate(const Vec3& d, const SourceLocation& l) override {
        add("Translate " + vec(d), l);
    }
    void scale(const Vec3& v, const SourceLocation& l) override { add("Scale " + vec(v), l); }
    void rotate(double a, const Vec3& v, const SourceLocation& l) override {
        add("Rotate " + num(a) + " " + vec(v), l);
    }
    void lookAt(const Vec3& e, const Vec3& k, const Vec3& u, const SourceLocation& l) override {
        add("LookAt " + vec(e) + " " + vec(k) + " " + vec(u), l);
    }
    void concatTransform(const double m[16], const SourceLocation& l) override {
        add("ConcatTransform " + num(m[0]) + ".." + num(m[15]), l);
    }
    void transform(const double m[16], const SourceLocation& l) override {
        add("Transform " + num(m[0]) + ".." + num(m[15]), l);
    }
    void coordinateSystem(const StringArg& n, const SourceLocation& l) override {
        add("CoordinateSystem " + n.text + "@" + std::to_string(n.location.column), l);
    }
    void coordSysTransform(const StringArg& n, const SourceLocation& l) override {
        add("CoordSysTransform " + n.text, l);
    }
    void activeTransform(ActiveTransformMode m, const SourceLocation& l) override {
        add(std::string("ActiveTransform ") + (m == ActiveTransformMode::StartTime ? "StartTime"
                                               : m == ActiveTransformMode::EndTime ? "EndTime"
                                                                                   : "All"),
            l);
    }
    void transformTimes(double a, double b, const SourceLocation& l) override {
        add("TransformTimes " + num(a) + " " + num(b), l);
    }
    void reverseOrientation(const SourceLocation& l) override { add("ReverseOrientation", l); }
    void worldBegin(const SourceLocation& l) override { add("WorldBegin", l); }
    void worldEnd(const SourceLocation& l) override { add("WorldEnd", l); }
    void attributeBegin(const SourceLocation& l) override { add("AttributeBegin", l); }
    void attributeEnd(const SourceLocation& l) override { add("AttributeEnd", l); }
    void transformBegin(const SourceLocation& l) override { add("TransformBegin", l); }
    void transformEnd(const SourceLocation& l) override { add("TransformEnd", l); }
    void objectBegin(const StringArg& n, const SourceLocation& l) override {
        add("ObjectBegin " + n.text, l);
    }
    void objectEnd(const SourceLocation& l) override { add("ObjectEnd", l); }
    void objectInstance(const StringArg& n, const SourceLocation& l) override {
        add("ObjectInstance " + n.text, l);
    }
    void attribute(const StringArg& t, ParamSet p, const SourceLocation& l) override {
        add("Attribute " + t.text + params(p), l);
    }
    void shape(const std::string& t, ParamSet p, const SourceLocation& l,
               const std::string& dir) override {
        add("Shape " + t + params(p) + " in " + dir, l);
    }
    void material(const std::string& t, ParamSet p, const SourceLocation& l,
                  const std::string&) override {
        add("Material " + t + params(p), l);
    }
    void makeNamedMaterial(const StringArg& n, ParamSet p, const SourceLocation& l,
                           const std::string&) override {
        add("MakeNamedMaterial " + n.text + params(p), l);
    }
    void namedMaterial(const StringArg& n, const SourceLocation& l) override {
        add("NamedMaterial " + n.text, l);
    }
    void texture(const std::string& n, const std::string& v, const std::string& c, ParamSet p,
                 const SourceLocation& l, const std::string&) override {
        add("Texture " + n + " " + v + " " + c + params(p), l);
    }
    void lightSource(const std::string& t, ParamSet p, const SourceLocation& l,
                     const std::string&) override {
        add("LightSource " + t + params(p), l);
    }
    void areaLightSource(const std::string& t, ParamSet p, const SourceLocation& l,
                         const std::string&) override {
        add("AreaLightSource " + t + params(p), l);
    }
    void volume(const std::string& t, ParamSet p, const SourceLocation& l) override {
        add("Volume " + t + params(p), l);
    }
    void makeNamedMedium(const StringArg& n, ParamSet p, const SourceLocation& l) override {
        add("MakeNamedMedium " + n.text + params(p), l);
    }
    void mediumInterface(const std::string& i, const std::string& o,
                         const SourceLocation& l) override {
        add("MediumInterface " + i + "|" + o, l);
    }
    void endOfInput(const SourceLocation& l) override { add("end", l); }
};

TEST(ParserTest, EveryDirectiveReachesTheTarget) {
    QuietDiagnostics diag;
    RecordingTarget target;
    SceneParser parser(target, diag);
    parser.parseString(R"(Option "bool b" true
ColorSpace "srgb"
Film "image" "integer xresolution" 10
Sampler "halton"
PixelFilter "box"
Accelerator "bvh"
Renderer "still_renderer"
SurfaceIntegrator "directlighting"
Integrator "path"
VolumeIntegrator "emission"
TransformTimes 0 1
LookAt 0 0 0 0 0 1 0 1 0
Camera "perspective" "float fov" 30
Translate 1 2 3 Scale 4 5 6 Rotate 90 0 0 1
Transform [1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 2]
ConcatTransform 3 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1
Identity
CoordinateSystem "c"
CoordSysTransform "c"
ActiveTransform StartTime ActiveTransform EndTime ActiveTransform All
MakeNamedMedium "fog" "string type" "homogeneous"
WorldBegin
AttributeBegin
  ReverseOrientation
  Attribute "shape" "float radius" 2
  Material "matte"
  MakeNamedMaterial "m" "string type" "plastic"
  NamedMaterial "m"
  Texture "t" "float" "constant" "float value" 1
  LightSource "point"
  AreaLightSource "area"
  Volume "homogeneous"
  MediumInterface "fog"
  MediumInterface "a" "b"
AttributeEnd
TransformBegin
TransformEnd
ObjectBegin "o"
  Shape "sphere"
ObjectEnd
ObjectInstance "o"
WorldEnd
)",
                       "all.pbrt", "/some/dir");
    parser.finish();
    std::vector<std::string> expected = {
        "1:1 Option bool b",
        "2:1 ColorSpace srgb",
        "3:1 Film image integer xresolution",
        "4:1 Sampler halton",
        "5:1 PixelFilter box",
        "6:1 Accelerator bvh",
        "7:1 Renderer still_renderer",
        "8:1 SurfaceIntegrator directlighting",
        "9:1 Integrator path",
        "10:1 VolumeIntegrator emission",
        "11:1 TransformTimes 0 1",
        "12:1 LookAt 0,0,0 0,0,1 0,1,0",
        "13:1 Camera perspective float fov",
        "14:1 Translate 1,2,3",
        "14:17 Scale 4,5,6",
        "14:29 Rotate 90 0,0,1",
        "15:1 Transform 1..2",
        "16:1 ConcatTransform 3..1",
        "17:1 Identity",
        "18:1 CoordinateSystem c@18",
        "19:1 CoordSysTransform c",
        "20:1 ActiveTransform StartTime",
        "20:27 ActiveTransform EndTime",
        "20:51 ActiveTransform All",
        "21:1 MakeNamedMedium fog string type",
        "22:1 WorldBegin",
        "23:1 AttributeBegin",
        "24:3 ReverseOrientation",
        "25:3 Attribute shape float radius",
        "26:3 Material matte",
        "27:3 MakeNamedMaterial m string type",
        "28:3 NamedMaterial m",
        "29:3 Texture t float constant float value",
        "30:3 LightSource point",
        "31:3 AreaLightSource area",
        "32:3 Volume homogeneous",
        "33:3 MediumInterface fog|fog",
        "34:3 MediumInterface a|b",
        "35:1 AttributeEnd",
        "36:1 TransformBegin",
        "37:1 TransformEnd",
        "38:1 ObjectBegin o",
        "39:3 Shape sphere in /some/dir",
        "40:1 ObjectEnd",
        "41:1 ObjectInstance o",
        "42:1 WorldEnd",
        "43:1 end",
    };
    EXPECT_EQ(target.calls, expected);
    EXPECT_EQ(knownDirectives().size(), 46u);  // the 45 of the brief and v1's SearchPath
}

// --- options ---------------------------------------------------------------------------------

TEST(ParserTest, OptionDirectives) {
    SceneDescription s = parse(R"(
Film "image" "integer xresolution" [640] "integer yresolution" 480 "string filename" "out.exr"
Sampler "lowdiscrepancy" "integer pixelsamples" [16]
PixelFilter "gaussian" "float alpha" 2
Accelerator "bvh"
Renderer "sequence_renderer" "point positions" [0 0 0 1 1 1]
SurfaceIntegrator "directlighting" "integer maxdepth" [5]
VolumeIntegrator "single" "float stepsize" [.5]
Camera "perspective" "float fov" [45]
WorldBegin
WorldEnd
)");
    EXPECT_EQ(s.film.name, "image");
    EXPECT_EQ(s.film.directive, "Film");
    EXPECT_EQ(s.film.params.getInt("xresolution", 0), 640);
    EXPECT_EQ(s.film.params.getInt("yresolution", 0), 480);
    EXPECT_EQ(s.film.params.getString("filename", ""), "out.exr");
    EXPECT_EQ(s.film.location.line, 2);
    EXPECT_EQ(s.film.location.column, 1);
    EXPECT_EQ(s.sampler.name, "lowdiscrepancy");
    EXPECT_EQ(s.sampler.params.getInt("pixelsamples", 0), 16);
    EXPECT_EQ(s.pixelFilter.name, "gaussian");
    EXPECT_DOUBLE_EQ(s.pixelFilter.params.getFloat("alpha", 0), 2.0);
    EXPECT_EQ(s.accelerator.name, "bvh");
    EXPECT_TRUE(s.accelerator.params.empty());
    EXPECT_EQ(s.renderer.name, "sequence_renderer");
    EXPECT_EQ(s.renderer.params.getPoint3s("positions").size(), 2u);
    EXPECT_EQ(s.surfaceIntegrator.name, "directlighting");
    EXPECT_EQ(s.surfaceIntegrator.directive, "SurfaceIntegrator");
    EXPECT_EQ(s.surfaceIntegrator.params.getInt("maxdepth", 0), 5);
    EXPECT_EQ(s.volumeIntegrator.name, "single");
    EXPECT_DOUBLE_EQ(s.volumeIntegrator.params.getFloat("stepsize", 0), 0.5);
    EXPECT_EQ(s.camera.name, "perspective");
    EXPECT_EQ(s.camera.directive, "Camera");
    EXPECT_DOUBLE_EQ(s.camera.params.getFloat("fov", 0), 45);
    EXPECT_TRUE(s.worldBegin.valid());
    EXPECT_EQ(s.worldBegin.line, 10);
}

TEST(ParserTest, UnnamedPluginsAreNotGiven) {
    SceneDescription s = parse("WorldBegin\n");
    EXPECT_FALSE(s.camera.given());
    EXPECT_FALSE(s.film.given());
    EXPECT_FALSE(s.surfaceIntegrator.given());
    expectMatNear(s.camera.cameraToWorld, Mat4(1.0));
}

TEST(ParserTest, IntegratorGoesIntoSurfaceIntegrator) {
    SceneDescription s = parse("Integrator \"path\" \"integer maxdepth\" 3\nWorldBegin\n");
    EXPECT_EQ(s.surfaceIntegrator.name, "path");
    EXPECT_EQ(s.surfaceIntegrator.directive, "Integrator");
    EXPECT_EQ(s.surfaceIntegrator.params.getInt("maxdepth", 0), 3);
}

TEST(ParserTest, LaterOptionWins) {
    SceneDescription s =
        parse("Camera \"orthographic\"\nCamera \"perspective\" \"float fov\" 30\nWorldBegin\n");
    EXPECT_EQ(s.camera.name, "perspective");
    EXPECT_EQ(s.camera.location.line, 2);
}

TEST(ParserTest, OptionsAfterWorldBeginWarnButAreAccepted) {
    QuietDiagnostics diag;
    SceneDescription s = parse("WorldBegin\nFilm \"image\"\nSampler \"random\"\n", &diag);
    EXPECT_EQ(s.film.name, "image");
    EXPECT_EQ(s.sampler.name, "random");
    ASSERT_EQ(diag.warningCount(), 2u);
    EXPECT_NE(diag.warnings()[0].find("Film after WorldBegin"), std::string::npos);
    EXPECT_EQ(diag.formattedWarnings()[0].rfind("test.pbrt:2:1: warning: ", 0), 0u)
        << diag.formattedWarnings()[0];
}

TEST(ParserTest, ColorSpaceAndOption) {
    SceneDescription s = parse(R"(
ColorSpace "aces2065-1"
Option "bool disablepixeljitter" true
Option "integer seed" 7
Option "integer seed" 9
Option "string rendercoordsys" "world"
WorldBegin
)");
    EXPECT_EQ(s.colorSpace, "aces2065-1");
    ASSERT_EQ(s.options.size(), 3u);
    EXPECT_EQ(s.options[0].name, "disablepixeljitter");
    EXPECT_EQ(s.options[0].type, ParamType::Bool);
    ASSERT_EQ(s.options[0].bools.size(), 1u);
    EXPECT_TRUE(s.options[0].bools[0]);
    EXPECT_EQ(s.options[1].name, "seed");
    EXPECT_EQ(s.options[1].numbers, std::vector<double>{9});  // later wins
    EXPECT_EQ(s.options[2].strings, std::vector<std::string>{"world"});
    EXPECT_EQ(s.options[2].location.line, 6);
    EXPECT_EQ(s.options[2].location.column, 8);
}

TEST(ParserTest, TransformTimes) {
    SceneDescription s = parse("TransformTimes 0.25 0.75\nWorldBegin\n");
    EXPECT_DOUBLE_EQ(s.transformStartTime, 0.25);
    EXPECT_DOUBLE_EQ(s.transformEndTime, 0.75);
}

// --- transforms ------------------------------------------------------------------------------

TEST(ParserTest, TransformDirectivesPostMultiply) {
    SceneDescription s = parse(R"(WorldBegin
Translate 1 2 3
Scale 2 2 2
Shape "sphere"
Rotate 90 0 0 1
Shape "sphere"
)");
    ASSERT_EQ(s.shapes.size(), 2u);
    Mat4 ts = translateMatrix({1, 2, 3}) * scaleMatrix({2, 2, 2});
    expectMatNear(s.shapes[0].objectToWorld, ts);
    expectVecNear(transformPoint(s.shapes[0].objectToWorld, {1, 1, 1}), {3, 4, 5});
    // The rotation applies first (object space), then scale, then translate.
    expectVecNear(transformPoint(s.shapes[1].objectToWorld, {1, 0, 0}), {1, 4, 3});
    expectMatNear(s.shapes[1].objectToWorld, ts * rotateMatrix(90, {0, 0, 1}));
    expectMatNear(s.shapes[0].objectToWorldEnd, s.shapes[0].objectToWorld);
}

TEST(ParserTest, TransformReplacesConcatTransformMultiplies) {
    SceneDescription s = parse(R"(WorldBegin
Scale 5 5 5
Transform [1 0 0 0  0 1 0 0  0 0 1 0  10 20 30 1]
Shape "sphere"
ConcatTransform 2 0 0 0  0 2 0 0  0 0 2 0  1 1 1 1
Shape "sphere"
Identity
ConcatTransform [2 0 0 0  0 2 0 0  0 0 2 0  1 1 1 1]
Shape "sphere"
)");
    ASSERT_EQ(s.shapes.size(), 3u);
    // pbrt's 16 numbers are column by column: elements 12..14 are the translation.
    expectMatNear(s.shapes[0].objectToWorld, translateMatrix({10, 20, 30}));
    Mat4 c = translateMatrix({1, 1, 1}) * scaleMatrix({2, 2, 2});
    expectMatNear(s.shapes[1].objectToWorld, translateMatrix({10, 20, 30}) * c);
    expectMatNear(s.shapes[2].objectToWorld, c);
    expectVecNear(transformPoint(s.shapes[2].objectToWorld, {1, 0, 0}), {3, 1, 1});
}

TEST(ParserTest, LookAtAndCamera) {
    SceneDescription s = parse(R"(LookAt 1 2 -5  1 2 0  0 1 0
Camera "perspective"
WorldBegin
)");
    Mat4 worldToCamera;
    ASSERT_TRUE(lookAtMatrix({1, 2, -5}, {1, 2, 0}, {0, 1, 0}, &worldToCamera));
    expectMatNear(s.camera.cameraToWorld, glm::inverse(worldToCamera));
    // The camera sits at the eye and looks down +z towards the look-at point.
    expectVecNear(transformPoint(s.camera.cameraToWorld, {0, 0, 0}), {1, 2, -5});
    expectVecNear(transformVector(s.camera.cameraToWorld, {0, 0, 1}), {0, 0, 1});
    expectVecNear(transformVector(s.camera.cameraToWorld, {0, 1, 0}), {0, 1, 0});
    expectMatNear(s.camera.cameraToWorldEnd, s.camera.cameraToWorld);
}

TEST(ParserTest, WorldBeginResetsTransform) {
    SceneDescription s = parse(R"(Translate 1 2 3
Camera "perspective"
WorldBegin
Shape "sphere"
)");
    ASSERT_EQ(s.shapes.size(), 1u);
    expectMatNear(s.shapes[0].objectToWorld, Mat4(1.0));
    expectMatNear(s.camera.cameraToWorld, translateMatrix({-1, -2, -3}));
    EXPECT_EQ(s.worldBegin.line, 3);
}

TEST(ParserTest, CoordinateSystems) {
    SceneDescription s = parse(R"(WorldBegin
Translate 1 0 0
CoordinateSystem "mine"
Translate 0 5 0
Shape "sphere"
CoordSysTransform "mine"
Shape "sphere"
CoordSysTransform "world"
Shape "sphere"
)");
    ASSERT_EQ(s.shapes.size(), 3u);
    expectMatNear(s.shapes[0].objectToWorld, translateMatrix({1, 5, 0}));
    expectMatNear(s.shapes[1].objectToWorld, translateMatrix({1, 0, 0}));
    expectMatNear(s.shapes[2].objectToWorld, Mat4(1.0));
}

TEST(ParserTest, CoordSysTransformCameraPlacesThingsInCameraSpace) {
    SceneDescription s = parse(R"(LookAt 0 0 -10  0 0 0  0 1 0
Camera "perspective"
WorldBegin
AttributeBegin
CoordSysTransform "camera"
LightSource "point" "color I" [1 1 1]
Translate 0 0 2
Shape "sphere"
AttributeEnd
)");
    ASSERT_EQ(s.lights.size(), 1u);
    expectMatNear(s.lights[0].lightToWorld, s.camera.cameraToWorld);
    expectVecNear(transformPoint(s.lights[0].lightToWorld, {0, 0, 0}), {0, 0, -10});
    // Two units in front of the camera.
    expectVecNear(transformPoint(s.shapes[0].objectToWorld, {0, 0, 0}), {0, 0, -8});
}

TEST(ParserTest, UnknownCoordinateSystemWarns) {
    QuietDiagnostics diag;
    SceneDescription s =
        parse("WorldBegin\nTranslate 1 0 0\nCoordSysTransform \"nope\"\nShape \"sphere\"\n", &diag);
    ASSERT_EQ(diag.warningCount(), 1u);
    EXPECT_NE(diag.warnings()[0].find("unknown coordinate system 'nope'"), std::string::npos);
    EXPECT_EQ(diag.formattedWarnings()[0].rfind("test.pbrt:3:19: warning:", 0), 0u);
    expectMatNear(s.shapes[0].objectToWorld, translateMatrix({1, 0, 0}));
}

TEST(ParserTest, ActiveTransform) {
    SceneDescription s = parse(R"(WorldBegin
AttributeBegin
Translate 1 0 0
ActiveTransform EndTime
Translate 0 2 0
ActiveTransform StartTime
Scale 3 3 3
ActiveTransform All
Translate 0 0 4
Shape "sphere"
ActiveTransform EndTime
AttributeEnd
Translate 0 0 1
Shape "sphere"
)");
    ASSERT_EQ(s.shapes.size(), 2u);
    expectMatNear(s.shapes[0].objectToWorld,
                  translateMatrix({1, 0, 0}) * scaleMatrix({3, 3, 3}) * translateMatrix({0, 0, 4}));
    expectMatNear(
        s.shapes[0].objectToWorldEnd,
        translateMatrix({1, 0, 0}) * translateMatrix({0, 2, 0}) * translateMatrix({0, 0, 4}));
    // AttributeEnd restored both the transforms and the selection (All).
    expectMatNear(s.shapes[1].objectToWorld, translateMatrix({0, 0, 1}));
    expectMatNear(s.shapes[1].objectToWorldEnd, translateMatrix({0, 0, 1}));
}

TEST(ParserTest, ActiveTransformAffectsCamera) {
    SceneDescription s = parse(R"(ActiveTransform EndTime
Translate 0 0 1
ActiveTransform All
Camera "perspective"
WorldBegin
)");
    expectMatNear(s.camera.cameraToWorld, Mat4(1.0));
    expectMatNear(s.camera.cameraToWorldEnd, translateMatrix({0, 0, -1}));
}

TEST(ParserTest, ReverseOrientation) {
    SceneDescription s = parse(R"(WorldBegin
Shape "sphere"
AttributeBegin
ReverseOrientation
Shape "sphere"
ReverseOrientation
Shape "sphere"
ReverseOrientation
AttributeEnd
Shape "sphere"
)");
    ASSERT_EQ(s.shapes.size(), 4u);
    EXPECT_FALSE(s.shapes[0].reverseOrientation);
    EXPECT_TRUE(s.shapes[1].reverseOrientation);
    EXPECT_FALSE(s.shapes[2].reverseOrientation);
    EXPECT_FALSE(s.shapes[3].reverseOrientation);
}

// --- blocks ----------------------------------------------------------------------------------

TEST(ParserTest, AttributeBlocksRestoreState) {
    SceneDescription s = parse(R"(WorldBegin
Material "matte"
AttributeBegin
  Translate 1 0 0
  Material "plastic"
  AreaLightSource "area" "color L" [1 1 1]
  MediumInterface "fog"
  Shape "sphere"
AttributeEnd
Shape "sphere"
)");
    ASSERT_EQ(s.shapes.size(), 2u);
    ASSERT_EQ(s.materials.size(), 2u);
    EXPECT_EQ(s.shapes[0].material, 1);
    EXPECT_EQ(s.shapes[0].areaLight, 0);
    EXPECT_EQ(s.shapes[0].insideMedium, "fog");
    EXPECT_EQ(s.shapes[0].outsideMedium, "fog");
    expectMatNear(s.shapes[0].objectToWorld, translateMatrix({1, 0, 0}));
    EXPECT_EQ(s.shapes[1].material, 0);
    EXPECT_EQ(s.shapes[1].areaLight, -1);
    EXPECT_EQ(s.shapes[1].insideMedium, "");
    expectMatNear(s.shapes[1].objectToWorld, Mat4(1.0));
}

TEST(ParserTest, TransformBlocksRestoreOnlyTransforms) {
    SceneDescription s = parse(R"(WorldBegin
TransformBegin
  Translate 1 0 0
  Material "plastic"
  ReverseOrientation
  Shape "sphere"
TransformEnd
Shape "sphere"
)");
    ASSERT_EQ(s.shapes.size(), 2u);
    expectMatNear(s.shapes[0].objectToWorld, translateMatrix({1, 0, 0}));
    expectMatNear(s.shapes[1].objectToWorld, Mat4(1.0));
    EXPECT_EQ(s.shapes[1].material, 0);  // the material survives TransformEnd
    EXPECT_TRUE(s.shapes[1].reverseOrientation);
}

TEST(ParserTest, ShapesBeforeAnyMaterialUseTheDefault) {
    SceneDescription s = parse("WorldBegin\nShape \"sphere\"\n");
    EXPECT_EQ(s.shapes[0].material, -1);
    EXPECT_EQ(s.shapes[0].areaLight, -1);
    EXPECT_EQ(s.shapes[0].location.line, 2);
    EXPECT_EQ(s.shapes[0].location.column, 1);
    EXPECT_EQ(s.shapes[0].baseDirectory, ".");
}

TEST(ParserTest, OpenBlocksAtEndWarn) {
    QuietDiagnostics diag;
    SceneDescription s =
        parse("WorldBegin\nAttributeBegin\nTransformBegin\nShape \"sphere\"\n", &diag);
    EXPECT_EQ(s.shapes.size(), 1u);
    ASSERT_EQ(diag.warningCount(), 2u);
    EXPECT_NE(diag.warnings()[0].find("TransformBegin without a matching TransformEnd"),
              std::string::npos);
    EXPECT_NE(diag.warnings()[1].find("AttributeBegin without a matching AttributeEnd"),
              std::string::npos);
    EXPECT_EQ(diag.formattedWarnings()[1].rfind("test.pbrt:2:1: warning:", 0), 0u);
}

TEST(ParserTest, OpenBlocksAtWorldEndWarnOnce) {
    QuietDiagnostics diag;
    parse("WorldBegin\nAttributeBegin\nWorldEnd\n", &diag);
    EXPECT_EQ(diag.warningCount(), 1u);
}

TEST(ParserTest, WorldEndIsOptional) {
    QuietDiagnostics diag;
    SceneDescription s = parse("WorldBegin\nShape \"sphere\"\n", &diag);
    EXPECT_EQ(s.shapes.size(), 1u);
    EXPECT_EQ(diag.warningCount(), 0u);
}

TEST(ParserTest, ObjectInstancing) {
    SceneDescription s = parse(R"(WorldBegin
Translate 10 0 0
ObjectBegin "thing"
  Translate 0 1 0
  Material "plastic"
  Shape "sphere" "float radius" 2
  Shape "disk"
ObjectEnd
Shape "cone"
ObjectInstance "thing"
Translate 0 0 5
ObjectInstance "thing"
)");
    ASSERT_EQ(s.shapes.size(), 1u);  // instanced shapes are not world shapes
    EXPECT_EQ(s.shapes[0].type, "cone");
    expectMatNear(s.shapes[0].objectToWorld, translateMatrix({10, 0, 0}));
    EXPECT_EQ(s.shapes[0].material, -1);  // ObjectEnd restored the attributes
    ASSERT_EQ(s.objects.count("thing"), 1u);
    const auto& thing = s.objects.at("thing");
    ASSERT_EQ(thing.size(), 2u);
    EXPECT_EQ(thing[0].type, "sphere");
    EXPECT_DOUBLE_EQ(thing[0].params.getFloat("radius", 0), 2);
    EXPECT_EQ(thing[0].material, 0);
    // As pbrt: the CTM at the Shape.
    expectMatNear(thing[0].objectToWorld, translateMatrix({10, 1, 0}));
    ASSERT_EQ(s.instances.size(), 2u);
    EXPECT_EQ(s.instances[0].objectName, "thing");
    expectMatNear(s.instances[0].instanceToWorld, translateMatrix({10, 0, 0}));
    expectMatNear(s.instances[1].instanceToWorld, translateMatrix({10, 0, 5}));
    EXPECT_EQ(s.instances[1].location.line, 12);
}

TEST(ParserTest, EmptyObjectCanBeInstanced) {
    SceneDescription s = parse("WorldBegin\nObjectBegin \"e\"\nObjectEnd\nObjectInstance \"e\"\n");
    EXPECT_EQ(s.objects.count("e"), 1u);
    EXPECT_TRUE(s.objects.at("e").empty());
    EXPECT_EQ(s.instances.size(), 1u);
}

// --- materials, textures, lights, media --------------------------------------------------------

TEST(ParserTest, MaterialsAndNamedMaterials) {
    SceneDescription s = parse(R"(WorldBegin
Material "matte" "color Kd" [.5 .5 .5]
Shape "sphere"
MakeNamedMaterial "shiny" "string type" "plastic" "float roughness" .1
Shape "sphere"
NamedMaterial "shiny"
Shape "sphere"
Material "mirror"
Shape "sphere"
)");
    ASSERT_EQ(s.materials.size(), 3u);
    EXPECT_EQ(s.materials[0].type, "matte");
    EXPECT_EQ(s.materials[0].name, "");
    EXPECT_EQ(s.materials[0].params.getRGB("Kd", {}), glm::dvec3(.5, .5, .5));
    EXPECT_EQ(s.materials[1].type, "plastic");
    EXPECT_EQ(s.materials[1].name, "shiny");
    EXPECT_FALSE(s.materials[1].params.has("type"));  // the type is not a parameter
    EXPECT_DOUBLE_EQ(s.materials[1].params.getFloat("roughness", 0), .1);
    EXPECT_EQ(s.materials[1].location.line, 4);
    EXPECT_EQ(s.namedMaterials.at("shiny"), 1);
    ASSERT_EQ(s.shapes.size(), 4u);
    EXPECT_EQ(s.shapes[0].material, 0);
    EXPECT_EQ(s.shapes[1].material, 0);  // MakeNamedMaterial does not switch material
    EXPECT_EQ(s.shapes[2].material, 1);
    EXPECT_EQ(s.shapes[3].material, 2);
}

TEST(ParserTest, RedefinedNamedMaterialWarnsLaterWins) {
    QuietDiagnostics diag;
    SceneDescription s = parse(R"(WorldBegin
MakeNamedMaterial "a" "string type" "matte"
MakeNamedMaterial "a" "string type" "plastic"
NamedMaterial "a"
Shape "sphere"
)",
                               &diag);
    EXPECT_EQ(diag.warningCount(), 1u);
    EXPECT_EQ(s.namedMaterials.at("a"), 1);
    EXPECT_EQ(s.shapes[0].material, 1);
}

TEST(ParserTest, Textures) {
    SceneDescription s = parse(R"(WorldBegin
Scale 2 2 2
Texture "checks" "spectrum" "checkerboard" "float uscale" [4] "rgb tex1" [1 0 0]
Texture "bump" "float" "imagemap" "string filename" "bump.exr"
Material "matte" "texture Kd" "checks"
)");
    ASSERT_EQ(s.textures.size(), 2u);
    EXPECT_EQ(s.textures[0].name, "checks");
    EXPECT_EQ(s.textures[0].valueType, "spectrum");
    EXPECT_EQ(s.textures[0].className, "checkerboard");
    EXPECT_DOUBLE_EQ(s.textures[0].params.getFloat("uscale", 0), 4);
    expectMatNear(s.textures[0].objectToWorld, scaleMatrix({2, 2, 2}));
    EXPECT_EQ(s.textures[0].baseDirectory, ".");
    EXPECT_EQ(s.textures[1].valueType, "float");
    EXPECT_EQ(s.textures[1].params.getString("filename", ""), "bump.exr");
    const Param* kd = s.materials[0].params.find("Kd");
    ASSERT_NE(kd, nullptr);
    EXPECT_EQ(kd->type, ParamType::Texture);
    EXPECT_EQ(kd->strings, std::vector<std::string>{"checks"});
}

TEST(ParserTest, LightsAndAreaLights) {
    SceneDescription s = parse(R"(WorldBegin
LightSource "distant" "point from" [0 0 0] "point to" [0 0 1]
AttributeBegin
  Translate 0 3 0
  LightSource "point" "color I" [5 5 5]
  AreaLightSource "area" "color L" [2 2 2] "integer nsamples" 4
  Shape "disk"
  Shape "sphere"
AttributeEnd
Shape "sphere"
AttributeBegin
  AreaLightSource "diffuse" "blackbody L" [6500]
  Shape "disk"
AttributeEnd
)");
    ASSERT_EQ(s.lights.size(), 2u);
    EXPECT_EQ(s.lights[0].type, "distant");
    expectMatNear(s.lights[0].lightToWorld, Mat4(1.0));
    EXPECT_EQ(s.lights[1].type, "point");
    expectMatNear(s.lights[1].lightToWorld, translateMatrix({0, 3, 0}));
    EXPECT_EQ(s.lights[1].baseDirectory, ".");
    ASSERT_EQ(s.areaLights.size(), 2u);
    EXPECT_EQ(s.areaLights[0].type, "area");
    EXPECT_EQ(s.areaLights[0].params.getInt("nsamples", 0), 4);
    expectMatNear(s.areaLights[0].lightToWorld, translateMatrix({0, 3, 0}));
    ASSERT_EQ(s.shapes.size(), 4u);
    EXPECT_EQ(s.shapes[0].areaLight, 0);
    EXPECT_EQ(s.shapes[1].areaLight, 0);
    EXPECT_EQ(s.shapes[2].areaLight, -1);  // outside the block
    EXPECT_EQ(s.shapes[3].areaLight, 1);
    EXPECT_EQ(s.areaLights[1].params.find("L")->type, ParamType::Blackbody);
}

TEST(ParserTest, Media) {
    SceneDescription s = parse(R"(
MakeNamedMedium "fog" "string type" "homogeneous" "rgb sigma_a" [.1 .1 .1]
WorldBegin
Translate 1 0 0
Volume "exponential" "float a" [2]
AttributeBegin
MediumInterface "fog" ""
Shape "sphere"
AttributeEnd
MediumInterface "inner" "outer"
Shape "sphere"
)");
    ASSERT_EQ(s.media.size(), 2u);
    EXPECT_EQ(s.media[0].name, "fog");
    EXPECT_EQ(s.media[0].type, "homogeneous");
    EXPECT_FALSE(s.media[0].params.has("type"));
    EXPECT_EQ(s.media[0].params.getRGB("sigma_a", {}), glm::dvec3(.1, .1, .1));
    expectMatNear(s.media[0].mediumToWorld, Mat4(1.0));
    EXPECT_EQ(s.media[1].name, "");
    EXPECT_EQ(s.media[1].type, "exponential");
    expectMatNear(s.media[1].mediumToWorld, translateMatrix({1, 0, 0}));
    ASSERT_EQ(s.shapes.size(), 2u);
    EXPECT_EQ(s.shapes[0].insideMedium, "fog");
    EXPECT_EQ(s.shapes[0].outsideMedium, "");
    EXPECT_EQ(s.shapes[1].insideMedium, "inner");
    EXPECT_EQ(s.shapes[1].outsideMedium, "outer");
}

TEST(ParserTest, AttributeDefaults) {
    SceneDescription s = parse(R"(WorldBegin
AttributeBegin
  Attribute "shape" "float radius" 0.5 "integer nlevels" 2
  Attribute "light" "float scale" 3
  Attribute "material" "float roughness" 0.2
  Attribute "medium" "float g" 0.7
  Attribute "texture" "float uscale" 8
  Shape "sphere"
  Shape "sphere" "float radius" 4
  LightSource "point"
  AreaLightSource "area"
  Material "plastic"
  MakeNamedMaterial "m" "string type" "matte" "float roughness" 0.9
  MakeNamedMedium "fog" "string type" "homogeneous"
  Texture "t" "float" "checkerboard"
  Attribute "shape" "float radius" 0.25
  Shape "sphere"
AttributeEnd
Shape "sphere"
LightSource "point"
)");
    ASSERT_EQ(s.shapes.size(), 4u);
    EXPECT_DOUBLE_EQ(s.shapes[0].params.getFloat("radius", 1), 0.5);
    EXPECT_EQ(s.shapes[0].params.getInt("nlevels", 0), 2);
    EXPECT_DOUBLE_EQ(s.shapes[1].params.getFloat("radius", 1), 4);     // explicit wins
    EXPECT_DOUBLE_EQ(s.shapes[2].params.getFloat("radius", 1), 0.25);  // later Attribute wins
    EXPECT_EQ(s.shapes[2].params.getInt("nlevels", 0), 2);             // and accumulates
    EXPECT_FALSE(s.shapes[3].params.has("radius"));                    // popped at AttributeEnd
    EXPECT_DOUBLE_EQ(s.lights[0].params.getFloat("scale", 1), 3);
    EXPECT_DOUBLE_EQ(s.areaLights[0].params.getFloat("scale", 1), 3);
    EXPECT_FALSE(s.lights[1].params.has("scale"));
    EXPECT_DOUBLE_EQ(s.materials[0].params.getFloat("roughness", 0), 0.2);
    EXPECT_DOUBLE_EQ(s.materials[1].params.getFloat("roughness", 0), 0.9);
    EXPECT_DOUBLE_EQ(s.media[0].params.getFloat("g", 0), 0.7);
    EXPECT_DOUBLE_EQ(s.textures[0].params.getFloat("uscale", 0), 8);
    // A default keeps the location where the Attribute wrote it.
    EXPECT_EQ(s.shapes[0].params.find("radius")->location.line, 3);
}

// --- parameters ------------------------------------------------------------------------------

TEST(ParserTest, EveryParameterType) {
    SceneDescription s = parse(R"(WorldBegin
Shape "test"
  "integer i" [1 -2 3] "float f" 1.5 "bool b1" "true" "bool b2" false "bool b3" [ true "false" ]
  "string s" ["a" "b"] "texture t" "tex"
  "point p" [1 2 3] "point2 p2" [1 2 3 4] "point3 p3" [1 2 3]
  "vector v" [0 0 1] "vector2 v2" [1 0] "vector3 v3" [0 1 0]
  "normal n" [0 0 1] "normal3 n3" [1 0 0]
  "color c" [.1 .2 .3] "rgb r" [1 1 1] "xyz x" [.3 .3 .3]
  "blackbody bb" [6500 1] "spectrum sp" [300 .3 800 .6] "spectrum named" "metal-Cu-eta"
  "float empty" []
)");
    ASSERT_EQ(s.shapes.size(), 1u);
    const ParamSet& p = s.shapes[0].params;
    EXPECT_EQ(p.size(), 22u);
    EXPECT_EQ(p.getInts("i"), (std::vector<int>{1, -2, 3}));
    EXPECT_DOUBLE_EQ(p.getFloat("f", 0), 1.5);
    EXPECT_TRUE(p.getBool("b1", false));
    EXPECT_FALSE(p.getBool("b2", true));
    EXPECT_EQ(p.find("b3")->bools, (std::vector<bool>{true, false}));
    EXPECT_EQ(p.getStrings("s"), (std::vector<std::string>{"a", "b"}));
    EXPECT_EQ(p.find("t")->type, ParamType::Texture);
    EXPECT_EQ(p.getString("t", ""), "tex");
    EXPECT_EQ(p.find("p")->type, ParamType::Point3);
    EXPECT_EQ(p.find("p")->typeName, "point");  // as written
    EXPECT_EQ(p.getPoint3("p", {}), glm::dvec3(1, 2, 3));
    EXPECT_EQ(p.getPoint2s("p2").size(), 2u);
    EXPECT_EQ(p.find("p3")->type, ParamType::Point3);
    EXPECT_EQ(p.getVector3s("v")[0], glm::dvec3(0, 0, 1));
    EXPECT_EQ(p.find("v2")->type, ParamType::Vector2);
    EXPECT_EQ(p.find("v3")->type, ParamType::Vector3);
    EXPECT_EQ(p.getNormal3s("n")[0], glm::dvec3(0, 0, 1));
    EXPECT_EQ(p.find("n3")->type, ParamType::Normal3);
    EXPECT_EQ(p.find("c")->type, ParamType::RGB);
    EXPECT_EQ(p.find("c")->typeName, "color");
    EXPECT_EQ(p.getRGB("c", {}), glm::dvec3(.1, .2, .3));
    EXPECT_EQ(p.getRGB("r", {}), glm::dvec3(1, 1, 1));
    EXPECT_EQ(p.find("x")->type, ParamType::XYZ);
    EXPECT_EQ(p.find("bb")->type, ParamType::Blackbody);
    EXPECT_EQ(p.find("bb")->numbers, (std::vector<double>{6500, 1}));
    EXPECT_EQ(p.find("sp")->type, ParamType::Spectrum);
    EXPECT_EQ(p.find("sp")->numbers.size(), 4u);
    EXPECT_EQ(p.find("named")->strings, std::vector<std::string>{"metal-Cu-eta"});
    EXPECT_TRUE(p.find("named")->numbers.empty());
    EXPECT_EQ(p.find("empty")->valueCount(), 0u);
    // Each parameter remembers where its "type name" was written.
    EXPECT_EQ(p.find("f")->location.line, 3);
    EXPECT_EQ(p.find("f")->location.column, 24);
}

TEST(ParserTest, DeclarationWhitespaceIsFlexible) {
    SceneDescription s = parse("WorldBegin\nShape \"sphere\" \"  float\tradius  \" 2\n");
    EXPECT_DOUBLE_EQ(s.shapes[0].params.getFloat("radius", 0), 2);
}

TEST(ParserTest, IntegralFloatsAreIntegers) {
    SceneDescription s = parse("WorldBegin\nShape \"x\" \"integer n\" [2.0 1e2 -0]\n");
    EXPECT_EQ(s.shapes[0].params.getInts("n"), (std::vector<int>{2, 100, 0}));
}

TEST(ParserTest, LaterParameterWins) {
    SceneDescription s =
        parse("WorldBegin\nShape \"sphere\" \"float radius\" 1 \"float radius\" 3\n");
    EXPECT_EQ(s.shapes[0].params.size(), 1u);
    EXPECT_DOUBLE_EQ(s.shapes[0].params.getFloat("radius", 0), 3);
}

TEST(ParserTest, StringEscapesInParameters) {
    SceneDescription s = parse(R"(WorldBegin
Shape "plymesh" "string filename" "dir with \"quotes\"\\and\tabs.ply"
)");
    EXPECT_EQ(s.shapes[0].params.getString("filename", ""), "dir with \"quotes\"\\and\tabs.ply");
}

// --- Include ---------------------------------------------------------------------------------

TEST(ParserTest, IncludeResolvesAgainstTheIncludingFile) {
    TempDir dir;
    std::string main = dir.write("main.pbrt", R"(WorldBegin
Translate 1 0 0
Include "sub/a.pbrt"
Shape "sphere"
Import "sub/c.pbrt"
)");
    dir.write("sub/a.pbrt", "Material \"plastic\"\nInclude \"deeper/b.pbrt\"\n");
    dir.write("sub/deeper/b.pbrt", "Shape \"plymesh\" \"string filename\" \"mesh.ply\"\n");
    dir.write("sub/c.pbrt", "Shape \"disk\"\n");
    QuietDiagnostics diag;
    SceneDescription s = parseSceneFile(main, diag);
    ASSERT_EQ(s.shapes.size(), 3u);
    EXPECT_EQ(s.shapes[0].type, "plymesh");
    EXPECT_EQ(s.shapes[0].baseDirectory, dir.path("sub/deeper"));
    EXPECT_EQ(s.shapes[0].location.path(), dir.path("sub/deeper/b.pbrt"));
    EXPECT_EQ(s.shapes[0].location.line, 1);
    EXPECT_EQ(s.shapes[0].material, 0);
    expectMatNear(s.shapes[0].objectToWorld, translateMatrix({1, 0, 0}));
    EXPECT_EQ(s.shapes[1].type, "sphere");
    EXPECT_EQ(s.shapes[1].baseDirectory, dir.path());
    EXPECT_EQ(s.shapes[1].location.line, 4);
    EXPECT_EQ(s.shapes[2].type, "disk");
    EXPECT_EQ(s.shapes[2].baseDirectory, dir.path("sub"));
    ASSERT_EQ(s.filesRead.size(), 4u);
    EXPECT_EQ(s.filesRead[0], main);
    EXPECT_EQ(s.filesRead[1], dir.path("sub/a.pbrt"));
    EXPECT_EQ(s.filesRead[2], dir.path("sub/deeper/b.pbrt"));
    EXPECT_EQ(s.filesRead[3], dir.path("sub/c.pbrt"));
}

TEST(ParserTest, IncludeTwiceIsNotACycle) {
    TempDir dir;
    std::string main = dir.write(
        "main.pbrt", "WorldBegin\nInclude \"g.pbrt\"\nTranslate 1 0 0\nInclude \"g.pbrt\"\n");
    dir.write("g.pbrt", "Shape \"sphere\"\n");
    QuietDiagnostics diag;
    SceneDescription s = parseSceneFile(main, diag);
    ASSERT_EQ(s.shapes.size(), 2u);
    expectMatNear(s.shapes[1].objectToWorld, translateMatrix({1, 0, 0}));
    EXPECT_EQ(s.filesRead.size(), 2u);  // each file once
}

TEST(ParserTest, IncludeAbsolutePath) {
    TempDir dir;
    std::string inc = dir.write("abs.pbrt", "Shape \"sphere\"\n");
    SceneDescription s = parse("WorldBegin\nInclude \"" + inc + "\"\n");
    ASSERT_EQ(s.shapes.size(), 1u);
    EXPECT_EQ(s.shapes[0].baseDirectory, dir.path());
    EXPECT_EQ(s.filesRead, std::vector<std::string>{inc});
}

TEST(ParserTest, ParseStringIncludesResolveAgainstBaseDirectory) {
    TempDir dir;
    dir.write("geom/g.pbrt", "Shape \"sphere\"\n");
    QuietDiagnostics diag;
    SceneDescription s = parseSceneString("WorldBegin\nInclude \"geom/g.pbrt\"\nShape \"disk\"\n",
                                          "inline", diag, dir.path());
    ASSERT_EQ(s.shapes.size(), 2u);
    EXPECT_EQ(s.shapes[0].baseDirectory, dir.path("geom"));
    EXPECT_EQ(s.shapes[1].baseDirectory, dir.path());
    EXPECT_EQ(s.shapes[1].location.path(), "inline");
}

TEST(ParserTest, SeveralFilesFormOneScene) {
    TempDir dir;
    std::string a =
        dir.write("a.pbrt", "Film \"image\"\nTranslate 1 0 0\nCamera \"perspective\"\n");
    std::string b = dir.write("b/b.pbrt", "WorldBegin\nShape \"sphere\"\n");
    QuietDiagnostics diag;
    SceneDescription s = parseSceneFiles({a, b}, diag);
    EXPECT_EQ(s.film.name, "image");
    EXPECT_EQ(s.camera.name, "perspective");
    expectMatNear(s.camera.cameraToWorld, translateMatrix({-1, 0, 0}));
    ASSERT_EQ(s.shapes.size(), 1u);
    EXPECT_EQ(s.shapes[0].baseDirectory, dir.path("b"));
    EXPECT_EQ(s.filesRead, (std::vector<std::string>{a, b}));
}

TEST(ParserTest, MissingInclude) {
    TempDir dir;
    std::string main = dir.write("main.pbrt", "WorldBegin\n  Include \"nothere.pbrt\"\n");
    QuietDiagnostics diag;
    try {
        parseSceneFile(main, diag);
        FAIL() << "no error";
    } catch (const SceneError& e) {
        expectErrorAt(e, main, 2, 3, "  Include \"nothere.pbrt\"",
                      "cannot open '" + dir.path("nothere.pbrt") + "': No such file");
        EXPECT_NE(e.message().find(dir.path("nothere.pbrt")), std::string::npos) << e.message();
    }
}

TEST(ParserTest, MissingTopLevelFile) {
    QuietDiagnostics diag;
    try {
        parseSceneFile("/nonexistent/scene.pbrt", diag);
        FAIL() << "no error";
    } catch (const SceneError& e) {
        EXPECT_NE(std::string(e.what()).find("cannot open scene file '/nonexistent/scene.pbrt'"),
                  std::string::npos);
    }
}

TEST(ParserTest, IncludeCycle) {
    TempDir dir;
    std::string a = dir.write("a.pbrt", "WorldBegin\nInclude \"b.pbrt\"\n");
    std::string b = dir.write("b.pbrt", "Shape \"sphere\"\nInclude \"sub/../a.pbrt\"\n");
    QuietDiagnostics diag;
    try {
        parseSceneFile(a, diag);
        FAIL() << "no error";
    } catch (const SceneError& e) {
        expectErrorAt(e, b, 2, 1, "Include \"sub/../a.pbrt\"", "Include cycle: ");
        EXPECT_NE(e.message().find(a + " -> " + b + " -> " + a), std::string::npos) << e.message();
    }
    // A file including itself.
    std::string self = dir.write("self.pbrt", "Include \"self.pbrt\"\n");
    EXPECT_THROW(parseSceneFile(self, diag), SceneError);
}

void writeIncludeChain(const TempDir& dir, int includes) {
    for (int i = 0; i < includes; ++i)
        dir.write("f" + std::to_string(i) + ".pbrt",
                  "Include \"f" + std::to_string(i + 1) + ".pbrt\"\n");
    dir.write("f" + std::to_string(includes) + ".pbrt", "Shape \"sphere\"\n");
}

TEST(ParserTest, IncludeDepthLimit) {
    QuietDiagnostics diag;
    {
        TempDir dir;
        writeIncludeChain(dir, SceneParser::kMaxIncludeDepth);
        SceneDescription s = parseSceneFile(dir.path("f0.pbrt"), diag);
        EXPECT_EQ(s.shapes.size(), 1u);
        EXPECT_EQ(s.filesRead.size(), size_t(SceneParser::kMaxIncludeDepth) + 1);
    }
    {
        TempDir dir;
        writeIncludeChain(dir, SceneParser::kMaxIncludeDepth + 1);
        try {
            parseSceneFile(dir.path("f0.pbrt"), diag);
            FAIL() << "no error";
        } catch (const SceneError& e) {
            expectErrorAt(e, dir.path("f64.pbrt"), 1, 1, "Include \"f65.pbrt\"",
                          "nested deeper than 64");
        }
    }
}

TEST(ParserTest, ErrorsInIncludedFilesNameThatFile) {
    TempDir dir;
    std::string main = dir.write("main.pbrt", "WorldBegin\nInclude \"inc.pbrt\"\n");
    std::string inc = dir.write("inc.pbrt", "Shape \"sphere\"\n Shape \"sphere\" \"flot r\" 1\n");
    QuietDiagnostics diag;
    try {
        parseSceneFile(main, diag);
        FAIL() << "no error";
    } catch (const SceneError& e) {
        expectErrorAt(e, inc, 2, 17, " Shape \"sphere\" \"flot r\" 1", "unknown parameter type");
    }
}

TEST(ParserTest, SearchPathIsIgnoredWithAWarning) {
    QuietDiagnostics diag;
    parse("SearchPath \"/usr/lib/pbrt\"\nWorldBegin\n", &diag);
    EXPECT_EQ(diag.warningCount(), 1u);
}

// --- errors ----------------------------------------------------------------------------------

TEST(ParserErrorTest, UnknownDirective) {
    expectErrorAt("WorldBegin\n  Shpae \"sphere\"\n", 2, 3, "  Shpae \"sphere\"",
                  "unknown directive 'Shpae'; did you mean 'Shape'?");
    expectErrorAt("WorldBgin\n", 1, 1, "WorldBgin", "did you mean 'WorldBegin'?");
    SceneError e = parseError("Frobnicate 1\n");
    EXPECT_EQ(e.message(), "unknown directive 'Frobnicate'");
}

TEST(ParserErrorTest, NotADirective) {
    expectErrorAt("WorldBegin\n12 Shape\n", 2, 1, "12 Shape",
                  "expected a directive, found number 12");
    expectErrorAt("Shape \"sphere\" ]\n", 1, 16, "Shape \"sphere\" ]", "expected a directive");
    // A stray string after a directive that takes no parameters.
    expectErrorAt("WorldBegin\nObjectBegin \"a\" \"b\"\n", 2, 17, "ObjectBegin \"a\" \"b\"",
                  "expected a directive, found string \"b\"");
}

TEST(ParserErrorTest, LexicalErrorsReachTheCaller) {
    expectErrorAt("WorldBegin\nShape \"sphere\" \"float radius\" 1.2.3\n", 2, 31,
                  "Shape \"sphere\" \"float radius\" 1.2.3", "bad number '1.2.3'");
    expectErrorAt("WorldBegin\nShape \"sphere\" \"float radius\" [ 0x12 ]\n", 2, 33,
                  "Shape \"sphere\" \"float radius\" [ 0x12 ]", "bad number '0x12'");
    expectErrorAt("Film \"image\"\n  \"string filename\" \"out.exr\n", 2, 21,
                  "  \"string filename\" \"out.exr", "unterminated string");
    // 1e999 is a number (+inf): only where a transform results is it an error.
    SceneDescription s = parse("WorldBegin\nShape \"sphere\" \"float radius\" 1e999\n");
    EXPECT_TRUE(std::isinf(s.shapes[0].params.getFloat("radius", 0)));
}

TEST(ParserErrorTest, TokenLimitThroughTheParser) {
    QuietDiagnostics diag;
    RecordingTarget target;
    SceneParser parser(target, diag);
    parser.setMaxTokenLength(16);
    try {
        parser.parseString("WorldBegin\nShape \"averyveryverylongname\"\n", "long.pbrt");
        FAIL() << "no error";
    } catch (const SceneError& e) {
        EXPECT_EQ(std::string(e.what()).rfind("long.pbrt:2:7: error: token longer than 16", 0), 0u)
            << e.what();
    }
}

TEST(ParserErrorTest, UnknownParameterType) {
    expectErrorAt("WorldBegin\nShape \"sphere\" \"intger n\" 1\n", 2, 16,
                  "Shape \"sphere\" \"intger n\" 1", "unknown parameter type 'intger'");
}

TEST(ParserErrorTest, MalformedDeclaration) {
    expectErrorAt("Film \"image\" \"integer\" 1\n", 1, 14, "Film \"image\" \"integer\" 1",
                  "malformed parameter declaration \"integer\"");
    expectErrorAt("Film \"image\" \"integer x y\" 1\n", 1, 14, "Film \"image\" \"integer x y\" 1",
                  "expected \"type name\"");
    expectErrorAt("Film \"image\" \"\" 1\n", 1, 14, "Film \"image\" \"\" 1", "malformed");
}

TEST(ParserErrorTest, WrongValueTypes) {
    expectErrorAt("Camera \"perspective\" \"float fov\" \"wide\"\n", 1, 34,
                  "Camera \"perspective\" \"float fov\" \"wide\"",
                  "parameter 'float fov' takes numbers, not string \"wide\"");
    expectErrorAt("Film \"image\" \"string filename\" [ 1 ]\n", 1, 34,
                  "Film \"image\" \"string filename\" [ 1 ]",
                  "parameter 'string filename' takes strings, not number 1");
    expectErrorAt("Film \"image\" \"integer xresolution\" [ 10 1.5 ]\n", 1, 41,
                  "Film \"image\" \"integer xresolution\" [ 10 1.5 ]",
                  "parameter 'integer xresolution' takes integers, not 1.5");
    expectErrorAt("Film \"image\" \"integer n\" 3e10\n", 1, 26, "Film \"image\" \"integer n\" 3e10",
                  "takes integers");
    expectErrorAt("Film \"image\" \"bool b\" \"yes\"\n", 1, 23, "Film \"image\" \"bool b\" \"yes\"",
                  "parameter 'bool b' takes true or false, not string \"yes\"");
    expectErrorAt("Film \"image\" \"bool b\" [1]\n", 1, 24, "Film \"image\" \"bool b\" [1]",
                  "takes true or false, not number 1");
    expectErrorAt("Film \"image\" \"texture t\" 5\n", 1, 26, "Film \"image\" \"texture t\" 5",
                  "takes strings");
    expectErrorAt("Film \"image\" \"spectrum s\" [300 \"x\"]\n", 1, 32,
                  "Film \"image\" \"spectrum s\" [300 \"x\"]", "mixes numbers and strings");
    expectErrorAt("Film \"image\" \"rgb c\" [ true ]\n", 1, 24, "Film \"image\" \"rgb c\" [ true ]",
                  "takes numbers");
}

TEST(ParserErrorTest, ArityMismatch) {
    expectErrorAt("WorldBegin\nShape \"trianglemesh\" \"point P\" [0 0 0 1 1]\n", 2, 22,
                  "Shape \"trianglemesh\" \"point P\" [0 0 0 1 1]",
                  "has 5 values, not a multiple of 3");
}

TEST(ParserErrorTest, MissingParameterValue) {
    expectErrorAt("Film \"image\" \"float x\" WorldBegin\n", 1, 24,
                  "Film \"image\" \"float x\" WorldBegin", "parameter 'float x' needs a value");
    expectErrorAt("Film \"image\" \"float x\"", 1, 14, "Film \"image\" \"float x\"",
                  "needs a value, found end of file");
}

TEST(ParserErrorTest, UnterminatedArray) {
    expectErrorAt("WorldBegin\nShape \"x\" \"float a\" [ 1 2\nShape \"y\"\n", 2, 21,
                  "Shape \"x\" \"float a\" [ 1 2", "unterminated array");
    expectErrorAt("Transform [ 1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1\n", 1, 11,
                  "Transform [ 1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1", "unterminated array");
    expectErrorAt("Shape \"x\" \"float a\" [ 1 [ 2 ]\n", 1, 21, "Shape \"x\" \"float a\" [ 1 [ 2 ]",
                  "unterminated array");
}

TEST(ParserErrorTest, WrongArgumentCounts) {
    expectErrorAt("WorldBegin\n Translate 1 2\nShape \"s\"\n", 2, 2, " Translate 1 2",
                  "Translate needs 3 numbers, got 2");
    expectErrorAt("Translate 1 2 3 4\n", 1, 17, "Translate 1 2 3 4",
                  "Translate needs 3 numbers, got 4");
    expectErrorAt("Scale 1 2\n", 1, 1, "Scale 1 2", "Scale needs 3 numbers, got 2");
    expectErrorAt("Rotate 90 0 1\n", 1, 1, "Rotate 90 0 1", "Rotate needs 4 numbers, got 3");
    expectErrorAt("LookAt 0 0 0 0 0 1 0 1\n", 1, 1, "LookAt 0 0 0 0 0 1 0 1",
                  "LookAt needs 9 numbers, got 8");
    expectErrorAt("Transform [1 0 0 0 0 1 0 0 0 0 1 0 0 0 0]\n", 1, 1,
                  "Transform [1 0 0 0 0 1 0 0 0 0 1 0 0 0 0]",
                  "Transform needs 16 numbers, got 15");
    expectErrorAt("ConcatTransform 1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1 7\n", 1, 49,
                  "ConcatTransform 1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1 7",
                  "ConcatTransform needs 16 numbers, got 17");
    expectErrorAt("TransformTimes 0\n", 1, 1, "TransformTimes 0", "TransformTimes needs 2 numbers");
    expectErrorAt("Translate \"1\" 2 3\n", 1, 1, "Translate \"1\" 2 3", "got 0");
    expectErrorAt("Shape 1\n", 1, 7, "Shape 1", "Shape: expected the shape type");
    expectErrorAt("Texture \"t\" \"float\"\n", 1, 1, "Texture \"t\" \"float\"",
                  "expected the texture class");
    expectErrorAt("ActiveTransform Sometimes\n", 1, 17, "ActiveTransform Sometimes",
                  "ActiveTransform takes StartTime, EndTime or All");
    expectErrorAt("Option 3\n", 1, 8, "Option 3", "Option: expected \"type name\" value");
}

TEST(ParserErrorTest, BlockMismatches) {
    expectErrorAt("WorldBegin\nAttributeEnd\n", 2, 1, "AttributeEnd",
                  "AttributeEnd without a matching AttributeBegin");
    expectErrorAt("WorldBegin\n  TransformEnd\n", 2, 3, "  TransformEnd",
                  "TransformEnd without a matching TransformBegin");
    expectErrorAt("WorldBegin\nAttributeBegin\nTransformEnd\n", 3, 1, "TransformEnd",
                  "TransformEnd does not match the AttributeBegin at bad.pbrt:2:1");
    expectErrorAt("WorldBegin\nTransformBegin\nAttributeEnd\n", 3, 1, "AttributeEnd",
                  "AttributeEnd does not match the TransformBegin");
    expectErrorAt("WorldBegin\nObjectEnd\n", 2, 1, "ObjectEnd",
                  "ObjectEnd without a matching ObjectBegin");
    expectErrorAt("WorldBegin\nObjectBegin \"a\"\nAttributeEnd\n", 3, 1, "AttributeEnd",
                  "does not match the ObjectBegin");
}

TEST(ParserErrorTest, Instancing) {
    expectErrorAt("WorldBegin\nObjectBegin \"a\"\n ObjectBegin \"b\"\n", 3, 2, " ObjectBegin \"b\"",
                  "cannot be nested");
    expectErrorAt("WorldBegin\nObjectInstance \"ghost\"\n", 2, 16, "ObjectInstance \"ghost\"",
                  "ObjectInstance: unknown object \"ghost\"");
    expectErrorAt("WorldBegin\nObjectBegin \"a\"\nObjectInstance \"a\"\n", 3, 1,
                  "ObjectInstance \"a\"", "inside the definition");
    expectErrorAt("WorldBegin\nObjectBegin \"a\"\nObjectEnd\nObjectBegin \"a\"\n", 4, 13,
                  "ObjectBegin \"a\"", "already defined");
}

TEST(ParserErrorTest, NamedMaterials) {
    expectErrorAt("WorldBegin\nNamedMaterial \"gold\"\n", 2, 15, "NamedMaterial \"gold\"",
                  "NamedMaterial: unknown material \"gold\"");
    expectErrorAt("WorldBegin\nMakeNamedMaterial \"gold\" \"float roughness\" 1\n", 2, 1,
                  "MakeNamedMaterial \"gold\" \"float roughness\" 1",
                  "missing the \"string type\"");
    expectErrorAt("MakeNamedMedium \"fog\"\n", 1, 1, "MakeNamedMedium \"fog\"",
                  "missing the \"string type\"");
}

TEST(ParserErrorTest, UnknownAttributeTarget) {
    expectErrorAt("WorldBegin\nAttribute \"shapes\" \"float radius\" 1\n", 2, 11,
                  "Attribute \"shapes\" \"float radius\" 1",
                  "Attribute: unknown target \"shapes\"");
}

TEST(ParserErrorTest, LookAtDegenerate) {
    expectErrorAt("LookAt 0 0 0  0 0 1  0 0 2\n", 1, 1, "LookAt 0 0 0  0 0 1  0 0 2",
                  "LookAt: up vector is parallel to the viewing direction");
    expectErrorAt("LookAt 1 1 1  1 1 1  0 1 0\n", 1, 1, "LookAt 1 1 1  1 1 1  0 1 0",
                  "the eye and the look-at point are the same");
}

TEST(ParserErrorTest, NonFiniteTransforms) {
    expectErrorAt("WorldBegin\nTranslate 1e999 0 0\n", 2, 1, "Translate 1e999 0 0",
                  "non-finite transform");
    expectErrorAt("Scale 1e200 1 1\nScale 1e200 1 1\n", 2, 1, "Scale 1e200 1 1",
                  "non-finite transform");
    expectErrorAt("Rotate 1e999 0 0 1\n", 1, 1, "Rotate 1e999 0 0 1", "non-finite transform");
    expectErrorAt("LookAt 0 0 -1e999  0 0 0  0 1 0\n", 1, 1, "LookAt 0 0 -1e999  0 0 0  0 1 0",
                  "non-finite transform");
    expectErrorAt("Transform [1 0 0 0 0 1 0 0 0 0 1 0 0 0 1e999 1]\n", 1, 1,
                  "Transform [1 0 0 0 0 1 0 0 0 0 1 0 0 0 1e999 1]", "non-finite transform");
    expectErrorAt("ConcatTransform [1 0 0 0 0 1 0 0 0 0 1 0 -1e999 0 0 1]\n", 1, 1,
                  "ConcatTransform [1 0 0 0 0 1 0 0 0 0 1 0 -1e999 0 0 1]", "non-finite transform");
    // Under ActiveTransform the inactive matrix is not touched, the active one still checked.
    expectErrorAt("ActiveTransform EndTime\nTranslate 0 1e999 0\n", 2, 1, "Translate 0 1e999 0",
                  "non-finite transform");
}

TEST(ParserErrorTest, DegenerateTransforms) {
    expectErrorAt("Rotate 30 0 0 0\n", 1, 1, "Rotate 30 0 0 0", "axis has zero length");
    expectErrorAt("Scale 0 1 1\nCamera \"perspective\"\n", 2, 1, "Camera \"perspective\"",
                  "singular");
}

// --- the real scenes ----------------------------------------------------------------------

// The killeroo scenes: LookAt 400 20 30  0 63 -110  0 0 1, then Rotate -5 0 0 1. The Rotate
// applies first, to world points: the camera sits at the eye rotated by +5 degrees about z.
const Mat4 kKillerooTurn = rotateMatrix(5, {0, 0, 1});
const Vec3 kKillerooEye = transformPoint(kKillerooTurn, {400, 20, 30});
const Vec3 kKillerooLook = transformPoint(kKillerooTurn, {0, 63, -110});

void expectCameraAt(const SceneDescription& s, const Vec3& eye, const Vec3& look) {
    expectVecNear(transformPoint(s.camera.cameraToWorld, {0, 0, 0}), eye, 1e-9);
    Vec3 view = transformVector(s.camera.cameraToWorld, {0, 0, 1});
    expectVecNear(view, glm::normalize(look - eye), 1e-9);
}

TEST(RealSceneTest, PbrtV2KillerooSimple) {
    QuietDiagnostics diag;
    std::string path = sharedScene("pbrt-v2/killeroo-simple.pbrt");
    SceneDescription s = parseSceneFile(path, diag);
    EXPECT_EQ(diag.warningCount(), 0u);
    ASSERT_EQ(s.shapes.size(), 5u);
    EXPECT_EQ(countShapes(s, "sphere"), 1u);
    EXPECT_EQ(countShapes(s, "trianglemesh"), 2u);
    EXPECT_EQ(countShapes(s, "loopsubdiv"), 2u);
    EXPECT_EQ(s.film.name, "image");
    EXPECT_EQ(s.film.params.getInt("xresolution", 0), 700);
    EXPECT_EQ(s.film.params.getString("filename", ""), "killeroo-simple.exr");
    EXPECT_EQ(s.camera.name, "perspective");
    EXPECT_DOUBLE_EQ(s.camera.params.getFloat("fov", 0), 39);
    EXPECT_EQ(s.sampler.name, "lowdiscrepancy");
    EXPECT_EQ(s.surfaceIntegrator.name, "directlighting");
    expectCameraAt(s, kKillerooEye, kKillerooLook);
    Mat4 lookAt;
    ASSERT_TRUE(lookAtMatrix({400, 20, 30}, {0, 63, -110}, {0, 0, 1}, &lookAt));
    expectMatNear(s.camera.cameraToWorld, glm::inverse(lookAt * rotateMatrix(-5, {0, 0, 1})));
    // The light sphere.
    EXPECT_EQ(s.shapes[0].type, "sphere");
    EXPECT_EQ(s.shapes[0].areaLight, 0);
    ASSERT_EQ(s.areaLights.size(), 1u);
    expectVecNear(transformPoint(s.shapes[0].objectToWorld, {0, 0, 0}), {150, 120, 20});
    // The killeroos: included twice, with different materials and transforms.
    const ShapeDesc& k1 = s.shapes[3];
    const ShapeDesc& k2 = s.shapes[4];
    EXPECT_EQ(k1.type, "loopsubdiv");
    EXPECT_EQ(k1.params.getInt("nlevels", 0), 1);
    EXPECT_EQ(k1.baseDirectory, sharedScene("pbrt-v2/geometry"));
    EXPECT_EQ(k1.location.path(), sharedScene("pbrt-v2/geometry/killeroo.pbrt"));
    EXPECT_NE(k1.material, k2.material);
    EXPECT_EQ(s.materials[k2.material].type, "plastic");
    expectMatNear(k2.objectToWorld, k1.objectToWorld * translateMatrix({-200, 0, 0}), 1e-9);
    EXPECT_EQ(k1.areaLight, -1);
    EXPECT_EQ(s.filesRead.size(), 2u);
    EXPECT_TRUE(s.worldBegin.valid());
}

TEST(RealSceneTest, PbrtV2Bunny) {
    QuietDiagnostics diag;
    auto start = std::chrono::steady_clock::now();
    SceneDescription s = parseSceneFile(sharedScene("pbrt-v2/bunny.pbrt"), diag);
    double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    // Informational: the parser's speed is measured by bench/perf.sh (pbrt-bench load), not
    // asserted here, where the sanitizers and a loaded machine make any limit flaky.
    std::printf("[ info     ] bunny.pbrt (2.5 MB) parsed in %.3f s\n", seconds);
    ASSERT_EQ(s.shapes.size(), 3u);
    EXPECT_EQ(s.shapes[0].type, "disk");
    EXPECT_EQ(s.shapes[0].areaLight, 0);
    EXPECT_EQ(s.shapes[1].type, "trianglemesh");
    const ShapeDesc& bunny = s.shapes[2];
    EXPECT_EQ(bunny.type, "trianglemesh");
    EXPECT_EQ(bunny.params.getPoint3s("P").size(), 35947u);
    EXPECT_EQ(bunny.params.getInts("indices").size() % 3, 0u);
    EXPECT_GT(bunny.params.getInts("indices").size(), 200000u);
    EXPECT_EQ(s.materials[bunny.material].type, "measured");
    expectMatNear(bunny.objectToWorld, translateMatrix({0, -.033, 0}));
    EXPECT_EQ(s.camera.name, "perspective");
    expectCameraAt(s, {0, .2, .2}, {-.02, .1, 0});
    // CoordSysTransform "camera": the point light sits at the camera.
    ASSERT_EQ(s.lights.size(), 1u);
    expectMatNear(s.lights[0].lightToWorld, s.camera.cameraToWorld);
    EXPECT_EQ(s.film.name, "image");
}

TEST(RealSceneTest, PbrtV2PrtTeapot) {
    QuietDiagnostics diag;
    SceneDescription s = parseSceneFile(sharedScene("pbrt-v2/prt-teapot.pbrt"), diag);
    EXPECT_EQ(s.shapes.size(), 2256u);
    EXPECT_EQ(countShapes(s, "trianglemesh"), 2256u);
    EXPECT_EQ(s.shapes[0].params.getNormal3s("N").size(), 3u);
    EXPECT_EQ(s.surfaceIntegrator.name, "diffuseprt");
    EXPECT_EQ(s.surfaceIntegrator.params.getInt("lmax", 0), 10);
    EXPECT_EQ(s.accelerator.name, "kdtree");
    EXPECT_EQ(s.pixelFilter.name, "box");
    EXPECT_EQ(s.film.name, "image");
    EXPECT_EQ(s.film.params.getInt("xresolution", 0), 200);
    ASSERT_EQ(s.lights.size(), 1u);
    EXPECT_EQ(s.lights[0].type, "infinite");
    EXPECT_EQ(s.lights[0].params.getStrings("mapname"),
              std::vector<std::string>{"textures/grace_latlong.exr"});
    EXPECT_EQ(s.lights[0].baseDirectory, sharedScene("pbrt-v2"));
    // ConcatTransform [rotation] then Translate: world-to-camera = R * T.
    const double r[16] = {0.828849, -0.295370, -0.475149, 0, -0.559473, -0.437585, -0.703924, 0,
                          0,        0.849280,  -0.527943, 0, 0,         0,         0,         1};
    Mat4 worldToCamera = matrixFromPbrt(r) * translateMatrix({-4.86, -7.2, -5.4});
    expectMatNear(s.camera.cameraToWorld, glm::inverse(worldToCamera), 1e-9);
    expectVecNear(transformPoint(s.camera.cameraToWorld, {0, 0, 0}), {4.86, 7.2, 5.4}, 1e-9);
    EXPECT_EQ(s.materials.size(), 2u);
    EXPECT_EQ(s.shapes[0].material, 1);
}

TEST(RealSceneTest, PbrtV2AnimMovingReflection) {
    QuietDiagnostics diag;
    SceneDescription s = parseSceneFile(sharedScene("pbrt-v2/anim-moving-reflection.pbrt"), diag);
    ASSERT_EQ(s.shapes.size(), 2u);
    const ShapeDesc& sphere = s.shapes[0];
    EXPECT_EQ(sphere.type, "sphere");
    expectMatNear(sphere.objectToWorld, translateMatrix({.3, 0, 0}));
    expectMatNear(sphere.objectToWorldEnd,
                  translateMatrix({.3, 0, 0}) * translateMatrix({-.3, 0, 0}) *
                      rotateMatrix(10, {0, 0, 1}) * scaleMatrix({1, 1.5, 1}));
    // After the AttributeEnd both transforms move together again.
    const ShapeDesc& mirror = s.shapes[1];
    expectMatNear(mirror.objectToWorld, mirror.objectToWorldEnd);
    EXPECT_EQ(s.materials[mirror.material].type, "mirror");
    EXPECT_EQ(s.camera.name, "perspective");  // the later Camera wins
    EXPECT_DOUBLE_EQ(s.camera.params.getFloat("fov", 0), 40);
    expectCameraAt(s, {0, 0, -3}, {.2, -.2, 0});
    ASSERT_EQ(s.textures.size(), 1u);
    EXPECT_EQ(s.textures[0].name, "lines-tex");
    EXPECT_EQ(s.textures[0].valueType, "color");
    EXPECT_EQ(s.textures[0].className, "imagemap");
    EXPECT_EQ(s.materials[sphere.material].params.find("Kd")->type, ParamType::Texture);
    EXPECT_EQ(s.film.name, "image");
    EXPECT_EQ(s.pixelFilter.name, "box");
}

TEST(RealSceneTest, PbrtV3KillerooSimple) {
    QuietDiagnostics diag;
    SceneDescription s = parseSceneFile(sharedScene("pbrt-v3/killeroo-simple.pbrt"), diag);
    EXPECT_EQ(diag.warningCount(), 0u);
    ASSERT_EQ(s.shapes.size(), 5u);
    EXPECT_EQ(countShapes(s, "loopsubdiv"), 2u);
    EXPECT_EQ(s.surfaceIntegrator.name, "path");
    EXPECT_EQ(s.surfaceIntegrator.directive, "Integrator");
    EXPECT_EQ(s.sampler.name, "halton");
    EXPECT_EQ(s.film.name, "image");
    expectCameraAt(s, kKillerooEye, kKillerooLook);
}

TEST(RealSceneTest, PbrtV4KillerooSimple) {
    QuietDiagnostics diag;
    SceneDescription s =
        parseSceneFile(sharedScene("pbrt-v4/killeroos/killeroo-simple.pbrt"), diag);
    EXPECT_EQ(diag.warningCount(), 0u);
    ASSERT_EQ(s.shapes.size(), 5u);
    EXPECT_EQ(countShapes(s, "sphere"), 1u);
    EXPECT_EQ(countShapes(s, "trianglemesh"), 2u);
    EXPECT_EQ(countShapes(s, "loopsubdiv"), 2u);
    EXPECT_EQ(s.film.name, "rgb");
    EXPECT_EQ(s.film.params.getStrings("filename"),
              std::vector<std::string>{"killeroo-simple.exr"});
    EXPECT_EQ(s.sampler.name, "halton");
    EXPECT_EQ(s.sampler.params.getInt("pixelsamples", 0), 256);
    expectCameraAt(s, kKillerooEye, kKillerooLook);
    EXPECT_EQ(s.shapes[1].params.getPoint2s("uv").size(), 4u);
    EXPECT_EQ(s.shapes[1].params.find("P")->type, ParamType::Point3);
    EXPECT_EQ(s.shapes[3].params.getInt("levels", 0), 1);
    EXPECT_GT(s.shapes[3].params.getPoint3s("P").size(), 1000u);
    EXPECT_EQ(s.materials[s.shapes[3].material].type, "coateddiffuse");
    EXPECT_EQ(s.areaLights.at(0).type, "diffuse");
}

}  // namespace
}  // namespace pbrt
