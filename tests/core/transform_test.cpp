#include "core/geometry/transform.h"

#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>
#include <glm/matrix.hpp>

namespace pbrt {
namespace {

void expectVecNear(const Vec3& a, const Vec3& b, double eps = 1e-12) {
    EXPECT_NEAR(a.x, b.x, eps);
    EXPECT_NEAR(a.y, b.y, eps);
    EXPECT_NEAR(a.z, b.z, eps);
}

TEST(TransformTest, TranslateAndScale) {
    expectVecNear(transformPoint(translateMatrix({1, 2, 3}), {1, 1, 1}), {2, 3, 4});
    expectVecNear(transformVector(translateMatrix({1, 2, 3}), {1, 1, 1}), {1, 1, 1});
    expectVecNear(transformPoint(scaleMatrix({2, 3, 4}), {1, 1, 1}), {2, 3, 4});
}

TEST(TransformTest, RotateAboutZMapsXToY) {
    Mat4 r = rotateMatrix(90, {0, 0, 1});
    expectVecNear(transformVector(r, {1, 0, 0}), {0, 1, 0});
    expectVecNear(transformVector(r, {0, 1, 0}), {-1, 0, 0});
    expectVecNear(transformVector(r, {0, 0, 1}), {0, 0, 1});
    // About x: y -> z; about y: z -> x (right-hand rule).
    expectVecNear(transformVector(rotateMatrix(90, {1, 0, 0}), {0, 1, 0}), {0, 0, 1});
    expectVecNear(transformVector(rotateMatrix(90, {0, 1, 0}), {0, 0, 1}), {1, 0, 0});
}

TEST(TransformTest, RotateAboutAnyAxisIsARotation) {
    Vec3 axis(1, 2, -3);
    Mat4 r = rotateMatrix(37, axis * 5.0);  // the axis need not be unit length
    expectVecNear(transformVector(r, glm::normalize(axis)), glm::normalize(axis));
    glm::dmat3 m(r);
    glm::dmat3 should = glm::transpose(m) * m;
    for (int c = 0; c < 3; ++c)
        for (int row = 0; row < 3; ++row) EXPECT_NEAR(should[c][row], c == row ? 1 : 0, 1e-12);
    EXPECT_NEAR(glm::determinant(m), 1.0, 1e-12);
    // Angles add up.
    Mat4 twice = rotateMatrix(37, axis) * rotateMatrix(37, axis);
    Mat4 once = rotateMatrix(74, axis);
    for (int c = 0; c < 4; ++c)
        for (int row = 0; row < 4; ++row) EXPECT_NEAR(twice[c][row], once[c][row], 1e-12);
}

TEST(TransformTest, LookAtCanonicalIsIdentity) {
    Mat4 m(5.0);
    ASSERT_TRUE(lookAtMatrix({0, 0, 0}, {0, 0, 1}, {0, 1, 0}, &m));
    for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r) EXPECT_NEAR(m[c][r], c == r ? 1.0 : 0.0, 1e-15);
}

TEST(TransformTest, LookAtFollowsPbrtConvention) {
    Vec3 eye(1, 2, 3), look(1, 2, 10);
    Mat4 worldToCamera;
    ASSERT_TRUE(lookAtMatrix(eye, look, {0, 1, 0}, &worldToCamera));
    // The eye goes to the origin, the look-at point onto +z.
    expectVecNear(transformPoint(worldToCamera, eye), {0, 0, 0});
    expectVecNear(transformPoint(worldToCamera, look), {0, 0, 7});
    // pbrt: camera +x = cross(up, view) -- world +x here (left-handed screen space).
    Mat4 c2w = glm::inverse(worldToCamera);
    expectVecNear(transformVector(c2w, {1, 0, 0}), glm::cross(Vec3(0, 1, 0), Vec3(0, 0, 1)));
    expectVecNear(transformVector(c2w, {0, 1, 0}), {0, 1, 0});
    // Looking down -x with up +z: camera x = cross(z, -x) = -y.
    ASSERT_TRUE(lookAtMatrix({0, 0, 0}, {-1, 0, 0}, {0, 0, 1}, &worldToCamera));
    c2w = glm::inverse(worldToCamera);
    expectVecNear(transformVector(c2w, {1, 0, 0}), {0, -1, 0});
    expectVecNear(transformVector(c2w, {0, 1, 0}), {0, 0, 1});
    expectVecNear(transformVector(c2w, {0, 0, 1}), {-1, 0, 0});
    // A non-unit, non-orthogonal up only picks the roll.
    Mat4 a, b;
    ASSERT_TRUE(lookAtMatrix(eye, look, {0, 1, 0}, &a));
    ASSERT_TRUE(lookAtMatrix(eye, look, {0, 7, 3}, &b));
    for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r) EXPECT_NEAR(a[c][r], b[c][r], 1e-12);
}

TEST(TransformTest, LookAtDegenerateCasesFail) {
    Mat4 m(7.0);
    EXPECT_FALSE(lookAtMatrix({0, 0, 0}, {0, 0, 1}, {0, 0, 2}, &m));   // up parallel
    EXPECT_FALSE(lookAtMatrix({0, 0, 0}, {0, 0, 1}, {0, 0, -1}, &m));  // anti-parallel
    EXPECT_FALSE(lookAtMatrix({1, 1, 1}, {1, 1, 1}, {0, 1, 0}, &m));   // eye == look
    EXPECT_FALSE(lookAtMatrix({0, 0, 0}, {0, 0, 1}, {0, 0, 0}, &m));   // zero up
    EXPECT_EQ(m, Mat4(7.0));                                           // untouched
}

TEST(TransformTest, MatrixFromPbrtOrdering) {
    // pbrt writes the translation in elements 12..14.
    const double t[16] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 10, 20, 30, 1};
    Mat4 m = matrixFromPbrt(t);
    expectVecNear(transformPoint(m, {0, 0, 0}), {10, 20, 30});
    expectVecNear(transformPoint(m, {1, 1, 1}), {11, 21, 31});
    expectVecNear(transformVector(m, {1, 1, 1}), {1, 1, 1});
    // The first four numbers are the image of the x axis.
    const double s[16] = {1, 5, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
    expectVecNear(transformVector(matrixFromPbrt(s), {1, 0, 0}), {1, 5, 0});
    expectVecNear(transformVector(matrixFromPbrt(s), {0, 1, 0}), {0, 1, 0});
    // Consistent with the helpers.
    const double u[16] = {2, 0, 0, 0, 0, 3, 0, 0, 0, 0, 4, 0, 1, 2, 3, 1};
    EXPECT_EQ(matrixFromPbrt(u), translateMatrix({1, 2, 3}) * scaleMatrix({2, 3, 4}));
}

TEST(TransformTest, TransformPointDividesByW) {
    Mat4 m(1.0);
    m[3][3] = 2.0;  // w = 2
    expectVecNear(transformPoint(m, {2, 4, 6}), {1, 2, 3});
}

TEST(TransformTest, TransformNormalUsesInverseTranspose) {
    Mat4 m = rotateMatrix(30, {0, 1, 1}) * scaleMatrix({2, 1, 0.5});
    Mat4 inv = glm::inverse(m);
    Vec3 n = glm::normalize(Vec3(1, 1, 0));
    Vec3 tangents[2] = {Vec3(1, -1, 0), Vec3(0, 0, 1)};  // both perpendicular to n
    Vec3 nt = transformNormal(inv, n);
    for (const Vec3& t : tangents) {
        ASSERT_NEAR(glm::dot(n, t), 0, 1e-15);
        EXPECT_NEAR(glm::dot(nt, transformVector(m, t)), 0, 1e-12);
    }
    // Without the inverse transpose, a non-uniform scale breaks perpendicularity.
    EXPECT_GT(std::abs(glm::dot(transformVector(m, n), transformVector(m, tangents[0]))), 0.1);
    // Translation does not move normals.
    expectVecNear(transformNormal(glm::inverse(translateMatrix({5, 5, 5})), n), n);
}

TEST(TransformTest, FinitenessAndHandedness) {
    EXPECT_TRUE(isFinite(Mat4(1.0)));
    Mat4 bad(1.0);
    bad[2][1] = std::numeric_limits<double>::infinity();
    EXPECT_FALSE(isFinite(bad));
    bad[2][1] = std::nan("");
    EXPECT_FALSE(isFinite(bad));
    EXPECT_FALSE(isFinite(translateMatrix({1e308, 0, 0}) * translateMatrix({1e308, 0, 0})));
    EXPECT_FALSE(swapsHandedness(Mat4(1.0)));
    EXPECT_TRUE(swapsHandedness(scaleMatrix({-1, 1, 1})));
    EXPECT_FALSE(swapsHandedness(scaleMatrix({-1, -1, 1})));
    EXPECT_FALSE(swapsHandedness(rotateMatrix(123, {1, 2, 3})));
}

void expectOrthonormal(const Vec3& z) {
    Vec3 x, y;
    orthonormalBasis(z, &x, &y);
    SCOPED_TRACE(testing::Message() << "z = (" << z.x << ", " << z.y << ", " << z.z << ")");
    EXPECT_NEAR(glm::length(x), 1, 1e-12);
    EXPECT_NEAR(glm::length(y), 1, 1e-12);
    EXPECT_NEAR(glm::dot(x, y), 0, 1e-12);
    EXPECT_NEAR(glm::dot(x, z), 0, 1e-12);
    EXPECT_NEAR(glm::dot(y, z), 0, 1e-12);
    expectVecNear(glm::cross(x, y), z, 1e-12);  // right-handed
    EXPECT_TRUE(std::isfinite(x.x) && std::isfinite(x.y) && std::isfinite(x.z));
    EXPECT_TRUE(std::isfinite(y.x) && std::isfinite(y.y) && std::isfinite(y.z));
}

TEST(TransformTest, OrthonormalBasisForManyDirections) {
    std::vector<Vec3> special = {{0, 0, 1},     {0, 0, -1},     {1, 0, 0},
                                 {-1, 0, 0},    {0, 1, 0},      {0, -1, 0},
                                 {1e-9, 0, -1}, {0, 1e-12, -1}, {1e-9, 1e-9, 1}};
    for (Vec3 z : special) expectOrthonormal(glm::normalize(z));
    // -0.0 in z counts as the lower hemisphere and must not divide by zero.
    expectOrthonormal(Vec3(1, 0, -0.0));
    std::mt19937 rng(12345);
    std::normal_distribution<double> normal;
    for (int i = 0; i < 2000; ++i) {
        Vec3 z(normal(rng), normal(rng), normal(rng));
        if (i % 4 == 0) z.z = -std::abs(z.z) * 1e3;  // many close to -z
        expectOrthonormal(glm::normalize(z));
    }
}

}  // namespace
}  // namespace pbrt
