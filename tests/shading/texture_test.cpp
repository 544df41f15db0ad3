// Textures: constant, scale, checkerboard and imagemap through TextureLibrary, built from
// scene text (so that errors carry real locations). All checks are exact up to float
// rounding (1e-5).
#include "shading/texture.h"

#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "core/image/image_io.h"
#include "core/scene/parser.h"
#include "shading_test_util.h"

namespace pbrt {
namespace {

using test::CollectedDiagnostics;

SceneDescription parse(const std::string& worldText) {
    Diagnostics quiet;
    quiet.setQuiet(true);
    return parseSceneString("WorldBegin\n" + worldText, "texture_test.pbrt", quiet);
}

RGB rgbAt(const TextureLibrary& lib, const std::string& name, const glm::vec2& uv) {
    ParamSet ps;
    ps.add(test::textureParam("t", name));
    return lib.rgbParameter(ps, "t", RGB(-1.0f), "")->evaluate({uv, glm::vec3(0.0f)});
}

float floatAt(const TextureLibrary& lib, const std::string& name, const glm::vec2& uv) {
    ParamSet ps;
    ps.add(test::textureParam("t", name));
    return lib.floatParameter(ps, "t", -1.0f)->evaluate({uv, glm::vec3(0.0f)});
}

void expectRGB(const RGB& got, const RGB& want, const std::string& what) {
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(got[c], want[c], 1e-5f) << what << " channel " << c;
}

TEST(Texture, Constant) {
    const SceneDescription s = parse(
        "Texture \"f\" \"float\" \"constant\" \"float value\" 0.25\n"
        "Texture \"c\" \"spectrum\" \"constant\" \"rgb value\" [1 2 3]\n"
        "Texture \"cc\" \"color\" \"constant\" \"color value\" [0.5 0.25 0.125]\n"
        "Texture \"grey\" \"spectrum\" \"constant\" \"float value\" 0.75\n"
        "Texture \"default\" \"float\" \"constant\"\n");
    CollectedDiagnostics diag;
    const TextureLibrary lib(s, diag.diagnostics);
    EXPECT_FLOAT_EQ(floatAt(lib, "f", {0.3f, 0.7f}), 0.25f);
    expectRGB(rgbAt(lib, "c", {0, 0}), RGB(1, 2, 3), "c");
    expectRGB(rgbAt(lib, "cc", {0, 0}), RGB(0.5f, 0.25f, 0.125f), "cc");
    expectRGB(rgbAt(lib, "grey", {0, 0}), RGB(0.75f), "grey");
    EXPECT_FLOAT_EQ(floatAt(lib, "default", {0, 0}), 1.0f);
    EXPECT_EQ(diag.count(), 0u);
}

TEST(Texture, Scale) {
    const SceneDescription s = parse(
        "Texture \"a\" \"spectrum\" \"constant\" \"rgb value\" [1 2 3]\n"
        "Texture \"v2\" \"spectrum\" \"scale\" \"texture tex1\" \"a\" \"rgb tex2\" [0.5 0.5 "
        "0.5]\n"
        "Texture \"v4\" \"spectrum\" \"scale\" \"texture tex\" \"a\" \"float scale\" 2\n"
        "Texture \"fa\" \"float\" \"constant\" \"float value\" 3\n"
        "Texture \"f4\" \"float\" \"scale\" \"texture tex\" \"fa\" \"texture scale\" \"fa\"\n"
        "Texture \"f2\" \"float\" \"scale\" \"float tex1\" 2 \"float tex2\" 4\n"
        "Texture \"nested\" \"spectrum\" \"scale\" \"texture tex1\" \"v2\" \"texture tex2\" "
        "\"v4\"\n");
    CollectedDiagnostics diag;
    const TextureLibrary lib(s, diag.diagnostics);
    expectRGB(rgbAt(lib, "v2", {0, 0}), RGB(0.5f, 1, 1.5f), "v2 tex1 * tex2");
    expectRGB(rgbAt(lib, "v4", {0, 0}), RGB(2, 4, 6), "v4 tex * scale");
    EXPECT_FLOAT_EQ(floatAt(lib, "f4", {0, 0}), 9.0f);
    EXPECT_FLOAT_EQ(floatAt(lib, "f2", {0, 0}), 8.0f);
    expectRGB(rgbAt(lib, "nested", {0, 0}), RGB(1, 4, 9), "nested");
    EXPECT_EQ(diag.count(), 0u);
}

TEST(Texture, CheckerboardParity) {
    const SceneDescription s = parse(
        "Texture \"ch\" \"float\" \"checkerboard\" \"float uscale\" 2 \"float vscale\" 3 "
        "\"float tex1\" 1 \"float tex2\" 0\n"
        "Texture \"shifted\" \"float\" \"checkerboard\" \"float udelta\" 0.5 \"float tex1\" 1 "
        "\"float tex2\" 0\n"
        "Texture \"red\" \"spectrum\" \"constant\" \"rgb value\" [1 0 0]\n"
        "Texture \"rgbch\" \"spectrum\" \"checkerboard\" \"texture tex1\" \"red\" \"rgb tex2\" "
        "[0 0 1]\n");
    CollectedDiagnostics diag;
    const TextureLibrary lib(s, diag.diagnostics);
    struct Case {
        float u, v, expected;
    };
    // floor(2u) + floor(3v) even -> tex1 (1), odd -> tex2 (0).
    for (const Case& c :
         {Case{0.1f, 0.1f, 1}, Case{0.6f, 0.1f, 0}, Case{0.6f, 0.4f, 1}, Case{0.1f, 0.4f, 0},
          Case{0.9f, 0.9f, 0}, Case{0.9f, 0.5f, 1}, Case{-0.1f, 0.1f, 0}, Case{-0.6f, 0.1f, 1},
          Case{0.1f, -0.1f, 0}, Case{-0.1f, -0.1f, 1}, Case{2.6f, 1.4f, 0}})
        EXPECT_EQ(floatAt(lib, "ch", {c.u, c.v}), c.expected) << c.u << " " << c.v;
    // s = u + 0.5: (0.6, 0.1) -> floor(1.1) = 1, odd.
    EXPECT_EQ(floatAt(lib, "shifted", {0.6f, 0.1f}), 0.0f);
    EXPECT_EQ(floatAt(lib, "shifted", {0.4f, 0.1f}), 1.0f);
    expectRGB(rgbAt(lib, "rgbch", {0.5f, 0.5f}), RGB(1, 0, 0), "even");
    expectRGB(rgbAt(lib, "rgbch", {1.5f, 0.5f}), RGB(0, 0, 1), "odd");
    EXPECT_EQ(diag.count(), 0u);
}

// A 2 x 2 image: top-left red, top-right green, bottom-left blue, bottom-right white.
std::string write2x2(const std::string& name) {
    RGBImage image;
    image.width = 2;
    image.height = 2;
    image.pixels = {RGB(1, 0, 0), RGB(0, 1, 0), RGB(0, 0, 1), RGB(1, 1, 1)};
    const std::string path = (std::filesystem::path(::testing::TempDir()) / name).string();
    writeEXR(path, image);
    return path;
}

TEST(Texture, ImageMapsInPbrtV2ScenesAreNotFlipped) {
    // pbrt-v2's ImageTexture looks up (s, t) without flipping t: t = 0 is the top row.
    const std::string path = write2x2("texture_2x2_v2.exr");
    const SceneDescription s =
        parse("Texture \"v2\" \"spectrum\" \"imagemap\" \"string filename\" \"" + path + "\"\n");
    CollectedDiagnostics diag;
    const TextureLibrary lib(s, diag.diagnostics);
    expectRGB(rgbAt(lib, "v2", {0.25f, 0.25f}), RGB(1, 0, 0), "top-left at t = 0.25");
    expectRGB(rgbAt(lib, "v2", {0.25f, 0.75f}), RGB(0, 0, 1), "bottom-left at t = 0.75");
}

TEST(Texture, ImageMapTexelsAndWrapModes) {
    const std::string path = write2x2("texture_2x2.exr");
    const std::string file = "\"string filename\" \"" + path + "\"";
    const SceneDescription s = parse(
        "Texture \"repeat\" \"spectrum\" \"imagemap\" " + file + "\n" +
        "Texture \"clamp\" \"spectrum\" \"imagemap\" " + file + " \"string wrap\" \"clamp\"\n" +
        "Texture \"black\" \"spectrum\" \"imagemap\" " + file + " \"string wrap\" \"black\"\n" +
        "Texture \"scaled\" \"spectrum\" \"imagemap\" " + file + " \"float scale\" 2\n" +
        "Texture \"inverted\" \"spectrum\" \"imagemap\" " + file + " \"bool invert\" true\n" +
        "Texture \"grey\" \"float\" \"imagemap\" " + file + "\n" +
        "Texture \"mapped\" \"spectrum\" \"imagemap\" " + file +
        " \"float uscale\" 0.5 \"float udelta\" 0.5\n" +
        // A pbrt-v4 name makes this a v4 scene (pbrt-v3/v4 orientation).
        "Material \"diffuse\"\n");
    CollectedDiagnostics diag;
    const TextureLibrary lib(s, diag.diagnostics);
    const RGB red(1, 0, 0), green(0, 1, 0), blue(0, 0, 1), white(1.0f);
    // (s, t) = (0, 0) is the lower-left corner; t = 1 the top row.
    expectRGB(rgbAt(lib, "repeat", {0.25f, 0.75f}), red, "top-left");
    expectRGB(rgbAt(lib, "repeat", {0.75f, 0.75f}), green, "top-right");
    expectRGB(rgbAt(lib, "repeat", {0.25f, 0.25f}), blue, "bottom-left");
    expectRGB(rgbAt(lib, "repeat", {0.75f, 0.25f}), white, "bottom-right");
    expectRGB(rgbAt(lib, "repeat", {0.5f, 0.75f}), 0.5f * (red + green), "bilinear");
    expectRGB(rgbAt(lib, "repeat", {0.5f, 0.5f}), 0.25f * (red + green + blue + white), "centre");

    // Outside [0, 1]: repeat wraps, clamp holds the edge, black is 0.
    expectRGB(rgbAt(lib, "repeat", {1.25f, 0.75f}), red, "repeat s > 1");
    expectRGB(rgbAt(lib, "repeat", {-0.75f, -0.75f}), blue, "repeat s, t < 0");
    expectRGB(rgbAt(lib, "repeat", {0.0f, 0.75f}), 0.5f * (red + green), "repeat seam");
    expectRGB(rgbAt(lib, "clamp", {1.75f, 0.75f}), green, "clamp s > 1");
    expectRGB(rgbAt(lib, "clamp", {-3.0f, -3.0f}), blue, "clamp s, t < 0");
    expectRGB(rgbAt(lib, "clamp", {0.0f, 0.75f}), red, "clamp edge");
    expectRGB(rgbAt(lib, "black", {1.75f, 0.75f}), RGB(0.0f), "black s > 1");
    expectRGB(rgbAt(lib, "black", {0.25f, -0.5f}), RGB(0.0f), "black t < 0");
    expectRGB(rgbAt(lib, "black", {0.0f, 0.75f}), 0.5f * red, "black edge");
    expectRGB(rgbAt(lib, "black", {0.25f, 0.75f}), red, "black inside");

    expectRGB(rgbAt(lib, "scaled", {0.75f, 0.25f}), RGB(2.0f), "scale");
    expectRGB(rgbAt(lib, "inverted", {0.25f, 0.75f}), RGB(0, 1, 1), "invert");
    EXPECT_NEAR(floatAt(lib, "grey", {0.25f, 0.75f}), 1.0f / 3, 1e-6f);  // channel mean
    EXPECT_NEAR(floatAt(lib, "grey", {0.75f, 0.25f}), 1.0f, 1e-6f);
    // s = 0.5 u + 0.5: u = 0.5 -> s = 0.75.
    expectRGB(rgbAt(lib, "mapped", {0.5f, 0.75f}), green, "uv mapping");
    EXPECT_EQ(diag.count(), 0u);
}

TEST(Texture, ImageMapLookupDirectly) {
    ImageMap m;
    m.width = 2;
    m.height = 1;
    m.texels = {RGB(0.0f), RGB(1.0f)};
    m.wrap = ImageMap::Wrap::Clamp;
    for (float s = 0.25f; s <= 0.75f; s += 0.05f)
        EXPECT_NEAR(m.lookup({s, 0.5f}).r, (s - 0.25f) * 2, 1e-5f) << s;  // linear between
}

TEST(Texture, WarningsForUnsimulatedFeatures) {
    const SceneDescription s = parse(
        "Texture \"w\" \"float\" \"wrinkled\"\n"
        "Texture \"w2\" \"spectrum\" \"wrinkled\"\n"
        "Texture \"c3\" \"float\" \"checkerboard\" \"integer dimension\" 3\n"
        "Texture \"sph\" \"float\" \"checkerboard\" \"string mapping\" \"spherical\"\n"
        "Texture \"png\" \"spectrum\" \"imagemap\" \"string filename\" \"image.png\"\n");
    CollectedDiagnostics diag;
    const TextureLibrary lib(s, diag.diagnostics);
    EXPECT_EQ(floatAt(lib, "w", {0.3f, 0.3f}), 1.0f);
    expectRGB(rgbAt(lib, "w2", {0.3f, 0.3f}), RGB(1.0f), "unknown class");
    expectRGB(rgbAt(lib, "png", {0.3f, 0.3f}), RGB(1.0f), "png");
    EXPECT_EQ(floatAt(lib, "c3", {0.5f, 0.5f}), 1.0f);
    EXPECT_EQ(diag.count(), 4u);  // one per unknown class, 3D, mapping, png
    EXPECT_TRUE(diag.anyContains("wrinkled"));
    EXPECT_TRUE(diag.anyContains("spherical"));
    EXPECT_TRUE(diag.anyContains("OpenEXR"));
}

// The line an error points at.
int errorLine(const std::string& worldText) {
    try {
        const SceneDescription s = parse(worldText);
        CollectedDiagnostics diag;
        const TextureLibrary lib(s, diag.diagnostics);
    } catch (const SceneError& e) {
        return e.location().line;
    }
    return -1;
}

TEST(Texture, Errors) {
    // Line 1 is WorldBegin: the texture text starts on line 2.
    EXPECT_EQ(errorLine("Texture \"s\" \"float\" \"scale\" \"texture tex1\" \"later\"\n"
                        "Texture \"later\" \"float\" \"constant\"\n"),
              2);
    EXPECT_EQ(errorLine("Texture \"a\" \"spectrum\" \"constant\"\n"
                        "Texture \"s\" \"float\" \"scale\"\n"
                        "  \"texture tex1\" \"a\"\n"),
              4);
    // A float texture given a colour.
    EXPECT_EQ(errorLine("Texture \"f\" \"float\" \"constant\" \"rgb value\" [1 2 3]\n"), 2);
    // A spectrum texture given a float texture.
    EXPECT_EQ(errorLine("Texture \"f\" \"float\" \"constant\"\n"
                        "Texture \"s\" \"spectrum\" \"scale\" \"texture tex1\" \"f\"\n"),
              3);
    EXPECT_EQ(errorLine("Texture \"i\" \"spectrum\" \"imagemap\" \"string filename\" "
                        "\"/nonexistent/texture.exr\"\n"),
              2);
    EXPECT_GT(errorLine("Texture \"i\" \"spectrum\" \"imagemap\" \"string filename\" "
                        "\"x.exr\" \"string wrap\" \"mirror\"\n"),
              0);
    EXPECT_GT(errorLine("Texture \"v\" \"vector\" \"constant\"\n"), 0);
    EXPECT_GT(errorLine("Texture \"i\" \"spectrum\" \"imagemap\"\n"), 0);  // filename required
}

TEST(Texture, ParameterLookups) {
    const SceneDescription s = parse(
        "Texture \"f\" \"float\" \"constant\" \"float value\" 2\n"
        "Texture \"c\" \"spectrum\" \"constant\" \"rgb value\" [1 1 1]\n");
    CollectedDiagnostics diag;
    const TextureLibrary lib(s, diag.diagnostics);
    ParamSet ps;
    ps.add(test::floatParam("x", 0.5));
    ps.add(test::rgbParam("y", 0.1, 0.2, 0.3));
    ps.add(test::textureParam("nope", "missing"));
    ps.add(test::textureParam("asFloat", "c"));
    ps.add(test::textureParam("asRGB", "f"));
    ps.add(test::stringParam("str", "hello"));
    EXPECT_FLOAT_EQ(lib.floatParameter(ps, "x", 7)->evaluate({}), 0.5f);
    EXPECT_FLOAT_EQ(lib.floatParameter(ps, "absent", 7)->evaluate({}), 7.0f);
    expectRGB(lib.rgbParameter(ps, "x", RGB(7.0f), "")->evaluate({}), RGB(0.5f), "float as rgb");
    expectRGB(lib.rgbParameter(ps, "y", RGB(7.0f), "")->evaluate({}), RGB(0.1f, 0.2f, 0.3f), "y");
    expectRGB(lib.rgbParameter(ps, "absent", RGB(7.0f), "")->evaluate({}), RGB(7.0f), "absent");
    EXPECT_THROW(lib.floatParameter(ps, "nope", 0), SceneError);
    EXPECT_THROW(lib.rgbParameter(ps, "nope", RGB(0.0f), ""), SceneError);
    EXPECT_THROW(lib.floatParameter(ps, "asFloat", 0), SceneError);
    EXPECT_THROW(lib.rgbParameter(ps, "asRGB", RGB(0.0f), ""), SceneError);
    EXPECT_THROW(lib.floatParameter(ps, "y", 0), SceneError);
    EXPECT_THROW(lib.rgbParameter(ps, "str", RGB(0.0f), ""), SceneError);
    try {
        lib.floatParameter(ps, "asFloat", 0);
    } catch (const SceneError& e) {
        EXPECT_NE(e.message().find("spectrum texture"), std::string::npos) << e.message();
    }
}

}  // namespace
}  // namespace pbrt
