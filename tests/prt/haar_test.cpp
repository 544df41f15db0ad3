// The orthonormal 2D Haar transform: Parseval, inner products, inverse, the documented layout of
// the coefficients, and largestCoefficients.
#include "prt/haar.h"

#include <cmath>
#include <random>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

namespace pbrt::prt {
namespace {

std::vector<double> randomSquare(int r, std::mt19937_64& rng) {
    std::uniform_real_distribution<double> u(-1, 1);
    std::vector<double> v(static_cast<size_t>(r) * r);
    for (double& x : v) x = u(rng);
    return v;
}

double dot(const std::vector<double>& a, const std::vector<double>& b) {
    double s = 0;
    for (size_t k = 0; k < a.size(); ++k) s += a[k] * b[k];
    return s;
}

TEST(HaarTest, ParsevalInnerProductsAndInverse) {
    std::mt19937_64 rng(3);
    for (int r : {1, 2, 4, 16, 64}) {
        std::vector<double> a = randomSquare(r, rng), b = randomSquare(r, rng);
        const std::vector<double> a0 = a, b0 = b;
        haar2D(a.data(), r);
        haar2D(b.data(), r);
        EXPECT_NEAR(dot(a, a), dot(a0, a0), 1e-12 * dot(a0, a0)) << r;
        EXPECT_NEAR(dot(a, b), dot(a0, b0), 1e-12 * std::sqrt(dot(a0, a0) * dot(b0, b0))) << r;
        inverseHaar2D(a.data(), r);
        for (size_t k = 0; k < a.size(); ++k) ASSERT_NEAR(a[k], a0[k], 1e-13) << r << " " << k;
        // Forward of the inverse too.
        std::vector<double> c = b0;
        inverseHaar2D(c.data(), r);
        haar2D(c.data(), r);
        for (size_t k = 0; k < c.size(); ++k) ASSERT_NEAR(c[k], b0[k], 1e-13);
    }
}

TEST(HaarTest, ConstantHasOnlyTheScalingCoefficient) {
    const int r = 16;
    std::vector<double> v(r * r, 3.0);
    haar2D(v.data(), r);
    EXPECT_NEAR(v[0], 3.0 * r, 1e-12);  // the sum over the square divided by R
    for (size_t k = 1; k < v.size(); ++k) EXPECT_NEAR(v[k], 0.0, 1e-12) << k;
}

// A 2 x 2 square: the documented average / horizontal / vertical / diagonal placement.
TEST(HaarTest, TwoByTwoLayout) {
    // a = (0,0), b = (1,0), c = (0,1), d = (1,1); index j * 2 + i.
    double v[4] = {1, 2, 3, 5};
    haar2D(v, 2);
    EXPECT_DOUBLE_EQ(v[0], 0.5 * (1 + 2 + 3 + 5));
    EXPECT_DOUBLE_EQ(v[1], 0.5 * (1 - 2 + 3 - 5));
    EXPECT_DOUBLE_EQ(v[2], 0.5 * (1 + 2 - 3 - 5));
    EXPECT_DOUBLE_EQ(v[3], 0.5 * (1 - 2 - 3 + 5));
}

// One texel set in a 4 x 4 square: support of the basis functions (a coefficient that is not
// touched by the texel's quadrant stays 0).
TEST(HaarTest, LocalSupport) {
    const int r = 4;
    std::vector<double> v(r * r, 0.0);
    v[0] = 1;  // texel (0, 0)
    haar2D(v.data(), r);
    // Nonzero: the scaling coefficient, the three coarsest details, and the three finest details
    // of the top-left 2 x 2 block (at (2, 0), (0, 2), (2, 2)).
    const int nonzero[] = {0, 1, 4, 5, 2, 8, 10};
    double sum2 = 0;
    for (int k : nonzero) sum2 += v[k] * v[k];
    EXPECT_NEAR(sum2, 1.0, 1e-14);
}

TEST(HaarTest, RejectsResolutionsThatAreNotPowersOfTwo) {
    std::vector<double> v(36);
    EXPECT_THROW(haar2D(v.data(), 6), std::invalid_argument);
    EXPECT_THROW(inverseHaar2D(v.data(), 0), std::invalid_argument);
    EXPECT_THROW(haar2D(v.data(), -4), std::invalid_argument);
}

TEST(HaarTest, LargestCoefficientsOrderAndTies) {
    const std::vector<double> m = {0.5, -3, 2, 3, 0, -0.5, 1};
    EXPECT_EQ(largestCoefficients(m, 3), (std::vector<uint32_t>{1, 3, 2}));
    EXPECT_EQ(largestCoefficients(m, 0), (std::vector<uint32_t>{}));
    const std::vector<uint32_t> all = largestCoefficients(m, 100);
    EXPECT_EQ(all, (std::vector<uint32_t>{1, 3, 2, 6, 0, 5, 4}));
    EXPECT_EQ(largestCoefficients({NAN, 1.0}, 1), (std::vector<uint32_t>{1}));
}

}  // namespace
}  // namespace pbrt::prt
