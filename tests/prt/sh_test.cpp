// Real spherical harmonics: orthonormality (two quadratures), the documented low-order values,
// and the addition theorem up to the highest order (l = 11).
#include "prt/sh.h"

#include <cmath>
#include <random>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

#include "core/hemicube/hemicube.h"
#include "prt_test_util.h"

namespace pbrt::prt {
namespace {

using test::kPi;

TEST(ShTest, CoefficientCountAndRange) {
    EXPECT_EQ(shCoefficientCount(1), 1);
    EXPECT_EQ(shCoefficientCount(3), 9);
    EXPECT_EQ(shCoefficientCount(kMaxShOrder), 144);
    EXPECT_THROW(shCoefficientCount(0), std::invalid_argument);
    EXPECT_THROW(shCoefficientCount(kMaxShOrder + 1), std::invalid_argument);
    double y[1];
    EXPECT_THROW(shEvaluate(0, glm::dvec3(0, 0, 1), y), std::invalid_argument);
}

TEST(ShTest, KnownLowOrderValues) {
    std::mt19937_64 rng(7);
    const double c0 = 1 / (2 * std::sqrt(kPi)), c1 = std::sqrt(3 / (4 * kPi));
    for (int n = 0; n < 20; ++n) {
        const glm::dvec3 d = test::randomDirection(rng);
        double y[9];
        shEvaluate(3, d, y);
        EXPECT_NEAR(y[0], c0, 1e-15);
        EXPECT_NEAR(y[1], c1 * d.y, 1e-15);
        EXPECT_NEAR(y[2], c1 * d.z, 1e-15);
        EXPECT_NEAR(y[3], c1 * d.x, 1e-15);
        // Band 2 in closed form (the usual real-SH table).
        const double c2 = 0.5 * std::sqrt(15 / kPi);
        EXPECT_NEAR(y[4], c2 * d.x * d.y, 1e-14);
        EXPECT_NEAR(y[5], c2 * d.y * d.z, 1e-14);
        EXPECT_NEAR(y[6], 0.25 * std::sqrt(5 / kPi) * (3 * d.z * d.z - 1), 1e-14);
        EXPECT_NEAR(y[7], c2 * d.x * d.z, 1e-14);
        EXPECT_NEAR(y[8], 0.25 * std::sqrt(15 / kPi) * (d.x * d.x - d.y * d.y), 1e-14);
    }
}

TEST(ShTest, LowerOrderIsAPrefixOfHigherOrder) {
    const glm::dvec3 d = glm::normalize(glm::dvec3(0.3, -0.5, 0.8));
    std::vector<double> a(144), b(25);
    shEvaluate(12, d, a.data());
    shEvaluate(5, d, b.data());
    for (int k = 0; k < 25; ++k) EXPECT_EQ(a[k], b[k]) << k;
}

// The cube map's exact texel solid angles at R = 256 as the quadrature (texel-centre directions):
// the Gram matrix of order 6 is the identity within 1e-3.
TEST(ShTest, OrthonormalOnCubeMapQuadrature) {
    const int order = 6, count = order * order, r = 256;
    std::shared_ptr<const HemicubeWeights> weights = sharedHemicubeWeights(r);
    std::vector<double> gram(count * count, 0.0), y(count);
    for (CubeFace face : kAllCubeFaces)
        for (int j = 0; j < r; ++j)
            for (int i = 0; i < r; ++i) {
                const glm::dvec3 d = glm::normalize(texelCenterDirection(face, i, j, r));
                shEvaluate(order, d, y.data());
                const double w = weights->solidAngle(face, i, j);
                for (int a = 0; a < count; ++a)
                    for (int b = a; b < count; ++b) gram[a * count + b] += w * y[a] * y[b];
            }
    double worst = 0;
    for (int a = 0; a < count; ++a)
        for (int b = a; b < count; ++b)
            worst = std::max(worst, std::abs(gram[a * count + b] - (a == b ? 1.0 : 0.0)));
    EXPECT_LT(worst, 1e-3);
}

// A quadrature exact for the products (degree <= 22): the Gram matrix of the highest order is
// the identity to rounding, which also shows that band 11 is evaluated accurately.
TEST(ShTest, OrthonormalToRoundingAtHighestOrder) {
    const int order = kMaxShOrder, count = order * order;
    const std::vector<test::SphereSample> quadrature = test::sphereQuadrature(16);
    std::vector<double> gram(count * count, 0.0), y(count);
    for (const test::SphereSample& s : quadrature) {
        shEvaluate(order, s.direction, y.data());
        for (int a = 0; a < count; ++a)
            for (int b = a; b < count; ++b) gram[a * count + b] += s.weight * y[a] * y[b];
    }
    double worst = 0;
    for (int a = 0; a < count; ++a)
        for (int b = a; b < count; ++b)
            worst = std::max(worst, std::abs(gram[a * count + b] - (a == b ? 1.0 : 0.0)));
    EXPECT_LT(worst, 1e-12);
}

double legendre(int l, double x) {
    double p0 = 1, p1 = x;
    if (l == 0) return 1;
    for (int k = 2; k <= l; ++k) {
        const double p2 = ((2 * k - 1) * x * p1 - (k - 1) * p0) / k;
        p0 = p1;
        p1 = p2;
    }
    return p1;
}

// sum_m Y_lm(a) Y_lm(b) = (2 l + 1) / (4 pi) P_l(a . b), band by band.
TEST(ShTest, AdditionTheorem) {
    std::mt19937_64 rng(11);
    const int order = kMaxShOrder;
    std::vector<double> ya(order * order), yb(order * order);
    for (int n = 0; n < 200; ++n) {
        const glm::dvec3 a = test::randomDirection(rng), b = test::randomDirection(rng);
        shEvaluate(order, a, ya.data());
        shEvaluate(order, b, yb.data());
        for (int l = 0; l < order; ++l) {
            double sum = 0;
            for (int m = -l; m <= l; ++m) sum += ya[l * (l + 1) + m] * yb[l * (l + 1) + m];
            const double expected = (2 * l + 1) / (4 * kPi) * legendre(l, glm::dot(a, b));
            EXPECT_NEAR(sum, expected, 1e-12) << "l " << l;
        }
    }
    // At the poles and on the equator too (sin theta = 0 and z = 0).
    const glm::dvec3 special[] = {{0, 0, 1}, {0, 0, -1}, {1, 0, 0}, {0, -1, 0}};
    for (const glm::dvec3& a : special) {
        shEvaluate(order, a, ya.data());
        for (int l = 0; l < order; ++l) {
            double sum = 0;
            for (int m = -l; m <= l; ++m) sum += ya[l * (l + 1) + m] * ya[l * (l + 1) + m];
            EXPECT_NEAR(sum, (2 * l + 1) / (4 * kPi), 1e-12);
        }
    }
}

}  // namespace
}  // namespace pbrt::prt
