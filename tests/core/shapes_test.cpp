// Shape builders: trianglemesh, bilinearmesh, plymesh (through assimp), dispatch, unsupported
// shapes, object instances, and the real bunny.
#include <gtest/gtest.h>

#include "test_scenes.h"

#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include <unistd.h>

#include <glm/geometric.hpp>

#include "core/scene/shapes.h"
#include "support/prerequisites.h"

namespace pbrt {
namespace {

// A fake scene file so that parameters have locations: parameter k is written on line k + 1.
const SourceFile* testFile() {
    static const SourceFile* file = [] {
        std::string text;
        for (int i = 1; i <= 40; ++i) text += "Shape \"x\" # line " + std::to_string(i) + "\n";
        return SourceRegistry::instance().add("shapes_test.pbrt", text);
    }();
    return file;
}

SourceLocation lineLoc(int line) {
    return SourceLocation{testFile(), line, 7};
}

Param numbers(const std::string& typeName, const std::string& name, std::vector<double> values,
              int line = 0) {
    Param p;
    p.type = *parseParamType(typeName);
    p.typeName = typeName;
    p.name = name;
    p.numbers = std::move(values);
    if (line > 0) p.location = lineLoc(line);
    return p;
}

Param text(const std::string& typeName, const std::string& name, const std::string& value,
           int line = 0) {
    Param p;
    p.type = *parseParamType(typeName);
    p.typeName = typeName;
    p.name = name;
    p.strings = {value};
    if (line > 0) p.location = lineLoc(line);
    return p;
}

ShapeDesc shape(const std::string& type, std::vector<Param> params,
                const Mat4& objectToWorld = Mat4(1.0)) {
    ShapeDesc s;
    s.type = type;
    for (Param& p : params) s.params.add(std::move(p));
    s.objectToWorld = objectToWorld;
    s.location = lineLoc(1);
    return s;
}

// The unit square in z = 0 as two triangles, with given extra parameters.
ShapeDesc square(std::vector<Param> extra = {}, const Mat4& m = Mat4(1.0)) {
    std::vector<Param> params = {
        numbers("point", "P", {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0}, 2),
        numbers("integer", "indices", {0, 1, 2, 0, 2, 3}, 3),
    };
    for (Param& p : extra) params.push_back(std::move(p));
    return shape("trianglemesh", std::move(params), m);
}

struct Built {
    Geometry geometry;
    std::vector<std::string> warnings;
    std::vector<std::string> files;
};

Built build(const ShapeDesc& s, const Mat4* toWorld = nullptr) {
    Built b;
    Diagnostics diag([](const std::string&) {});
    ShapeOrigin origin;
    origin.shapeIndex = 3;
    origin.type = s.type;
    origin.location = s.location;
    appendShape(s, toWorld ? *toWorld : s.objectToWorld, origin, b.geometry, diag, &b.files);
    b.warnings = diag.warnings();
    return b;
}

// Builds and expects a SceneError whose message contains every fragment, at the given line
// (0: don't check).
void expectError(const ShapeDesc& s, std::initializer_list<const char*> fragments, int line) {
    try {
        build(s);
        ADD_FAILURE() << "no SceneError; expected one containing " << *fragments.begin();
    } catch (const SceneError& e) {
        for (const char* f : fragments)
            EXPECT_NE(e.message().find(f), std::string::npos)
                << "'" << f << "' not in: " << e.message();
        if (line > 0) {
            EXPECT_EQ(e.location().line, line) << e.what();
        }
    }
}

bool contains(const std::vector<std::string>& v, const std::string& fragment) {
    for (const std::string& s : v)
        if (s.find(fragment) != std::string::npos) return true;
    return false;
}

TEST(ShapeTriangleMesh, KeepsVerticesAndTransformsToWorld) {
    Built b = build(square({}, translateMatrix({1, 2, 3}) * scaleMatrix({2, 2, 2})));
    ASSERT_EQ(b.geometry.meshes.size(), 1u);
    const TriangleMesh& m = b.geometry.meshes[0];
    EXPECT_EQ(m.positions.size(), 4u);
    EXPECT_EQ(m.sourceVertexCount, 4u);
    EXPECT_EQ(m.positions[2], glm::vec3(3, 4, 3));
    EXPECT_EQ(m.positions[3], glm::vec3(1, 4, 3));
    EXPECT_EQ(m.indices, (std::vector<uint32_t>{0, 1, 2, 0, 2, 3}));
    EXPECT_TRUE(m.normals.empty());
    EXPECT_TRUE(m.uvs.empty());
    EXPECT_EQ(m.analytic, -1);
    EXPECT_EQ(m.origin.shapeIndex, 3);
    EXPECT_EQ(m.origin.type, "trianglemesh");
    EXPECT_EQ(b.geometry.triangleCount(), 2u);
    EXPECT_EQ(b.geometry.vertexCount(), 4u);
    Bounds3 bounds = b.geometry.bounds();
    EXPECT_EQ(bounds.lower, glm::dvec3(1, 2, 3));
    EXPECT_EQ(bounds.upper, glm::dvec3(3, 4, 3));
    EXPECT_TRUE(b.warnings.empty());
}

TEST(ShapeTriangleMesh, PositionsAreTransformedInDouble) {
    // 1e8 + 1 is not a float; (1e8 + 1) - 1e8 computed in double is exactly 1.
    ShapeDesc s =
        shape("trianglemesh", {numbers("point", "P", {1e8 + 1, 0, 0, 1e8, 1, 0, 1e8, 0, 1})},
              translateMatrix({-1e8, 0, 0}));
    Built b = build(s);
    EXPECT_EQ(b.geometry.meshes[0].positions[0], glm::vec3(1, 0, 0));
}

TEST(ShapeTriangleMesh, IndicesOptionalForThreeVertices) {
    Built b = build(shape("trianglemesh", {numbers("point3", "P", {0, 0, 0, 1, 0, 0, 0, 1, 0})}));
    EXPECT_EQ(b.geometry.meshes[0].indices, (std::vector<uint32_t>{0, 1, 2}));
    expectError(
        shape("trianglemesh", {numbers("point3", "P", {0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0})}),
        {"shape 'trianglemesh' needs parameter 'integer indices'"}, 1);
}

TEST(ShapeTriangleMesh, MissingPositions) {
    expectError(shape("trianglemesh", {numbers("integer", "indices", {0, 1, 2}, 2)}),
                {"shape 'trianglemesh' needs parameter 'point3 P'"}, 1);
    expectError(shape("trianglemesh", {numbers("point", "P", {}, 4)}),
                {"needs parameter 'point3 P'"}, 4);
    // Wrong type: the parameter set's own message, at the parameter.
    expectError(shape("trianglemesh", {numbers("float", "P", {0, 0, 0, 1, 0, 0, 0, 1, 0}, 5)}),
                {"P"}, 5);
}

TEST(ShapeTriangleMesh, BadIndices) {
    auto withIndices = [](std::vector<double> indices) {
        return shape("trianglemesh",
                     {numbers("point", "P", {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0}, 2),
                      numbers("integer", "indices", std::move(indices), 9)});
    };
    expectError(withIndices({0, 1, 2, 0}), {"4 entries", "not a multiple of 3"}, 9);
    expectError(withIndices({0, 1, 2, 0, 2, 4}), {"entry 5", "is 4", "4 vertices"}, 9);
    expectError(withIndices({0, 1, 2, 0, -1, 3}), {"entry 4", "-1", "negative", "4 vertices"}, 9);
    expectError(withIndices({0, 1, 2, 0, 3, 4e9}), {"entry 5", "4000000000"}, 9);
    expectError(withIndices({}), {"empty"}, 9);
    expectError(shape("trianglemesh", {numbers("point", "P", {0, 0, 0, 1, 0, 0, 1, 1, 0}, 2),
                                       numbers("float", "indices", {0, 1, 2}, 6)}),
                {"indices"}, 6);
}

TEST(ShapeTriangleMesh, NonFinitePositionsAndNormals) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const double inf = std::numeric_limits<double>::infinity();
    expectError(shape("trianglemesh", {numbers("point", "P", {0, 0, 0, 1, 0, 0, 1, nan, 0}, 2)}),
                {"vertex 2", "not finite"}, 2);
    expectError(shape("trianglemesh", {numbers("point", "P", {inf, 0, 0, 1, 0, 0, 1, 1, 0}, 2)}),
                {"vertex 0", "not finite"}, 2);
    expectError(square({numbers("normal", "N", {0, 0, 1, 0, 0, 1, 0, inf, 1, 0, 0, 1}, 7)}),
                {"vertex 2", "not finite"}, 7);
    expectError(square({numbers("normal", "N", {0, 0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 0}, 7)}),
                {"vertex 3", "zero length"}, 7);
    // A transform that is not finite: at the shape.
    Mat4 broken(1.0);
    broken[3][0] = nan;
    expectError(square({}, broken), {"transform", "not finite"}, 1);
    // Finite in double, not in float once transformed.
    expectError(shape("trianglemesh", {numbers("point", "P", {1e300, 0, 0, 1, 0, 0, 1, 1, 0}, 2)}),
                {"vertex 0", "float range"}, 2);
}

TEST(ShapeTriangleMesh, CountsMustMatch) {
    expectError(square({numbers("normal", "N", {0, 0, 1, 0, 0, 1, 0, 0, 1}, 7)}),
                {"3 normals", "4 vertices"}, 7);
    expectError(square({numbers("float", "uv", {0, 0, 1, 0, 1, 1}, 8)}), {"3 pairs", "4 vertices"},
                8);
    expectError(square({numbers("point2", "uv", {0, 0, 1, 0, 1, 1, 0, 1, 0, 0}, 8)}),
                {"5 pairs", "4 vertices"}, 8);
    expectError(square({numbers("float", "st", {0, 0, 1, 0, 1, 1, 0}, 8)}), {"multiple of 2"}, 8);
}

TEST(ShapeTriangleMesh, NormalsUseTheInverseTranspose) {
    // A 45-degree slope y = x in the xy plane; its normal (1, -1, 0) / sqrt 2. Scaling x by 2
    // makes the slope y = x / 2, whose normal is (1, -2, 0) / sqrt 5.
    const double s = std::sqrt(0.5);
    ShapeDesc d = square({numbers("normal", "N", {s, -s, 0, s, -s, 0, s, -s, 0, 1, -1, 0}, 7)},
                         scaleMatrix({2, 1, 1}));
    Built b = build(d);
    const TriangleMesh& m = b.geometry.meshes[0];
    ASSERT_EQ(m.normals.size(), 4u);
    for (const glm::vec3& n : m.normals) {
        EXPECT_NEAR(n.x, 1 / std::sqrt(5.0), 1e-6);
        EXPECT_NEAR(n.y, -2 / std::sqrt(5.0), 1e-6);
        EXPECT_NEAR(glm::length(n), 1.0f, 1e-6f);
    }
}

TEST(ShapeTriangleMesh, TextureCoordinatesInEverySpelling) {
    std::vector<double> uv = {0, 0, 5, 0, 5, 5, 0, 5};
    for (const char* type : {"float", "point2"}) {
        for (const char* name : {"uv", "st"}) {
            Built b = build(square({numbers(type, name, uv, 8)}));
            ASSERT_EQ(b.geometry.meshes[0].uvs.size(), 4u) << type << " " << name;
            EXPECT_EQ(b.geometry.meshes[0].uvs[2], glm::vec2(5, 5));
        }
    }
}

TEST(ShapeTriangleMesh, MarksIgnoredParametersUsed) {
    ShapeDesc d =
        square({numbers("vector", "S", {1, 0, 0, 1, 0, 0, 1, 0, 0, 1, 0, 0}),
                numbers("float", "alpha", {0.5}), text("texture", "shadowalpha", "t"),
                numbers("integer", "faceIndices", {0, 1}),
                numbers("float", "uv", {0, 0, 1, 0, 1, 1, 0, 1}),
                numbers("float", "st", {0, 0, 1, 0, 1, 1, 0, 1}), numbers("float", "typo", {1})});
    build(d);
    auto unused = d.params.unused();
    ASSERT_EQ(unused.size(), 1u);
    EXPECT_EQ(unused[0]->name, "typo");
}

TEST(ShapeBilinearMesh, TwoTrianglesAPatch) {
    // Patch p00 p10 p01 p11 = (0,0) (1,0) (0,1) (1,1): normal +z.
    ShapeDesc d =
        shape("bilinearmesh",
              {numbers("point3", "P", {0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0, 2, 0, 0, 2, 1, 0}),
               numbers("integer", "indices", {0, 1, 2, 3, 1, 4, 3, 5})});
    Built b = build(d);
    const TriangleMesh& m = b.geometry.meshes[0];
    EXPECT_EQ(m.indices, (std::vector<uint32_t>{0, 1, 3, 0, 3, 2, 1, 4, 5, 1, 5, 3}));
    EXPECT_EQ(m.sourceVertexCount, 6u);
    for (size_t i = 0; i < m.indices.size(); i += 3) {
        glm::vec3 n = glm::cross(m.positions[m.indices[i + 1]] - m.positions[m.indices[i]],
                                 m.positions[m.indices[i + 2]] - m.positions[m.indices[i]]);
        EXPECT_GT(n.z, 0);
    }
    Built single = build(
        shape("bilinearmesh", {numbers("point3", "P", {0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0})}));
    EXPECT_EQ(single.geometry.meshes[0].triangleCount(), 2u);
    expectError(shape("bilinearmesh", {numbers("point3", "P", {0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0}),
                                       numbers("integer", "indices", {0, 1, 2}, 5)}),
                {"not a multiple of 4"}, 5);
}

TEST(ShapeUnsupported, OneWarningPerTypeAndNoGeometry) {
    Geometry g;
    std::vector<std::string> messages;
    Diagnostics diag([](const std::string&) {});
    ShapeOrigin origin;
    for (const char* type : {"cylinder", "cylinder", "cone", "curve", "nurbs", "cylinder"}) {
        ShapeDesc d = shape(type, {numbers("float", "radius", {2})});
        appendShape(d, Mat4(1.0), origin, g, diag, nullptr);
        EXPECT_TRUE(d.params.unused().empty()) << type;
    }
    EXPECT_TRUE(g.meshes.empty());
    EXPECT_TRUE(g.quadrics.empty());
    std::vector<std::string> w = diag.warnings();
    ASSERT_EQ(w.size(), 4u);
    EXPECT_EQ(w[0],
              "shape 'cylinder' is not supported by this build; it is kept as a description and "
              "not rendered");
    EXPECT_EQ(w[1],
              "shape 'cone' is not supported by this build; it is kept as a description and not "
              "rendered");
    EXPECT_NE(w[3].find("'nurbs'"), std::string::npos);
    EXPECT_EQ(diag.formattedWarnings()[0].rfind("shapes_test.pbrt:1:7: warning: ", 0), 0u)
        << diag.formattedWarnings()[0];
}

// ---- plymesh ----

std::string dataDir() {
    return std::string(PBRT_TEST_DATA_DIR) + "/shapes";
}

ShapeDesc plyShape(const std::string& filename, const std::string& base = dataDir()) {
    ShapeDesc d = shape("plymesh", {text("string", "filename", filename, 12)});
    d.baseDirectory = base;
    return d;
}

TEST(ShapePlyMesh, AsciiKeepsVertexOrderAndCount) {
    Built b = build(plyShape("polygons_ascii.ply"));
    ASSERT_EQ(b.geometry.meshes.size(), 1u);
    const TriangleMesh& m = b.geometry.meshes[0];
    // 11 vertices in the file, the last one used by no face; vertex i has x = i.
    ASSERT_EQ(m.positions.size(), 11u);
    EXPECT_EQ(m.sourceVertexCount, 11u);
    for (size_t i = 0; i < m.positions.size(); ++i) EXPECT_EQ(m.positions[i].x, float(i));
    EXPECT_EQ(m.positions[3], glm::vec3(3, 1, 0.5f));
    EXPECT_EQ(m.positions[10], glm::vec3(10, -1, -1));
    // quad, quad, triangle, pentagon: 2 + 2 + 1 + 3 triangles; the quads split along 0-2.
    ASSERT_EQ(m.triangleCount(), 8u);
    EXPECT_EQ(std::vector<uint32_t>(m.indices.begin(), m.indices.begin() + 15),
              (std::vector<uint32_t>{0, 1, 2, 0, 2, 3, 2, 3, 5, 2, 5, 4, 4, 5, 6}));
    for (size_t i = 15; i < 24; ++i) {
        uint32_t v = m.indices[i];
        EXPECT_TRUE(v == 5 || v == 6 || v == 7 || v == 8 || v == 9) << v;
    }
    ASSERT_EQ(b.files.size(), 1u);
    EXPECT_EQ(b.files[0], dataDir() + "/polygons_ascii.ply");
    EXPECT_TRUE(b.warnings.empty());
}

// Writes a binary little-endian PLY with double positions, float normals and uvs and a
// uint32 index list: the same polygons as polygons_ascii.ply.
std::string writeBinaryPly(const std::filesystem::path& path) {
    std::ofstream out(path, std::ios::binary);
    out << "ply\nformat binary_little_endian 1.0\nelement vertex 11\n"
           "property double x\nproperty double y\nproperty double z\n"
           "property float nx\nproperty float ny\nproperty float nz\n"
           "property float u\nproperty float v\n"
           "element face 4\nproperty list uchar uint vertex_indices\nend_header\n";
    auto put = [&](auto value) {
        // The test machines are little-endian, as the format says.
        out.write(reinterpret_cast<const char*>(&value), sizeof value);
    };
    for (int i = 0; i < 11; ++i) {
        put(double(i));
        put(double(i % 3) + 0.125);
        put(double(-i));
        put(0.0f);
        put(i == 10 ? 1.0f : 0.0f);
        put(i == 10 ? 0.0f : 2.0f);  // not unit: normalized by the builder
        put(float(i) / 10);
        put(1 - float(i) / 10);
    }
    const std::vector<std::vector<uint32_t>> faces = {
        {0, 1, 2, 3}, {2, 3, 5, 4}, {4, 5, 6}, {6, 7, 9, 8, 5}};
    for (const auto& face : faces) {
        put(uint8_t(face.size()));
        for (uint32_t v : face) put(v);
    }
    return path.string();
}

TEST(ShapePlyMesh, BinaryLittleEndianKeepsVertexOrderNormalsAndUVs) {
    std::filesystem::path dir =
        std::filesystem::temp_directory_path() / ("pbrt_shapes_test_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir);
    const std::string path = writeBinaryPly(dir / "polygons_binary.ply");
    // Absolute path: baseDirectory is not used.
    Built b = build(plyShape(path, "/nonexistent"), nullptr);
    ASSERT_EQ(b.geometry.meshes.size(), 1u);
    const TriangleMesh& m = b.geometry.meshes[0];
    ASSERT_EQ(m.positions.size(), 11u);
    EXPECT_EQ(m.sourceVertexCount, 11u);
    for (int i = 0; i < 11; ++i) {
        EXPECT_EQ(m.positions[i], glm::vec3(float(i), float(i % 3) + 0.125f, float(-i)));
        EXPECT_NEAR(m.uvs[i].x, i / 10.0f, 1e-6f);
        EXPECT_NEAR(m.uvs[i].y, 1 - i / 10.0f, 1e-6f);
        EXPECT_EQ(m.normals[i], i == 10 ? glm::vec3(0, 1, 0) : glm::vec3(0, 0, 1));
    }
    EXPECT_EQ(m.triangleCount(), 8u);
    EXPECT_EQ(std::vector<uint32_t>(m.indices.begin(), m.indices.begin() + 6),
              (std::vector<uint32_t>{0, 1, 2, 0, 2, 3}));
    EXPECT_EQ(b.files, std::vector<std::string>{path});

    // Transformed: positions and normals to world space.
    ShapeDesc moved = plyShape(path, "");
    moved.objectToWorld = translateMatrix({0, 0, 5}) * rotateMatrix(90, {1, 0, 0});
    Built w = build(moved);
    EXPECT_NEAR(w.geometry.meshes[0].normals[0].y, -1, 1e-6);
    EXPECT_NEAR(w.geometry.meshes[0].positions[1].z, 6.125, 1e-5);
    std::filesystem::remove_all(dir);
}

TEST(ShapePlyMesh, Errors) {
    try {
        build(plyShape("no_such_file.ply"));
        ADD_FAILURE() << "no error";
    } catch (const SceneError& e) {
        EXPECT_EQ(e.location().line, 12);
        EXPECT_NE(e.message().find("no_such_file.ply"), std::string::npos) << e.message();
        EXPECT_NE(e.message().find("No such file or directory"), std::string::npos) << e.message();
    }
    expectError(plyShape("bad_index.ply"), {"vertex 5", "3 vertices"}, 12);
    expectError(shape("plymesh", {}), {"needs parameter 'string filename'"}, 1);
    Built points = build(plyShape("points_only.ply"));
    EXPECT_TRUE(points.geometry.meshes.empty());
    EXPECT_TRUE(contains(points.warnings, "no triangles"));
}

// A misspelt shape would silently remove an occluder: it is an error at the shape, with the
// closest names, whether it is a world shape or in an object (instanced or not).
TEST(ShapeUnknown, IsAnErrorAtTheShapeWithASuggestion) {
    Geometry g;
    Diagnostics diag([](const std::string&) {});
    try {
        appendShape(shape("trianglemsh", {numbers("point3", "P", {0, 0, 0, 1, 0, 0, 0, 1, 0})}),
                    Mat4(1.0), ShapeOrigin(), g, diag, nullptr);
        ADD_FAILURE() << "no error";
    } catch (const SceneError& e) {
        EXPECT_EQ(e.message(), "unknown shape 'trianglemsh'; did you mean 'trianglemesh'?");
        EXPECT_EQ(std::string(e.what()).rfind("shapes_test.pbrt:1:7: error: ", 0), 0u) << e.what();
    }
    try {
        appendShape(shape("teapot", {}), Mat4(1.0), ShapeOrigin(), g, diag, nullptr);
        ADD_FAILURE() << "no error";
    } catch (const SceneError& e) {
        // Nothing close: the known names instead.
        EXPECT_EQ(e.message().rfind("unknown shape 'teapot'; known: 'trianglemesh', ", 0), 0u)
            << e.message();
        EXPECT_NE(e.message().find("'heightfield'"), std::string::npos) << e.message();
    }
    EXPECT_EQ(diag.warningCount(), 0u);
    EXPECT_TRUE(g.meshes.empty());

    for (bool instanced : {true, false}) {
        SceneDescription scene;
        scene.shapes.push_back(square());
        scene.objects["thing"].push_back(shape("sphre", {}));
        if (instanced) {
            InstanceDesc a;
            a.objectName = "thing";
            scene.instances.push_back(a);
        }
        try {
            buildGeometry(scene, diag);
            ADD_FAILURE() << "no error, instanced " << instanced;
        } catch (const SceneError& e) {
            EXPECT_EQ(e.message(), "unknown shape 'sphre'; did you mean 'sphere'?");
            EXPECT_EQ(e.location().line, 1);
        }
    }
}

// ---- buildGeometry: world shapes and object instances ----

TEST(ShapeBuildGeometry, WorldShapesThenFlattenedInstances) {
    SceneDescription scene;
    scene.shapes.push_back(square());
    scene.shapes.push_back(shape("cylinder", {}));
    scene.shapes.push_back(
        shape("sphere", {numbers("float", "radius", {0.5})}, translateMatrix({0, 0, 9})));
    // Object "thing": a triangle (object space, with its own transform) and a disk.
    scene.objects["thing"].push_back(shape("trianglemesh",
                                           {numbers("point3", "P", {0, 0, 0, 1, 0, 0, 0, 1, 0}),
                                            numbers("normal", "N", {0, 0, 1, 0, 0, 1, 0, 0, 1})},
                                           translateMatrix({0, 0, 1})));
    scene.objects["thing"].push_back(shape("disk", {}));
    scene.objects["unused"].push_back(
        shape("plymesh", {text("string", "filename", "missing.ply")}));
    InstanceDesc a;
    a.objectName = "thing";
    a.instanceToWorld = translateMatrix({10, 0, 0});
    InstanceDesc b;
    b.objectName = "thing";
    b.instanceToWorld = scaleMatrix({-2, 2, 2});
    scene.instances = {a, b};

    Diagnostics diag([](const std::string&) {});
    std::vector<std::string> files;
    Geometry g = buildGeometry(scene, diag, &files);
    ASSERT_EQ(g.meshes.size(), 2u + 2 * 2);
    ASSERT_EQ(g.quadrics.size(), 3u);
    EXPECT_EQ(diag.warningCount(), 1u);  // the cylinder
    EXPECT_TRUE(files.empty());          // the unused object is never built

    EXPECT_EQ(g.meshes[0].origin.shapeIndex, 0);
    EXPECT_EQ(g.meshes[1].origin.shapeIndex, 2);
    EXPECT_EQ(g.meshes[1].analytic, 0);
    EXPECT_EQ(g.quadrics[0].mesh, 1);
    // Instance 0: translate (10, 0, 0) * translate (0, 0, 1).
    EXPECT_EQ(g.meshes[2].origin.instanceIndex, 0);
    EXPECT_EQ(g.meshes[2].origin.shapeIndex, -1);
    EXPECT_EQ(g.meshes[2].origin.type, "trianglemesh");
    EXPECT_EQ(g.meshes[2].positions[1], glm::vec3(11, 0, 1));
    EXPECT_EQ(g.meshes[2].sourceVertexCount, 3u);
    EXPECT_EQ(g.meshes[3].analytic, 1);
    EXPECT_EQ(g.quadrics[1].mesh, 3);
    EXPECT_EQ(g.quadrics[1].origin.instanceIndex, 0);
    double t = 0;
    EXPECT_TRUE(g.quadrics[1].intersect({10.5, 0, 5}, {0, 0, -1}, 0, 1e30, &t));
    EXPECT_DOUBLE_EQ(t, 5);
    // Instance 1: mirrored and scaled by 2; normals stay unit, the disk's winding follows.
    EXPECT_EQ(g.meshes[4].origin.instanceIndex, 1);
    EXPECT_EQ(g.meshes[4].positions[1], glm::vec3(-2, 0, 2));
    EXPECT_EQ(g.meshes[4].normals[0], glm::vec3(0, 0, 1));
    EXPECT_EQ(g.meshes[5].analytic, 2);
    EXPECT_EQ(g.quadrics[2].mesh, 5);
    EXPECT_TRUE(g.quadrics[2].intersect({-1.0, 1.0, 5}, {0, 0, -1}, 0, 1e30, &t));
    EXPECT_DOUBLE_EQ(t, 5);
    const TriangleMesh& disk = g.meshes[5];
    for (size_t i = 0; i < disk.indices.size(); i += 3) {
        glm::vec3 n =
            glm::cross(disk.positions[disk.indices[i + 1]] - disk.positions[disk.indices[i]],
                       disk.positions[disk.indices[i + 2]] - disk.positions[disk.indices[i]]);
        EXPECT_GT(glm::dot(n, disk.normals[disk.indices[i]]), 0);
    }

    // The same result as appendShape with the composed transform.
    Geometry direct;
    ShapeOrigin origin;
    appendShape(scene.objects["thing"][0],
                b.instanceToWorld * scene.objects["thing"][0].objectToWorld, origin, direct, diag,
                nullptr);
    for (size_t i = 0; i < 3; ++i)
        EXPECT_EQ(direct.meshes[0].positions[i], g.meshes[4].positions[i]);
}

TEST(ShapeBuildGeometry, UndefinedObjectIsAnError) {
    SceneDescription scene;
    InstanceDesc a;
    a.objectName = "ghost";
    a.location = lineLoc(5);
    scene.instances.push_back(a);
    Diagnostics diag([](const std::string&) {});
    try {
        buildGeometry(scene, diag);
        ADD_FAILURE();
    } catch (const SceneError& e) {
        EXPECT_EQ(e.location().line, 5);
        EXPECT_NE(e.message().find("ghost"), std::string::npos);
    }
}

// ---- the real bunny (35,947 vertices) ----

TEST(ShapeRealScenes, BunnyBuildsFastAndKeepsItsVertices) {
    const std::string path = std::string(PBRT_SHARED_SCENES_DIR) + "/pbrt-v2/geometry/bunny.pbrt";
    std::ifstream in(path);
    if (!in) PBRT_SKIP_OR_FAIL("no " << path);
    ShapeDesc d =
        shape("trianglemesh",
              {numbers("point", "P", testing::firstShapeNumbers(path, "P")),
               numbers("integer", "indices", testing::firstShapeNumbers(path, "indices"))},
              translateMatrix({0, -0.033, 0}));
    const auto t0 = std::chrono::steady_clock::now();
    Built b = build(d);
    const double ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    const TriangleMesh& m = b.geometry.meshes.at(0);
    EXPECT_EQ(m.positions.size(), 35947u);
    EXPECT_EQ(m.sourceVertexCount, 35947u);
    EXPECT_GT(m.triangleCount(), 69000u);
    EXPECT_NEAR(m.positions[0].x, -0.0378297f, 1e-7f);
    EXPECT_NEAR(m.positions[0].y, 0.12794f - 0.033f, 1e-7f);
    RecordProperty("bunny_build_ms", std::to_string(ms));
    std::printf("[ bunny    ] %zu vertices, %zu triangles built in %.1f ms\n", m.positions.size(),
                m.triangleCount(), ms);

    // The same bunny written as binary and ascii PLY files comes back through assimp with the
    // same vertices in the same order and the same triangles.
    std::filesystem::path dir = std::filesystem::temp_directory_path() /
                                ("pbrt_shapes_bunny_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir);
    const std::vector<double> P = testing::firstShapeNumbers(path, "P");
    const std::vector<double> I = testing::firstShapeNumbers(path, "indices");
    for (bool binary : {true, false}) {
        const std::filesystem::path ply = dir / (binary ? "bunny_binary.ply" : "bunny_ascii.ply");
        {
            std::ofstream out(ply, std::ios::binary);
            out << "ply\nformat " << (binary ? "binary_little_endian" : "ascii")
                << " 1.0\nelement vertex " << P.size() / 3
                << "\nproperty float x\nproperty float y\nproperty float z\nelement face "
                << I.size() / 3 << "\nproperty list uchar int vertex_indices\nend_header\n";
            out.precision(9);
            for (size_t i = 0; i < P.size(); i += 3) {
                if (binary) {
                    float xyz[3] = {float(P[i]), float(P[i + 1]), float(P[i + 2])};
                    out.write(reinterpret_cast<const char*>(xyz), sizeof xyz);
                } else {
                    out << float(P[i]) << " " << float(P[i + 1]) << " " << float(P[i + 2]) << "\n";
                }
            }
            for (size_t i = 0; i < I.size(); i += 3) {
                if (binary) {
                    uint8_t n = 3;
                    int32_t f[3] = {int32_t(I[i]), int32_t(I[i + 1]), int32_t(I[i + 2])};
                    out.write(reinterpret_cast<const char*>(&n), 1);
                    out.write(reinterpret_cast<const char*>(f), sizeof f);
                } else {
                    out << "3 " << I[i] << " " << I[i + 1] << " " << I[i + 2] << "\n";
                }
            }
        }
        ShapeDesc plyDesc = plyShape(ply.string(), "");
        plyDesc.objectToWorld = d.objectToWorld;
        const auto p0 = std::chrono::steady_clock::now();
        Built fromPly = build(plyDesc);
        const double plyMs =
            std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - p0)
                .count();
        std::printf("[ bunny    ] %s PLY through assimp: %.1f ms\n", binary ? "binary" : "ascii",
                    plyMs);
        const TriangleMesh& pm = fromPly.geometry.meshes.at(0);
        EXPECT_EQ(pm.sourceVertexCount, 35947u);
        ASSERT_EQ(pm.positions.size(), m.positions.size());
        EXPECT_EQ(pm.indices, m.indices);
        size_t different = 0;
        for (size_t i = 0; i < pm.positions.size(); ++i)
            different += glm::length(pm.positions[i] - m.positions[i]) > 1e-6f;
        EXPECT_EQ(different, 0u);
        EXPECT_TRUE(fromPly.warnings.empty());
    }
    std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace pbrt
