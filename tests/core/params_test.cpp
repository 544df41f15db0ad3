#include "core/scene/params.h"

#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/runtime/error.h"
#include "core/scene/parser.h"
#include "core/scene/scene_description.h"

namespace pbrt {
namespace {

Param makeParam(ParamType type, const std::string& name, std::vector<double> numbers,
                const std::string& typeName = "") {
    Param p;
    p.type = type;
    p.typeName = typeName.empty() ? paramTypeName(type) : typeName;
    p.name = name;
    p.numbers = std::move(numbers);
    return p;
}

Param makeStringParam(const std::string& name, std::vector<std::string> strings) {
    Param p;
    p.type = ParamType::String;
    p.typeName = "string";
    p.name = name;
    p.strings = std::move(strings);
    return p;
}

// The parameters of the first shape of a scene written in `text` (named params.pbrt).
ParamSet shapeParams(const std::string& text) {
    Diagnostics diag;
    diag.setQuiet(true);
    SceneDescription s = parseSceneString("WorldBegin\n" + text, "params.pbrt", diag);
    EXPECT_EQ(s.shapes.size(), 1u);
    return s.shapes.empty() ? ParamSet() : s.shapes[0].params;
}

TEST(ParamsTest, TypeNames) {
    EXPECT_EQ(parseParamType("integer"), ParamType::Integer);
    EXPECT_EQ(parseParamType("float"), ParamType::Float);
    EXPECT_EQ(parseParamType("point"), ParamType::Point3);
    EXPECT_EQ(parseParamType("point3"), ParamType::Point3);
    EXPECT_EQ(parseParamType("point2"), ParamType::Point2);
    EXPECT_EQ(parseParamType("vector"), ParamType::Vector3);
    EXPECT_EQ(parseParamType("normal"), ParamType::Normal3);
    EXPECT_EQ(parseParamType("color"), ParamType::RGB);
    EXPECT_EQ(parseParamType("rgb"), ParamType::RGB);
    EXPECT_EQ(parseParamType("spectrum"), ParamType::Spectrum);
    EXPECT_EQ(parseParamType("intger"), std::nullopt);
    EXPECT_EQ(parseParamType("Float"), std::nullopt);
    EXPECT_STREQ(paramTypeName(ParamType::RGB), "rgb");
    EXPECT_STREQ(paramTypeName(ParamType::Point3), "point3");
    EXPECT_EQ(paramTypeArity(ParamType::Point3), 3);
    EXPECT_EQ(paramTypeArity(ParamType::Point2), 2);
    EXPECT_EQ(paramTypeArity(ParamType::Float), 1);
    EXPECT_EQ(paramTypeArity(ParamType::String), 0);
    EXPECT_TRUE(paramTypeIsNumeric(ParamType::Blackbody));
    EXPECT_FALSE(paramTypeIsNumeric(ParamType::Bool));
    EXPECT_FALSE(paramTypeIsNumeric(ParamType::Texture));
}

TEST(ParamsTest, SingleValueLookups) {
    ParamSet ps = shapeParams(
        "Shape \"s\" \"integer n\" 3 \"float f\" [2.5] \"bool b\" \"true\" \"string s\" \"str\" "
        "\"point3 p\" [1 2 3] \"rgb c\" [.1 .2 .3] \"texture t\" \"tex\"\n");
    EXPECT_EQ(ps.getInt("n", 0), 3);
    EXPECT_DOUBLE_EQ(ps.getFloat("f", 0), 2.5);
    EXPECT_DOUBLE_EQ(ps.getFloat("n", 0), 3.0);  // an integer is a float
    EXPECT_TRUE(ps.getBool("b", false));
    EXPECT_EQ(ps.getString("s", ""), "str");
    EXPECT_EQ(ps.getString("t", ""), "tex");  // a texture name reads as a string
    EXPECT_EQ(ps.getPoint3("p", {}), glm::dvec3(1, 2, 3));
    EXPECT_EQ(ps.getRGB("c", {}), glm::dvec3(.1, .2, .3));
    // Absent: the fallback.
    EXPECT_EQ(ps.getInt("missing", -7), -7);
    EXPECT_DOUBLE_EQ(ps.getFloat("missing", 1.25), 1.25);
    EXPECT_FALSE(ps.getBool("missing", false));
    EXPECT_EQ(ps.getString("missing", "dflt"), "dflt");
    EXPECT_EQ(ps.getPoint3("missing", {4, 5, 6}), glm::dvec3(4, 5, 6));
    EXPECT_FALSE(ps.has("missing"));
    EXPECT_TRUE(ps.has("n"));
    EXPECT_EQ(ps.size(), 7u);
}

TEST(ParamsTest, ArrayLookups) {
    ParamSet ps = shapeParams(
        "Shape \"s\" \"integer i\" [1 2 3 4] \"float f\" [1 2] \"point P\" [0 0 0 1 1 1] "
        "\"vector v\" [0 0 1] \"normal N\" [0 1 0 1 0 0] \"point2 uv\" [0 0 1 1] "
        "\"string names\" [\"a\" \"b\"]\n");
    EXPECT_EQ(ps.getInts("i"), (std::vector<int>{1, 2, 3, 4}));
    EXPECT_EQ(ps.getFloats("f"), (std::vector<double>{1, 2}));
    EXPECT_EQ(ps.getFloats("i"), (std::vector<double>{1, 2, 3, 4}));
    ASSERT_EQ(ps.getPoint3s("P").size(), 2u);
    EXPECT_EQ(ps.getPoint3s("P")[1], glm::dvec3(1, 1, 1));
    EXPECT_EQ(ps.getVector3s("v"), std::vector<glm::dvec3>{glm::dvec3(0, 0, 1)});
    EXPECT_EQ(ps.getNormal3s("N").size(), 2u);
    ASSERT_EQ(ps.getPoint2s("uv").size(), 2u);
    EXPECT_EQ(ps.getPoint2s("uv")[1], glm::dvec2(1, 1));
    EXPECT_EQ(ps.getStrings("names"), (std::vector<std::string>{"a", "b"}));
    EXPECT_TRUE(ps.getInts("missing").empty());
    EXPECT_TRUE(ps.getPoint3s("missing").empty());
}

TEST(ParamsTest, V1FloatUvReadsAsPoint2s) {
    ParamSet ps = shapeParams("Shape \"trianglemesh\" \"float uv\" [0 0 5 0 5 5 0 5]\n");
    EXPECT_EQ(ps.getPoint2s("uv").size(), 4u);
}

TEST(ParamsTest, TypeErrorsCarryTheParameterLocation) {
    ParamSet ps = shapeParams("Shape \"s\"\n   \"string radius\" \"big\" \"float two\" [1 2]\n");
    try {
        ps.getFloat("radius", 1);
        FAIL() << "no error";
    } catch (const SceneError& e) {
        std::string what = e.what();
        EXPECT_EQ(what.rfind("params.pbrt:3:4: error: ", 0), 0u) << what;
        EXPECT_NE(e.message().find("'string radius'"), std::string::npos) << e.message();
        EXPECT_NE(e.message().find("must be float or integer"), std::string::npos) << e.message();
        EXPECT_NE(what.find("\n       \"string radius\" \"big\""), std::string::npos) << what;
        EXPECT_NE(what.find("\n       ^"), std::string::npos) << what;
    }
    try {
        ps.getFloat("two", 1);
        FAIL() << "no error";
    } catch (const SceneError& e) {
        EXPECT_EQ(e.location().line, 3);
        EXPECT_EQ(e.location().column, 26);
        EXPECT_NE(e.message().find("exactly one value, got 2"), std::string::npos);
    }
    EXPECT_THROW(ps.getInt("radius", 0), SceneError);
    EXPECT_THROW(ps.getBool("radius", false), SceneError);
    EXPECT_THROW(ps.getPoint3s("radius"), SceneError);
    EXPECT_THROW(ps.getString("two", ""), SceneError);
}

TEST(ParamsTest, WrongMultipleIsAnError) {
    ParamSet ps;
    ps.add(makeParam(ParamType::Point3, "P", {1, 2, 3, 4}));
    try {
        ps.getPoint3s("P");
        FAIL() << "no error";
    } catch (const SceneError& e) {
        EXPECT_NE(e.message().find("not a multiple of 3"), std::string::npos);
    }
    ps.add(makeParam(ParamType::RGB, "c", {1, 2}));
    EXPECT_THROW(ps.getRGB("c", {}), SceneError);
}

TEST(ParamsTest, UnusedReporting) {
    ParamSet ps =
        shapeParams("Shape \"s\" \"float a\" 1 \"float b\" 2 \"float c\" 3 \"float d\" 4\n");
    ASSERT_EQ(ps.unused().size(), 4u);
    ps.getFloat("a", 0);
    ps.getFloat("absent", 0);
    ps.markUsed("c");
    std::vector<const Param*> unused = ps.unused();
    ASSERT_EQ(unused.size(), 2u);
    EXPECT_EQ(unused[0]->name, "b");
    EXPECT_EQ(unused[1]->name, "d");
    EXPECT_EQ(unused[0]->declaration(), "float b");
    EXPECT_EQ(unused[0]->location.line, 2);  // so the loader can point at it
    EXPECT_EQ(unused[0]->location.column, 23);
    ps.markAllUsed();
    EXPECT_TRUE(ps.unused().empty());
}

TEST(ParamsTest, LaterWins) {
    ParamSet ps;
    ps.add(makeParam(ParamType::Float, "fov", {30}));
    ps.add(makeParam(ParamType::Float, "other", {1}));
    ps.add(makeParam(ParamType::Float, "fov", {60}));
    EXPECT_EQ(ps.size(), 2u);
    EXPECT_DOUBLE_EQ(ps.getFloat("fov", 0), 60);
    // A later one may even change the type.
    ps.add(makeStringParam("fov", {"wide"}));
    EXPECT_EQ(ps.getString("fov", ""), "wide");
    EXPECT_THROW(ps.getFloat("fov", 0), SceneError);
}

TEST(ParamsTest, AddDefaults) {
    ParamSet ps;
    ps.add(makeParam(ParamType::Float, "radius", {2}));
    ParamSet defaults;
    defaults.add(makeParam(ParamType::Float, "radius", {0.5}));
    defaults.add(makeParam(ParamType::Integer, "nlevels", {3}));
    ps.addDefaults(defaults);
    EXPECT_EQ(ps.size(), 2u);
    EXPECT_DOUBLE_EQ(ps.getFloat("radius", 0), 2);  // present: kept
    EXPECT_EQ(ps.getInt("nlevels", 0), 3);          // absent: added
    EXPECT_FALSE(defaults.find("nlevels")->used);   // the defaults themselves are untouched
    ParamSet empty;
    empty.addDefaults(defaults);
    EXPECT_EQ(empty.size(), 2u);
    EXPECT_DOUBLE_EQ(empty.getFloat("radius", 0), 0.5);
}

TEST(ParamsTest, DeclarationAndValueCount) {
    Param p = makeParam(ParamType::RGB, "Kd", {1, 2, 3}, "color");
    EXPECT_EQ(p.declaration(), "color Kd");
    EXPECT_EQ(p.valueCount(), 3u);
    Param s = makeStringParam("names", {"a", "b"});
    EXPECT_EQ(s.valueCount(), 2u);
}

}  // namespace
}  // namespace pbrt
