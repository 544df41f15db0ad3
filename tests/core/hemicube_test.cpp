#include "core/hemicube/hemicube.h"

#include <array>
#include <cmath>
#include <functional>
#include <limits>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>
#include <glm/matrix.hpp>

#include "support/references.h"

namespace pbrt {
namespace {

constexpr double kPi = 3.14159265358979323846;
const double kNaN = std::numeric_limits<double>::quiet_NaN();
const double kInf = std::numeric_limits<double>::infinity();

void expectVecNear(const Vec3& a, const Vec3& b, double eps = 1e-12) {
    EXPECT_NEAR(a.x, b.x, eps);
    EXPECT_NEAR(a.y, b.y, eps);
    EXPECT_NEAR(a.z, b.z, eps);
}

// Neumaier summation, independent of the library's.
struct Sum {
    double s = 0, c = 0;
    void add(double v) {
        double t = s + v;
        c += std::abs(s) >= std::abs(v) ? (s - t) + v : (v - t) + s;
        s = t;
    }
    double value() const { return s + c; }
};

bool contains(const std::string& text, const std::string& part) {
    return text.find(part) != std::string::npos;
}

// Gauss-Legendre nodes and weights on [-1, 1], by Newton's iteration on P_n.
struct Quadrature {
    std::vector<double> x, w;
};
Quadrature gaussLegendre(int n) {
    Quadrature q;
    for (int i = 0; i < n; ++i) {
        double z = std::cos(kPi * (i + 0.75) / (n + 0.5)), dp = 1;
        for (int iter = 0; iter < 100; ++iter) {
            double p1 = 1, p2 = 0;
            for (int k = 1; k <= n; ++k) {
                double p3 = p2;
                p2 = p1;
                p1 = ((2 * k - 1) * z * p2 - (k - 1) * p3) / k;
            }
            dp = n * (z * p1 - p2) / (z * z - 1);
            double z1 = z;
            z = z1 - p1 / dp;
            if (std::abs(z - z1) < 1e-16) break;
        }
        q.x.push_back(z);
        q.w.push_back(2 / ((1 - z * z) * dp * dp));
    }
    return q;
}

// Tensor Gauss-Legendre over [x0, x1] x [y0, y1], split into sub x sub cells.
double integrate2d(const std::function<double(double, double)>& f, double x0, double y0, double x1,
                   double y1, int sub = 4, int order = 20) {
    static const Quadrature q = gaussLegendre(order);
    Sum total;
    double hx = (x1 - x0) / sub, hy = (y1 - y0) / sub;
    for (int a = 0; a < sub; ++a)
        for (int b = 0; b < sub; ++b) {
            double cx = x0 + (a + 0.5) * hx, cy = y0 + (b + 0.5) * hy;
            for (size_t u = 0; u < q.x.size(); ++u)
                for (size_t v = 0; v < q.x.size(); ++v)
                    total.add(q.w[u] * q.w[v] * 0.25 * hx * hy *
                              f(cx + 0.5 * hx * q.x[u], cy + 0.5 * hy * q.x[v]));
        }
    return total.value();
}

double cornerCoord(int k, int r) {
    return 2.0 * k / r - 1.0;
}

// ---------------------------------------------------------------------------------------------

TEST(HemicubeFaces, NamesIndicesAndParsing) {
    const char* names[] = {"+X", "-X", "+Y", "-Y", "+Z", "-Z"};
    for (int f = 0; f < kCubeFaceCount; ++f) {
        CubeFace face = kAllCubeFaces[f];
        EXPECT_EQ(cubeFaceIndex(face), f);
        EXPECT_EQ(cubeFaceFromIndex(f), face);
        EXPECT_STREQ(cubeFaceName(face), names[f]);
        EXPECT_EQ(parseCubeFace(names[f]), face);
        EXPECT_EQ(isLocalFace(face), face != CubeFace::NegZ);
    }
    EXPECT_FALSE(cubeFaceFromIndex(-1));
    EXPECT_FALSE(cubeFaceFromIndex(6));
    EXPECT_FALSE(parseCubeFace("+x"));
    EXPECT_FALSE(parseCubeFace(""));
}

TEST(HemicubeFaces, BasisMatchesDirectionsAndIsARotation) {
    for (CubeFace face : kAllCubeFaces) {
        CubeFaceBasis b = cubeFaceBasis(face);
        for (double sc : {-1.0, -0.25, 0.0, 0.5, 1.0})
            for (double tc : {-1.0, 0.0, 0.75})
                expectVecNear(cubeFacePlaneDirection(face, sc, tc),
                              b.forward + sc * b.sAxis + tc * b.tAxis, 0);
        glm::dmat3 view(b.sAxis, b.tAxis, -b.forward);
        EXPECT_EQ(glm::determinant(view), 1.0) << cubeFaceName(face);
        EXPECT_EQ(glm::dot(b.sAxis, b.tAxis), 0.0);
        EXPECT_EQ(glm::dot(b.sAxis, b.forward), 0.0);
    }
}

TEST(HemicubeResolution, Validation) {
    EXPECT_EQ(validateHemicubeResolution(2), "");
    EXPECT_EQ(validateHemicubeResolution(32), "");
    EXPECT_EQ(validateHemicubeResolution(kMaxHemicubeResolution), "");
    EXPECT_TRUE(contains(validateHemicubeResolution(0), "must be positive"));
    EXPECT_TRUE(contains(validateHemicubeResolution(-4), "-4"));
    EXPECT_TRUE(contains(validateHemicubeResolution(7), "7 is odd"));
    EXPECT_TRUE(contains(validateHemicubeResolution(1), "odd"));
    EXPECT_TRUE(contains(validateHemicubeResolution(8194), "too large"));
    EXPECT_TRUE(contains(validateHemicubeResolution(int64_t(1) << 40), "too large"));
    EXPECT_THROW(HemicubeWeights(5), std::invalid_argument);
    EXPECT_THROW(HemicubeWeights(0), std::invalid_argument);
    EXPECT_THROW(sharedHemicubeWeights(-2), std::invalid_argument);
    EXPECT_EQ(localTexelCount(16), 3 * 256);
    EXPECT_EQ(globalTexelCount(16), 6 * 256);
    EXPECT_EQ(texelIndex(3, 2, 16), 35);
}

// ---------------------------------------------------------------------------------------------
// Directions.

TEST(HemicubeDirections, FormulaTable) {
    // The table of the brief at (s, t) = (0, 0), i.e. sc = tc = -1, and at (1, 0.5).
    expectVecNear(cubeFaceDirection(CubeFace::PosX, 0, 0), {1, 1, 1}, 0);
    expectVecNear(cubeFaceDirection(CubeFace::NegX, 0, 0), {-1, 1, -1}, 0);
    expectVecNear(cubeFaceDirection(CubeFace::PosY, 0, 0), {-1, 1, -1}, 0);
    expectVecNear(cubeFaceDirection(CubeFace::NegY, 0, 0), {-1, -1, 1}, 0);
    expectVecNear(cubeFaceDirection(CubeFace::PosZ, 0, 0), {-1, 1, 1}, 0);
    expectVecNear(cubeFaceDirection(CubeFace::NegZ, 0, 0), {1, 1, -1}, 0);
    expectVecNear(cubeFaceDirection(CubeFace::PosX, 1, 0.5), {1, 0, -1}, 0);
    expectVecNear(cubeFaceDirection(CubeFace::NegX, 1, 0.5), {-1, 0, 1}, 0);
    expectVecNear(cubeFaceDirection(CubeFace::PosY, 1, 0.5), {1, 1, 0}, 0);
    expectVecNear(cubeFaceDirection(CubeFace::NegY, 1, 0.5), {1, -1, 0}, 0);
    expectVecNear(cubeFaceDirection(CubeFace::PosZ, 1, 0.5), {1, 0, 1}, 0);
    expectVecNear(cubeFaceDirection(CubeFace::NegZ, 1, 0.5), {-1, 0, -1}, 0);
    // Texel centres at (i + 0.5) / R.
    const int r = 4;
    expectVecNear(texelCenterDirection(CubeFace::PosZ, 0, 0, r), {-0.75, 0.75, 1}, 0);
    expectVecNear(texelCenterDirection(CubeFace::PosZ, 3, 1, r), {0.75, 0.25, 1}, 0);
    expectVecNear(texelCenterDirection(CubeFace::PosX, 1, 2, r),
                  cubeFaceDirection(CubeFace::PosX, 1.5 / r, 2.5 / r), 0);
    EXPECT_EQ(texelCenterCoordinate(3, 8), 3.5 / 8);
}

TEST(HemicubeDirections, TexelCentresSelectTheirFaceAsGlDoes) {
    // The largest |component| picks the face, strictly, with the face's sign.
    for (int r : {2, 16, 30}) {
        for (CubeFace face : kAllCubeFaces) {
            int axis = cubeFaceIndex(face) / 2;
            double sign = cubeFaceIndex(face) % 2 == 0 ? 1 : -1;
            for (int j = 0; j < r; ++j)
                for (int i = 0; i < r; ++i) {
                    Vec3 d = texelCenterDirection(face, i, j, r);
                    EXPECT_EQ(d[axis], sign);
                    for (int other = 0; other < 3; ++other) {
                        if (other != axis) {
                            EXPECT_LT(std::abs(d[other]), 1.0);
                        }
                    }
                }
        }
    }
}

TEST(HemicubeDirections, RoundTripEveryTexel) {
    const int r = 16;
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> scale(1e-3, 1e3);
    for (CubeFace face : kAllCubeFaces)
        for (int j = 0; j < r; ++j)
            for (int i = 0; i < r; ++i) {
                Vec3 d = texelCenterDirection(face, i, j, r);
                for (Vec3 v : {d, glm::normalize(d), d * scale(rng), d * 1e-300, d * 1e300}) {
                    std::optional<CubeTexel> texel = directionToTexel(v, r);
                    ASSERT_TRUE(texel);
                    EXPECT_EQ(texel->face, face);
                    EXPECT_EQ(texel->i, i);
                    EXPECT_EQ(texel->j, j);
                }
                std::optional<CubeFaceCoord> c = directionToCubeFace(d);
                ASSERT_TRUE(c);
                EXPECT_NEAR(c->s, (i + 0.5) / r, 1e-15);
                EXPECT_NEAR(c->t, (j + 0.5) / r, 1e-15);
            }
    // Continuous coordinates, strictly inside the face.
    std::uniform_real_distribution<double> u(0.001, 0.999);
    for (CubeFace face : kAllCubeFaces)
        for (int n = 0; n < 200; ++n) {
            double s = u(rng), t = u(rng);
            std::optional<CubeFaceCoord> c =
                directionToCubeFace(glm::normalize(cubeFaceDirection(face, s, t)));
            ASSERT_TRUE(c);
            EXPECT_EQ(c->face, face);
            EXPECT_NEAR(c->s, s, 1e-14);
            EXPECT_NEAR(c->t, t, 1e-14);
        }
}

TEST(HemicubeDirections, RandomDirectionsLandOnTheMajorAxisFace) {
    std::mt19937 rng(11);
    std::normal_distribution<double> g;
    for (int n = 0; n < 2000; ++n) {
        Vec3 d(g(rng), g(rng), g(rng));
        std::optional<CubeFaceCoord> c = directionToCubeFace(d);
        ASSERT_TRUE(c);
        Vec3 back = cubeFaceDirection(c->face, c->s, c->t);
        // The same direction: parallel and in the same sense.
        expectVecNear(glm::normalize(back), glm::normalize(d), 1e-14);
        Vec3 a = glm::abs(d);
        int axis = a.x >= a.y && a.x >= a.z ? 0 : (a.y >= a.z ? 1 : 2);
        EXPECT_EQ(cubeFaceIndex(c->face), 2 * axis + (d[axis] > 0 ? 0 : 1));
    }
}

TEST(HemicubeDirections, TiesAndInvalidInput) {
    auto faceOf = [](const Vec3& d) { return directionToCubeFace(d)->face; };
    // Ties: x over y over z.
    EXPECT_EQ(faceOf({1, 1, 0}), CubeFace::PosX);
    EXPECT_EQ(faceOf({-1, 1, 1}), CubeFace::NegX);
    EXPECT_EQ(faceOf({1, 1, 1}), CubeFace::PosX);
    EXPECT_EQ(faceOf({0, 1, 1}), CubeFace::PosY);
    EXPECT_EQ(faceOf({0, -1, 1}), CubeFace::NegY);
    EXPECT_EQ(faceOf({0.5, -1, -1}), CubeFace::NegY);
    EXPECT_EQ(faceOf({-0.0, 0.0, 1}), CubeFace::PosZ);
    EXPECT_EQ(faceOf({-0.0, -0.0, -1}), CubeFace::NegZ);
    // On an edge the coordinate is exactly 0 or 1 and the texel clamps into the face.
    std::optional<CubeFaceCoord> c = directionToCubeFace({1, 1, 0});
    EXPECT_EQ(c->s, 0.5);
    EXPECT_EQ(c->t, 0.0);
    std::optional<CubeTexel> texel = directionToTexel({1, -1, -1}, 8);  // s = t = 1
    EXPECT_EQ(texel->face, CubeFace::PosX);
    EXPECT_EQ(texel->i, 7);
    EXPECT_EQ(texel->j, 7);
    // Nothing for a zero or non-finite direction, or a bad resolution.
    EXPECT_FALSE(directionToCubeFace({0, 0, 0}));
    EXPECT_FALSE(directionToCubeFace({-0.0, 0, -0.0}));
    EXPECT_FALSE(directionToCubeFace({kNaN, 0, 1}));
    EXPECT_FALSE(directionToCubeFace({0, kInf, 1}));
    EXPECT_FALSE(directionToTexel({0, 0, 1}, 0));
    // Denormal directions still work.
    EXPECT_EQ(faceOf({0, 0, 4.9e-324}), CubeFace::PosZ);
}

// ---------------------------------------------------------------------------------------------
// Horizon.

TEST(HemicubeHorizon, RangesFollowFromTheDirections) {
    for (int r : {2, 4, 16, 64}) {
        int64_t above = 0;
        for (CubeFace face : kAllCubeFaces) {
            TexelRange range = localTexelRange(face, r);
            for (int j = 0; j < r; ++j)
                for (int i = 0; i < r; ++i) {
                    bool up = aboveHorizon(face, i, j, r);
                    EXPECT_EQ(up, range.contains(i, j));
                    double zc = texelCenterDirection(face, i, j, r).z;
                    // The four corners: a texel never straddles the horizon.
                    double zmin = kInf, zmax = -kInf;
                    for (int a = 0; a <= 1; ++a)
                        for (int b = 0; b <= 1; ++b) {
                            double z = cubeFacePlaneDirection(face, cornerCoord(i + a, r),
                                                              cornerCoord(j + b, r))
                                           .z;
                            zmin = std::min(zmin, z), zmax = std::max(zmax, z);
                        }
                    if (up) {
                        ++above;
                        EXPECT_GT(zc, 0);
                        EXPECT_GE(zmin, 0);
                    } else {
                        EXPECT_LT(zc, 0);
                        EXPECT_LE(zmax, 0);
                    }
                }
        }
        EXPECT_EQ(above, localTexelCount(r));
        // The ranges as the brief states them.
        int h = r / 2;
        for (int j = 0; j < r; ++j)
            for (int i = 0; i < r; ++i) {
                EXPECT_EQ(aboveHorizon(CubeFace::PosX, i, j, r), i < h);
                EXPECT_EQ(aboveHorizon(CubeFace::NegX, i, j, r), i >= h);
                EXPECT_EQ(aboveHorizon(CubeFace::PosY, i, j, r), j >= h);
                EXPECT_EQ(aboveHorizon(CubeFace::NegY, i, j, r), j < h);
                EXPECT_TRUE(aboveHorizon(CubeFace::PosZ, i, j, r));
                EXPECT_FALSE(aboveHorizon(CubeFace::NegZ, i, j, r));
            }
        EXPECT_TRUE(localTexelRange(CubeFace::NegZ, r).empty());
        EXPECT_EQ(localTexelRange(CubeFace::PosX, r).count(), r * r / 2);
        EXPECT_EQ(fullTexelRange(r).count(), r * r);
    }
    EXPECT_FALSE(aboveHorizon(CubeFace::PosZ, -1, 0, 8));
    EXPECT_FALSE(aboveHorizon(CubeFace::PosZ, 0, 8, 8));
}

TEST(HemicubeHorizon, UpperHemisphereDirectionsLandAboveTheHorizon) {
    std::mt19937 rng(3);
    std::normal_distribution<double> g;
    for (int n = 0; n < 5000; ++n) {
        Vec3 d(g(rng), g(rng), g(rng));
        std::optional<CubeTexel> t = directionToTexel(d, 32);
        ASSERT_TRUE(t);
        EXPECT_EQ(aboveHorizon(t->face, t->i, t->j, 32), d.z > 0)
            << d.x << " " << d.y << " " << d.z;
    }
}

// ---------------------------------------------------------------------------------------------
// Weights.

class HemicubeWeightsSums : public ::testing::TestWithParam<int> {};

TEST_P(HemicubeWeightsSums, TotalsAreExact) {
    const int r = GetParam();
    HemicubeWeights w(r);
    EXPECT_EQ(w.resolution(), r);
    Sum all, local, cosine;
    for (CubeFace face : kAllCubeFaces) {
        Sum faceSolid, faceCos;
        const std::vector<double>& sa = w.solidAngles(face);
        const std::vector<double>& cw = w.cosineWeights(face);
        ASSERT_EQ(sa.size(), size_t(r) * r);
        ASSERT_EQ(cw.size(), size_t(r) * r);
        for (int j = 0; j < r; ++j)
            for (int i = 0; i < r; ++i) {
                size_t index = size_t(texelIndex(i, j, r));
                ASSERT_GT(sa[index], 0);
                ASSERT_EQ(w.solidAngle(face, i, j), sa[index]);
                ASSERT_EQ(w.cosineWeight(face, i, j), cw[index]);
                all.add(sa[index]);
                faceSolid.add(sa[index]);
                if (aboveHorizon(face, i, j, r)) {
                    ASSERT_GT(cw[index], 0);
                    ASSERT_EQ(w.localSolidAngle(face, i, j), sa[index]);
                    local.add(sa[index]);
                } else {
                    ASSERT_EQ(cw[index], 0);
                    ASSERT_EQ(w.localSolidAngle(face, i, j), 0);
                }
                cosine.add(cw[index]);
                faceCos.add(cw[index]);
            }
        EXPECT_NEAR(faceSolid.value(), 4 * kPi / 6, 1e-12);
        EXPECT_NEAR(w.faceSolidAngle(face), 4 * kPi / 6, 1e-12);
        EXPECT_NEAR(w.faceCosineWeight(face), faceCos.value(), 1e-14);
        // Closed forms of each face (docs/hemicube.md).
        double top = 2 * std::sqrt(2.0) * std::atan(1 / std::sqrt(2.0)) / kPi;
        double expectCos =
            face == CubeFace::PosZ ? top : (face == CubeFace::NegZ ? 0 : (1 - top) / 4);
        EXPECT_NEAR(faceCos.value(), expectCos, 1e-12) << cubeFaceName(face);
        double expectLocal =
            face == CubeFace::PosZ ? 2 * kPi / 3 : (face == CubeFace::NegZ ? 0 : kPi / 3);
        EXPECT_NEAR(w.faceLocalSolidAngle(face), expectLocal, 1e-12);
    }
    EXPECT_NEAR(all.value(), 4 * kPi, 1e-12);
    EXPECT_NEAR(local.value(), 2 * kPi, 1e-12);
    EXPECT_NEAR(cosine.value(), 1.0, 1e-12);
}

INSTANTIATE_TEST_SUITE_P(HemicubeResolutions, HemicubeWeightsSums,
                         ::testing::Values(2, 8, 64, 512));

TEST(HemicubeWeights, TablesEqualTheFreeFunctions) {
    for (int r : {2, 6, 32}) {
        HemicubeWeights w(r);
        for (CubeFace face : kAllCubeFaces)
            for (int j = 0; j < r; ++j)
                for (int i = 0; i < r; ++i) {
                    EXPECT_DOUBLE_EQ(w.solidAngle(face, i, j), texelSolidAngle(i, j, r));
                    EXPECT_DOUBLE_EQ(w.cosineWeight(face, i, j), texelCosineWeight(face, i, j, r));
                }
    }
}

TEST(HemicubeWeights, Symmetries) {
    for (int r : {4, 8, 64}) {
        HemicubeWeights w(r);
        const double eps = 1e-15;
        auto sa = [&](int i, int j) { return w.solidAngle(CubeFace::PosZ, i, j); };
        auto cw = [&](CubeFace f, int i, int j) { return w.cosineWeight(f, i, j); };
        for (int j = 0; j < r; ++j)
            for (int i = 0; i < r; ++i) {
                int mi = r - 1 - i, mj = r - 1 - j;
                EXPECT_NEAR(sa(i, j), sa(mi, j), eps);
                EXPECT_NEAR(sa(i, j), sa(i, mj), eps);
                EXPECT_NEAR(sa(i, j), sa(j, i), eps);
                for (CubeFace f : kAllCubeFaces) EXPECT_EQ(w.solidAngle(f, i, j), sa(i, j));
                // Top face: the same eight-fold symmetry.
                EXPECT_NEAR(cw(CubeFace::PosZ, i, j), cw(CubeFace::PosZ, mi, j), eps);
                EXPECT_NEAR(cw(CubeFace::PosZ, i, j), cw(CubeFace::PosZ, i, mj), eps);
                EXPECT_NEAR(cw(CubeFace::PosZ, i, j), cw(CubeFace::PosZ, j, i), eps);
                // +X mirrors -X in s; +Y mirrors -Y in t; each side is symmetric across its
                // other axis; a quarter turn about z takes +X texel (i, j) to +Y texel
                // (j, R-1-i).
                EXPECT_NEAR(cw(CubeFace::PosX, i, j), cw(CubeFace::NegX, mi, j), eps);
                EXPECT_NEAR(cw(CubeFace::PosY, i, j), cw(CubeFace::NegY, i, mj), eps);
                EXPECT_NEAR(cw(CubeFace::PosX, i, j), cw(CubeFace::PosX, i, mj), eps);
                EXPECT_NEAR(cw(CubeFace::PosY, i, j), cw(CubeFace::PosY, mi, j), eps);
                EXPECT_NEAR(cw(CubeFace::PosX, i, j), cw(CubeFace::PosY, j, mi), eps);
                EXPECT_EQ(cw(CubeFace::NegZ, i, j), 0);
            }
        // Weights grow towards the face centre (solid angle) and towards +z (cosine).
        EXPECT_GT(sa(r / 2, r / 2), sa(0, 0));
        EXPECT_GT(cw(CubeFace::PosX, 0, r / 2), cw(CubeFace::PosX, r / 2 - 1, r / 2));
    }
}

TEST(HemicubeWeights, SolidAnglesMatchNumericalIntegration) {
    auto density = [](double x, double y) { return std::pow(1 + x * x + y * y, -1.5); };
    for (int r : {2, 8, 64, 512}) {
        const int texels[][2] = {{0, 0}, {r / 2, r / 2}, {r - 1, r / 2 - 1}, {r / 3, r - 1}};
        for (const auto& t : texels) {
            int i = t[0], j = t[1];
            double numeric = integrate2d(density, cornerCoord(i, r), cornerCoord(j, r),
                                         cornerCoord(i + 1, r), cornerCoord(j + 1, r));
            double exact = texelSolidAngle(i, j, r);
            EXPECT_NEAR(exact, numeric, 1e-9 * numeric) << "R " << r << " texel " << i << " " << j;
        }
    }
    // Whole-face integrals on their own: 4 pi / 6 sr.
    EXPECT_NEAR(planeRectSolidAngle(-1, -1, 1, 1), 2 * kPi / 3, 1e-15);
    EXPECT_NEAR(integrate2d(density, -1, -1, 1, 1, 8), 2 * kPi / 3, 1e-13);
    // An off-centre rectangle.
    EXPECT_NEAR(planeRectSolidAngle(0.1, -0.7, 0.4, 0.2), integrate2d(density, 0.1, -0.7, 0.4, 0.2),
                1e-13);
}

TEST(HemicubeWeights, CosineWeightsMatchNumericalIntegration) {
    // Independent of the closed forms and of the per-face axis bookkeeping: integrate
    // max(0, unit direction . z) over the texel in face coordinates, straight from the
    // direction formula.
    for (int r : {2, 8, 64, 512}) {
        for (CubeFace face : kAllCubeFaces) {
            auto density = [face](double x, double y) {
                Vec3 d = cubeFacePlaneDirection(face, x, y);
                double cosine = std::max(0.0, d.z / glm::length(d));
                return cosine * std::pow(1 + x * x + y * y, -1.5) / kPi;
            };
            const int texels[][2] = {{0, 0},         {r / 2, r / 2}, {r - 1, r / 2 - 1},
                                     {r / 2 - 1, 0}, {0, r - 1},     {r / 3, (2 * r) / 3}};
            for (const auto& t : texels) {
                int i = t[0], j = t[1];
                double numeric = integrate2d(density, cornerCoord(i, r), cornerCoord(j, r),
                                             cornerCoord(i + 1, r), cornerCoord(j + 1, r));
                double exact = texelCosineWeight(face, i, j, r);
                if (aboveHorizon(face, i, j, r)) {
                    EXPECT_NEAR(exact, numeric, 1e-9 * numeric)
                        << cubeFaceName(face) << " R " << r << " texel " << i << " " << j;
                } else {
                    EXPECT_EQ(exact, 0);
                    EXPECT_EQ(numeric, 0);
                }
            }
        }
    }
    // The antiderivatives on whole faces: top 2 sqrt2 atan(1/sqrt2), each side half
    // pi/4 - atan(1/sqrt2)/sqrt2; together pi.
    double top = planeRectCosineIntegral(-1, -1, 1, 1);
    double side = sidePlaneRectCosineIntegral(0, -1, 1, 1);
    EXPECT_NEAR(top, 2 * std::sqrt(2.0) * std::atan(1 / std::sqrt(2.0)), 1e-15);
    EXPECT_NEAR(side, kPi / 4 - std::atan(1 / std::sqrt(2.0)) / std::sqrt(2.0), 1e-15);
    EXPECT_NEAR(top + 4 * side, kPi, 1e-15);
    EXPECT_NEAR(sidePlaneRectCosineIntegral(-1, -1, 0, 1), -side, 1e-15);
    auto topDensity = [](double x, double y) { return std::pow(1 + x * x + y * y, -2.0); };
    auto sideDensity = [](double u, double a) { return u * std::pow(1 + u * u + a * a, -2.0); };
    EXPECT_NEAR(planeRectCosineIntegral(-0.3, 0.2, 0.9, 0.5),
                integrate2d(topDensity, -0.3, 0.2, 0.9, 0.5), 1e-14);
    EXPECT_NEAR(sidePlaneRectCosineIntegral(0.1, -0.6, 0.8, 0.3),
                integrate2d(sideDensity, 0.1, -0.6, 0.8, 0.3), 1e-14);
}

TEST(HemicubeWeights, SharedTablesAreReusedAndThreadSafe) {
    std::shared_ptr<const HemicubeWeights> a = sharedHemicubeWeights(32);
    std::shared_ptr<const HemicubeWeights> b = sharedHemicubeWeights(32);
    EXPECT_EQ(a.get(), b.get());
    EXPECT_NE(a.get(), sharedHemicubeWeights(16).get());
    std::vector<double> sums(4, 0.0);
    std::vector<std::thread> threads;
    threads.reserve(4);
    for (int t = 0; t < 4; ++t)
        threads.emplace_back([t, &sums] {
            std::shared_ptr<const HemicubeWeights> w = sharedHemicubeWeights(64);
            Sum s;
            for (CubeFace face : kAllCubeFaces)
                for (double v : w->cosineWeights(face)) s.add(v);
            sums[t] = s.value();
        });
    for (std::thread& t : threads) t.join();
    for (double s : sums) EXPECT_NEAR(s, 1.0, 1e-13);
}

// ---------------------------------------------------------------------------------------------
// Frames.

void expectOrthonormalRightHanded(const HemicubeFrame& f) {
    EXPECT_NEAR(glm::length(f.x), 1, 1e-15);
    EXPECT_NEAR(glm::length(f.y), 1, 1e-15);
    EXPECT_NEAR(glm::length(f.z), 1, 1e-15);
    EXPECT_NEAR(glm::dot(f.x, f.y), 0, 1e-15);
    EXPECT_NEAR(glm::dot(f.x, f.z), 0, 1e-15);
    EXPECT_NEAR(glm::dot(f.y, f.z), 0, 1e-15);
    expectVecNear(glm::cross(f.x, f.y), f.z, 1e-15);
}

TEST(HemicubeFrame, FromViewIsPbrtsCameraFrame) {
    std::optional<HemicubeFrame> f = HemicubeFrame::fromView({0, 0, 0}, {0, 0, 1}, {0, 1, 0});
    ASSERT_TRUE(f);
    expectVecNear(f->x, {1, 0, 0}, 0);
    expectVecNear(f->y, {0, 1, 0}, 0);
    expectVecNear(f->z, {0, 0, 1}, 0);
    EXPECT_TRUE(f->local);

    std::mt19937 rng(5);
    std::normal_distribution<double> g;
    for (int n = 0; n < 100; ++n) {
        Vec3 eye(g(rng), g(rng), g(rng)), view(g(rng), g(rng), g(rng)), up(g(rng), g(rng), g(rng));
        std::optional<HemicubeFrame> frame = HemicubeFrame::fromView(eye, view, up);
        ASSERT_TRUE(frame);
        expectOrthonormalRightHanded(*frame);
        Mat4 worldToCamera;
        ASSERT_TRUE(lookAtMatrix(eye, eye + view, up, &worldToCamera));
        Mat4 cameraToWorld = glm::inverse(worldToCamera);
        Mat4 m = frame->frameToWorld();
        for (int c = 0; c < 4; ++c)
            for (int r = 0; r < 4; ++r) EXPECT_NEAR(m[c][r], cameraToWorld[c][r], 1e-12);
        // Camera space == hemicube frame: the +Z texel centre maps like a camera-space vector.
        Vec3 d = texelCenterDirection(CubeFace::PosZ, 3, 1, 8);
        expectVecNear(frame->texelDirection(CubeFace::PosZ, 3, 1, 8),
                      glm::normalize(transformVector(cameraToWorld, d)), 1e-12);
        expectVecNear(frame->toFrame(frame->toWorld(d)), d, 1e-12);
        EXPECT_GT(glm::dot(frame->texelDirection(CubeFace::PosZ, 4, 4, 8), view), 0);
    }
    // Scale of view and up does not matter, even at the ends of the double range.
    std::optional<HemicubeFrame> big =
        HemicubeFrame::fromView({0, 0, 0}, {1e300, 1e300, 0}, {0, 0, 1e-300});
    ASSERT_TRUE(big);
    expectOrthonormalRightHanded(*big);
    expectVecNear(big->z, glm::normalize(Vec3(1, 1, 0)), 1e-15);
}

TEST(HemicubeFrame, ErrorsAndFallbacks) {
    std::string error;
    auto failsWith = [&](const Vec3& p, const Vec3& v, const Vec3& u, const std::string& part) {
        error.clear();
        EXPECT_FALSE(HemicubeFrame::fromView(p, v, u, &error)) << part;
        EXPECT_TRUE(contains(error, part)) << error;
        EXPECT_EQ(validateHemicubeFrame(p, v, u), error);
    };
    failsWith({0, 0, 0}, {0, 0, 0}, {0, 1, 0}, "view direction is zero");
    failsWith({0, 0, 0}, {kNaN, 0, 1}, {0, 1, 0}, "view direction (nan, 0, 1) is not finite");
    failsWith({0, 0, 0}, {0, kInf, 1}, {0, 1, 0}, "is not finite");
    failsWith({kInf, 0, 0}, {0, 0, 1}, {0, 1, 0}, "position (inf, 0, 0) is not finite");
    failsWith({0, kNaN, 0}, {0, 0, 1}, {0, 1, 0}, "position");
    failsWith({0, 0, 0}, {0, 0, 1}, {0, 0, 0}, "up vector is zero");
    failsWith({0, 0, 0}, {0, 0, 1}, {0, kNaN, 0}, "up vector (0, nan, 0) is not finite");
    failsWith({0, 0, 0}, {0, 0, 1}, {0, 0, 2}, "up vector (0, 0, 2) is parallel to the view");
    failsWith({0, 0, 0}, {0, 0, 1}, {0, 0, -3}, "parallel");
    failsWith({0, 0, 0}, {1, 1, 0}, {2, 2, 0}, "parallel");
    EXPECT_EQ(validateHemicubeFrame({0, 0, 0}, {0, 0, 1}, {0, 1, 0}), "");
    // Same verdict as lookAtMatrix on up parallel to view.
    Mat4 m;
    EXPECT_FALSE(lookAtMatrix({0, 0, 0}, {1, 1, 0}, {2, 2, 0}, &m));

    // The fallback: an orthonormal basis from the normal alone.
    bool fallback = false;
    std::optional<HemicubeFrame> f =
        HemicubeFrame::fromViewOrNormal({1, 2, 3}, {0, 0, 5}, {0, 0, 1}, &error, &fallback);
    ASSERT_TRUE(f);
    EXPECT_TRUE(fallback);
    expectOrthonormalRightHanded(*f);
    expectVecNear(f->z, {0, 0, 1}, 0);
    expectVecNear(f->origin, {1, 2, 3}, 0);
    for (const Vec3& up : {Vec3(0, 0, 0), Vec3(kNaN, 0, 0), Vec3(0, 0, -1)}) {
        ASSERT_TRUE(HemicubeFrame::fromViewOrNormal({0, 0, 0}, {0, 0, 1}, up, &error, &fallback));
        EXPECT_TRUE(fallback);
    }
    ASSERT_TRUE(
        HemicubeFrame::fromViewOrNormal({0, 0, 0}, {0, 0, 1}, {0, 1, 0}, &error, &fallback));
    EXPECT_FALSE(fallback);
    EXPECT_FALSE(HemicubeFrame::fromViewOrNormal({0, 0, 0}, {0, 0, 0}, {0, 1, 0}, &error));
    EXPECT_TRUE(contains(error, "view direction is zero"));
    EXPECT_FALSE(HemicubeFrame::fromViewOrNormal({kNaN, 0, 0}, {0, 0, 1}, {0, 1, 0}, &error));
    EXPECT_TRUE(contains(error, "position"));

    // fromNormal for every kind of normal, including the poles and extreme magnitudes.
    std::mt19937 rng(9);
    std::normal_distribution<double> g;
    std::vector<Vec3> normals = {{0, 0, 1},           {0, 0, -1},     {1, 0, 0},
                                 {0, -1, 0},          {0, 0, 1e-320}, {-1e308, 1e308, 0},
                                 {1e-300, 0, -1e-300}};
    for (int n = 0; n < 50; ++n) normals.push_back({g(rng), g(rng), g(rng)});
    for (const Vec3& n : normals) {
        std::optional<HemicubeFrame> frame = HemicubeFrame::fromNormal({0, 0, 0}, n, &error);
        ASSERT_TRUE(frame) << error;
        expectOrthonormalRightHanded(*frame);
        EXPECT_GT(glm::dot(frame->z, n), 0);
        for (CubeFace face : kAllCubeFaces)
            for (int j = 0; j < 4; ++j)
                for (int i = 0; i < 4; ++i) {
                    Vec3 d = frame->texelDirection(face, i, j, 4);
                    EXPECT_NEAR(glm::length(d), 1, 1e-15);
                    EXPECT_EQ(glm::dot(d, frame->z) > 0, aboveHorizon(face, i, j, 4));
                }
    }
    EXPECT_FALSE(HemicubeFrame::fromNormal({0, 0, 0}, {0, 0, 0}, &error));
    EXPECT_TRUE(contains(error, "normal is zero"));
    EXPECT_FALSE(HemicubeFrame::fromNormal({0, 0, 0}, {0, kInf, 0}, &error));
    EXPECT_TRUE(contains(error, "normal (0, inf, 0) is not finite"));

    std::optional<HemicubeFrame> world = HemicubeFrame::global({4, 5, 6});
    ASSERT_TRUE(world);
    EXPECT_FALSE(world->local);
    expectVecNear(world->texelDirection(CubeFace::NegY, 1, 1, 2),
                  glm::normalize(Vec3(0.5, -1, -0.5)), 1e-16);
    expectVecNear(Vec3(world->frameToWorld()[3]), Vec3(4, 5, 6), 0);
    EXPECT_FALSE(HemicubeFrame::global({0, 0, kNaN}, &error));
    EXPECT_TRUE(contains(error, "position"));
}

// ---------------------------------------------------------------------------------------------
// Closed-form references against numerical integration of real ray tests.

using Occluded = std::function<bool(const Vec3& direction)>;  // local-frame unit direction

// Both fractions from a hemicube of resolution R with the exact weights.
reference::UnoccludedFraction hemicubeFractions(const Occluded& blocked, int r,
                                                const HemicubeFrame& frame = HemicubeFrame{}) {
    std::shared_ptr<const HemicubeWeights> w = sharedHemicubeWeights(r);
    Sum cosine, solid;
    for (CubeFace face : kAllCubeFaces) {
        TexelRange range = localTexelRange(face, r);
        for (int j = range.j0; j < range.j1; ++j)
            for (int i = range.i0; i < range.i1; ++i) {
                if (blocked(frame.texelDirection(face, i, j, r))) continue;
                cosine.add(w->cosineWeight(face, i, j));
                solid.add(w->localSolidAngle(face, i, j));
            }
    }
    return {cosine.value(), solid.value() / (2 * kPi)};
}

// Both fractions of the directions `blocked` leaves open, bracketed: cells are split in four
// while their 3x3 probes (corners, edge midpoints, centre) disagree, to a fixed depth; a cell
// whose probes agree counts as wholly open or wholly blocked, and the cells still mixed at the
// last level make the width of the bracket. That is exact for these occluders when every
// boundary that crosses a cell moves one of its probes: their boundaries are cones and planes
// through the vertex, which curve on scales far above the finest cells (below 1e-4 rad). So the
// closed forms are held to a width the test derives, not to a tolerance fitted to its output.
struct Bracket {
    Sum cosineOpen, solidOpen, cosineMixed, solidMixed;
    double cosineLow() const { return cosineOpen.value(); }
    double cosineHigh() const { return cosineOpen.value() + cosineMixed.value(); }
    double solidLow() const { return solidOpen.value(); }
    double solidHigh() const { return solidOpen.value() + solidMixed.value(); }
};

template <class Cell>
void refine(const Cell& cell, const Occluded& blocked, int depth, Bracket* b) {
    int blockedProbes = 0;
    for (double u : {0.0, 0.5, 1.0})
        for (double v : {0.0, 0.5, 1.0}) blockedProbes += blocked(cell.probe(u, v)) ? 1 : 0;
    if (blockedProbes == 9) return;
    if (blockedProbes == 0) {
        b->cosineOpen.add(cell.cosine());
        b->solidOpen.add(cell.solid());
        return;
    }
    if (depth == 0) {
        b->cosineMixed.add(cell.cosine());
        b->solidMixed.add(cell.solid());
        return;
    }
    for (const Cell& child : cell.children()) refine(child, blocked, depth - 1, b);
}

// A texel (i, j) of an R x R face, R even so that the horizon is a texel edge: the exact weights
// of the library's closed forms at any resolution, the children the texels of resolution 2R.
struct HemicubeCell {
    const HemicubeFrame* frame;
    CubeFace face;
    int i, j, r;
    Vec3 probe(double u, double v) const {
        return glm::normalize(frame->toWorld(cubeFaceDirection(face, (i + u) / r, (j + v) / r)));
    }
    double cosine() const { return texelCosineWeight(face, i, j, r); }
    double solid() const { return texelSolidAngle(i, j, r) / (2 * kPi); }
    std::array<HemicubeCell, 4> children() const {
        return {HemicubeCell{frame, face, 2 * i, 2 * j, 2 * r},
                HemicubeCell{frame, face, 2 * i + 1, 2 * j, 2 * r},
                HemicubeCell{frame, face, 2 * i, 2 * j + 1, 2 * r},
                HemicubeCell{frame, face, 2 * i + 1, 2 * j + 1, 2 * r}};
    }
};

// A cell [theta0, theta1] x [phi0, phi1] of the hemisphere about the frame's z, with its weights
// in closed form: cosine (sin^2 theta1 - sin^2 theta0) / 2 * dphi / pi, solid angle
// (cos theta0 - cos theta1) * dphi / (2 pi). Independent of the hemicube's geometry.
struct SphericalCell {
    const HemicubeFrame* frame;
    double t0, t1, p0, p1;
    Vec3 probe(double u, double v) const {
        const double t = t0 + u * (t1 - t0), p = p0 + v * (p1 - p0);
        return frame->toWorld({std::sin(t) * std::cos(p), std::sin(t) * std::sin(p), std::cos(t)});
    }
    double cosine() const {
        return (std::sin(t1) * std::sin(t1) - std::sin(t0) * std::sin(t0)) / 2 * (p1 - p0) / kPi;
    }
    double solid() const { return (std::cos(t0) - std::cos(t1)) * (p1 - p0) / (2 * kPi); }
    std::array<SphericalCell, 4> children() const {
        const double tm = (t0 + t1) / 2, pm = (p0 + p1) / 2;
        return {SphericalCell{frame, t0, tm, p0, pm}, SphericalCell{frame, tm, t1, p0, pm},
                SphericalCell{frame, t0, tm, pm, p1}, SphericalCell{frame, tm, t1, pm, p1}};
    }
};

constexpr int kBracketDepth = 10;

Bracket hemicubeBracket(const Occluded& blocked, const HemicubeFrame& frame) {
    Bracket b;
    const int r = 16;
    for (CubeFace face : kAllCubeFaces) {
        TexelRange range = localTexelRange(face, r);
        for (int j = range.j0; j < range.j1; ++j)
            for (int i = range.i0; i < range.i1; ++i)
                refine(HemicubeCell{&frame, face, i, j, r}, blocked, kBracketDepth, &b);
    }
    return b;
}

Bracket sphericalBracket(const Occluded& blocked, const HemicubeFrame& frame) {
    Bracket b;
    const int thetaSteps = 16, phiSteps = 64;
    for (int a = 0; a < thetaSteps; ++a)
        for (int c = 0; c < phiSteps; ++c)
            refine(
                SphericalCell{&frame, (kPi / 2) * a / thetaSteps, (kPi / 2) * (a + 1) / thetaSteps,
                              2 * kPi * c / phiSteps, 2 * kPi * (c + 1) / phiSteps},
                blocked, kBracketDepth, &b);
    return b;
}

// The bracket holds the closed form (up to the rounding of the sums) and is narrow, so that a
// closed form wrong by more than 2e-4 fails (the midpoint rule at R = 256 this replaces allowed
// 3e-3, a margin fitted to its own output).
constexpr double kSumRounding = 1e-12;
constexpr double kMaxBracketWidth = 2e-4;  // widest: about 1.4e-4 (the 30-degree groove)

void expectInside(const Bracket& b, const reference::UnoccludedFraction& want,
                  const std::string& what) {
    EXPECT_GE(want.cosineWeighted, b.cosineLow() - kSumRounding) << what << " (cosine-weighted)";
    EXPECT_LE(want.cosineWeighted, b.cosineHigh() + kSumRounding) << what << " (cosine-weighted)";
    EXPECT_GE(want.unweighted, b.solidLow() - kSumRounding) << what << " (unweighted)";
    EXPECT_LE(want.unweighted, b.solidHigh() + kSumRounding) << what << " (unweighted)";
    EXPECT_LT(b.cosineHigh() - b.cosineLow(), kMaxBracketWidth) << what;
    EXPECT_LT(b.solidHigh() - b.solidLow(), kMaxBracketWidth) << what;
}

void checkReference(const Occluded& blocked, const reference::UnoccludedFraction& want,
                    const std::string& what, const HemicubeFrame& frame = HemicubeFrame{}) {
    expectInside(hemicubeBracket(blocked, frame), want, what + " via hemicube cells");
    expectInside(sphericalBracket(blocked, frame), want, what + " via spherical cells");
}

TEST(HemicubeReferences, CoaxialDisk) {
    for (double r : {0.5, 1.0, 3.0}) {
        double h = 1.0;
        auto blocked = [=](const Vec3& d) {
            if (d.z <= 0) return false;
            double t = h / d.z;
            return (t * d.x) * (t * d.x) + (t * d.y) * (t * d.y) < r * r;
        };
        reference::UnoccludedFraction want = reference::coaxialDisk(r, h);
        EXPECT_NEAR(1 - want.cosineWeighted, r * r / (h * h + r * r), 1e-15);
        EXPECT_NEAR(1 - want.unweighted, 1 - h / std::sqrt(h * h + r * r), 1e-15);
        checkReference(blocked, want, "disk r=" + std::to_string(r));
    }
}

TEST(HemicubeReferences, SphereAbove) {
    for (double r : {0.3, 0.7, 0.95}) {
        double dist = 1.0;
        auto blocked = [=](const Vec3& d) {
            double b = dist * d.z;  // ray from the origin, sphere centre (0, 0, dist)
            return b > 0 && b * b - (dist * dist - r * r) > 0;
        };
        reference::UnoccludedFraction want = reference::sphereAbove(r, dist);
        EXPECT_NEAR(1 - want.cosineWeighted, (r / dist) * (r / dist), 1e-15);
        checkReference(blocked, want, "sphere r=" + std::to_string(r));
    }
    reference::UnoccludedFraction inside = reference::sphereAbove(2, 1);
    EXPECT_EQ(inside.cosineWeighted, 0);
    EXPECT_EQ(inside.unweighted, 0);
}

TEST(HemicubeReferences, VGroove) {
    // The crease along y, the walls the half-planes from the crease in directions
    // (+-sin(b/2), 0, cos(b/2)); the ray starts just above the crease.
    for (double b : {kPi / 6, kPi / 2, 2 * kPi / 3, 0.9 * kPi}) {
        Vec3 origin(0, 0, 1e-9);
        Vec3 along[2] = {{std::sin(b / 2), 0, std::cos(b / 2)},
                         {-std::sin(b / 2), 0, std::cos(b / 2)}};
        auto blocked = [=](const Vec3& d) {
            for (const Vec3& a : along) {
                Vec3 n(a.z, 0, -a.x);  // normal of the wall's plane
                double denom = glm::dot(n, d);
                if (denom == 0) continue;
                double t = -glm::dot(n, origin) / denom;
                if (t > 0 && glm::dot(origin + t * d, a) >= 0) return true;
            }
            return false;
        };
        reference::UnoccludedFraction want = reference::vGroove(b);
        EXPECT_NEAR(want.cosineWeighted, std::sin(b / 2), 1e-15);
        EXPECT_NEAR(want.unweighted, b / kPi, 1e-15);
        checkReference(blocked, want, "groove b=" + std::to_string(b));
    }
    EXPECT_EQ(reference::vGroove(kPi).cosineWeighted, 1);
    EXPECT_EQ(reference::vGroove(0).unweighted, 0);
}

TEST(HemicubeReferences, InsideCubeCorner) {
    // Walls: the quarter planes x = 0, y = 0, z = 0 of the positive octant (world axes); the
    // vertex at the corner with normal (1, 1, 1)/sqrt(3), the frame from the normal alone.
    std::optional<HemicubeFrame> frame = HemicubeFrame::fromNormal({0, 0, 0}, {1, 1, 1});
    ASSERT_TRUE(frame);
    Vec3 origin = 1e-9 * frame->z;
    auto blocked = [=](const Vec3& d) {
        for (int axis = 0; axis < 3; ++axis) {
            if (!(d[axis] < 0)) continue;
            double t = -origin[axis] / d[axis];
            Vec3 p = origin + t * d;
            bool onWall = true;
            for (int other = 0; other < 3; ++other)
                if (other != axis && p[other] < 0) onWall = false;
            if (onWall) return true;
        }
        return false;
    };
    reference::UnoccludedFraction want = reference::insideCubeCorner();
    EXPECT_NEAR(want.cosineWeighted, std::sqrt(3.0) / 4, 1e-15);
    EXPECT_EQ(want.unweighted, 0.25);
    checkReference(blocked, want, "cube corner", *frame);
}

TEST(HemicubeReferences, LowWallOnOneSide) {
    // The wall x = d, 0 <= z <= h: only texels towards +x are blocked, so a mirrored or
    // rotated face changes which texels those are.
    double d = 1.0, h = 0.5;
    auto blocked = [=](const Vec3& v) { return v.x > 0 && d / v.x * v.z < h; };
    reference::UnoccludedFraction want = reference::lowWall(d, h);
    double beta = std::atan(h / d);
    EXPECT_NEAR(want.cosineWeighted, 1 - (1 - std::cos(beta)) / 2, 1e-15);
    EXPECT_NEAR(want.unweighted, 1 - beta / kPi, 1e-15);
    checkReference(blocked, want, "low wall");

    // Per face: all of -X is clear; +X is blocked near the horizon only (columns next to
    // i = R/2 - 1), never near its top edge (column 0).
    const int r = 16;
    HemicubeFrame local;
    for (int j = 0; j < r; ++j)
        for (int i = r / 2; i < r; ++i)
            EXPECT_FALSE(blocked(local.texelDirection(CubeFace::NegX, i, j, r)));
    EXPECT_TRUE(blocked(local.texelDirection(CubeFace::PosX, r / 2 - 1, r / 2, r)));
    EXPECT_FALSE(blocked(local.texelDirection(CubeFace::PosX, 0, r / 2, r)));
    // Limits.
    EXPECT_EQ(reference::lowWall(1, 0).cosineWeighted, 1);
    EXPECT_EQ(reference::lowWall(0, 1).unweighted, 0.5);
}

TEST(HemicubeReferences, ConvergesWithResolution) {
    // The hemicube estimate of the disk converges towards the closed form as R grows.
    auto blocked = [](const Vec3& d) {
        if (d.z <= 0) return false;
        double t = 1.0 / d.z;
        return (t * d.x) * (t * d.x) + (t * d.y) * (t * d.y) < 1.0;
    };
    double want = reference::coaxialDisk(1, 1).cosineWeighted;
    double e16 = std::abs(hemicubeFractions(blocked, 16).cosineWeighted - want);
    double e256 = std::abs(hemicubeFractions(blocked, 256).cosineWeighted - want);
    EXPECT_LT(e256, e16);
    EXPECT_LT(e256, 1e-3);
    EXPECT_EQ(reference::insideClosedMesh().cosineWeighted, 0);
    EXPECT_EQ(reference::convexVertex().unweighted, 1);
    // An empty hemisphere: exactly 1 either way.
    reference::UnoccludedFraction none = hemicubeFractions([](const Vec3&) { return false; }, 8);
    EXPECT_NEAR(none.cosineWeighted, 1, 1e-14);
    EXPECT_NEAR(none.unweighted, 1, 1e-14);
}

}  // namespace
}  // namespace pbrt
