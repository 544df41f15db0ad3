// The frames at mesh vertices (core/geometry/vertex_frames.h): one per source vertex, off the
// surface along the outward normal, skipped where there is no normal, and the winding test.
#include "core/geometry/vertex_frames.h"

#include <cmath>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>

namespace pbrt {
namespace {

// A closed tetrahedron; `inwards` reverses every triangle. Vertex 4 belongs to no triangle.
Geometry tetrahedron(bool inwards) {
    TriangleMesh mesh;
    mesh.origin.shapeIndex = 0;
    mesh.origin.type = "trianglemesh";
    mesh.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {5, 5, 5}};
    mesh.indices = {0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3};  // outward winding
    if (inwards)
        for (size_t t = 0; t < mesh.indices.size(); t += 3)
            std::swap(mesh.indices[t + 1], mesh.indices[t + 2]);
    mesh.sourceVertexCount = mesh.positions.size();
    Geometry g;
    g.meshes.push_back(mesh);
    return g;
}

TEST(VertexFrames, OrientationNames) {
    NormalOrientation o;
    EXPECT_TRUE(parseNormalOrientation("auto", &o));
    EXPECT_EQ(o, NormalOrientation::Auto);
    EXPECT_TRUE(parseNormalOrientation("flip", &o));
    EXPECT_EQ(o, NormalOrientation::Flip);
    EXPECT_TRUE(parseNormalOrientation("file", &o));
    EXPECT_EQ(o, NormalOrientation::File);
    EXPECT_FALSE(parseNormalOrientation("outwards", &o));
}

TEST(VertexFrames, OnePerSourceVertexOffOutwardsWithUnusedVerticesSkipped) {
    for (bool inwards : {false, true}) {
        Geometry g = tetrahedron(inwards);
        EXPECT_EQ(windingPointsInwards(g.meshes[0]), inwards);
        std::vector<VertexPlacement> p = vertexPlacements(g, 0, {}, SourceLocation{});
        ASSERT_EQ(p.size(), 5u);
        EXPECT_TRUE(p[4].skip);
        const glm::dvec3 centre(0.25, 0.25, 0.25);
        for (int v = 0; v < 4; ++v) {
            SCOPED_TRACE(v);
            EXPECT_FALSE(p[v].skip);
            const glm::dvec3 vertex(g.meshes[0].positions[v]);
            // "auto" points the view away from the solid whichever way it is wound.
            EXPECT_GT(glm::dot(p[v].view, vertex - centre), 0);
            EXPECT_NEAR(glm::length(p[v].view), 1, 1e-12);
            EXPECT_NEAR(glm::dot(p[v].view, p[v].up), 0, 1e-12);
            // Moved off the vertex along the view, by about 2^-20 of the extent (5 here).
            const glm::dvec3 offset = p[v].position - vertex;
            EXPECT_GT(glm::dot(offset, p[v].view), 0);
            EXPECT_LT(glm::length(offset), 1e-5);
        }
    }
}

TEST(VertexFrames, FlipAndFileAndNormalAsUp) {
    Geometry g = tetrahedron(false);
    VertexFrameOptions options;
    options.orientation = NormalOrientation::Flip;
    std::vector<VertexPlacement> flipped = vertexPlacements(g, 0, options, SourceLocation{});
    options.orientation = NormalOrientation::File;
    std::vector<VertexPlacement> file = vertexPlacements(g, 0, options, SourceLocation{});
    options.normalIsUp = true;
    std::vector<VertexPlacement> up = vertexPlacements(g, 0, options, SourceLocation{});
    for (int v = 0; v < 4; ++v) {
        EXPECT_NEAR(glm::dot(flipped[v].view, file[v].view), -1, 1e-12);
        EXPECT_NEAR(glm::dot(up[v].up, file[v].view), 1, 1e-12);
    }
}

TEST(VertexFrames, MissingShapeIsAnErrorWithTheLocation) {
    Geometry g = tetrahedron(false);
    const SourceFile* file =
        SourceRegistry::instance().add("scene.pbrt", "\n\n\n\n\n\n  Renderer\n");
    SourceLocation where{file, 7, 3};
    try {
        vertexPlacements(g, 3, {}, where);
        FAIL() << "no error";
    } catch (const SceneError& e) {
        EXPECT_NE(std::string(e.what()).find("scene.pbrt:7:3"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("shape 3"), std::string::npos) << e.what();
    }
}

}  // namespace
}  // namespace pbrt
