// Transfer vectors from vismaps: the SH transfer of open and half-blocked hemicubes against
// analytic irradiance, and the Haar transfer against its texel-domain definition.
#include "prt/transfer.h"

#include <cmath>
#include <cstdio>
#include <random>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

#include "core/hemicube/hemicube.h"
#include "prt/haar.h"
#include "prt/lighting.h"
#include "prt/sh.h"
#include "prt_test_util.h"

namespace pbrt::prt {
namespace {

using test::kPi;

glm::dvec3 relight(const std::vector<glm::dvec3>& lighting, const std::vector<double>& transfer) {
    glm::dvec3 sum(0.0);
    for (size_t k = 0; k < transfer.size(); ++k) sum += lighting[k] * transfer[k];
    return sum;
}

Vismap localMap(int r, const glm::dvec3& view, const glm::dvec3& up, uint8_t fill = 1) {
    Vismap map = makeVismap(VismapFrameType::Local, r, r, fill);
    vismapClearBelowHorizon(map);
    map.header.position = glm::dvec3(0.5, -2, 3);
    map.header.view = view;
    map.header.up = up;
    return map;
}

// "An unoccluded convex object relit by SH order 2 or more matches the analytic irradiance of a
// constant environment exactly": E / pi = L for every order and vertex frame.
TEST(TransferTest, OpenHemicubeUnderConstantLightIsExact) {
    std::mt19937_64 rng(5);
    Environment env;
    env.scale = glm::dvec3(0.3, 0.5, 2.0);
    for (int order : {1, 2, 3, 6, 12}) {
        const std::vector<glm::dvec3> lighting = shProjectEnvironment(env, order);
        for (int n = 0; n < 4; ++n) {
            const glm::dvec3 view = test::randomDirection(rng);
            // The last frame has up parallel to view: the fromNormal fallback.
            const glm::dvec3 up = n == 3 ? view * 2.0 : test::randomDirection(rng);
            const Vismap map = localMap(16, view, up);
            const glm::dvec3 e = relight(lighting, shTransferFromVismap(map, order));
            for (int c = 0; c < 3; ++c)
                EXPECT_LT(test::relativeError(e[c], env.scale[c]), 1e-6) << order << " " << n;
        }
    }
}

// +Z face blocked: the remaining cosine fraction 1 - faceCosineWeight(+Z) (exact from core).
TEST(TransferTest, BlockedTopFaceGivesTheCosineFraction) {
    const int r = 32;
    Vismap map = localMap(r, glm::dvec3(0, 1, 1), glm::dvec3(1, 0, 0));
    std::fill(map.faces[cubeFaceIndex(CubeFace::PosZ)].begin(),
              map.faces[cubeFaceIndex(CubeFace::PosZ)].end(), 0);
    Environment env;
    env.scale = glm::dvec3(2.0);
    const double fraction = 1 - sharedHemicubeWeights(r)->faceCosineWeight(CubeFace::PosZ);
    EXPECT_GT(fraction, 0.2);
    EXPECT_LT(fraction, 0.8);
    for (int order : {1, 4}) {
        const glm::dvec3 e =
            relight(shProjectEnvironment(env, order), shTransferFromVismap(map, order));
        EXPECT_LT(test::relativeError(e.x, 2.0 * fraction), 1e-9) << order;
    }
    // Everything blocked: nothing arrives.
    const Vismap closed = localMap(r, glm::dvec3(0, 0, 1), glm::dvec3(0, 1, 0), 0);
    for (double t : shTransferFromVismap(closed, 3)) EXPECT_EQ(t, 0.0);
}

// A coverage map (exact_visibility's) weights each texel by its visible fraction: half of every
// texel gives half the open hemicube's transfer, and one texel at 0.3 gives 0.3 of that texel's
// binary transfer; the same for the Haar transfer of a global map.
TEST(TransferTest, CoverageMapsWeightTexelsByTheirVisibleFraction) {
    const int r = 8;
    const glm::dvec3 view(0.2, 0.3, 0.9), up(1, 0, 0);
    Vismap open = localMap(r, view, up);
    Vismap half = makeCoverageVismap(VismapFrameType::Local, r, r, 0.5f);
    half.header = open.header;
    half.header.texelEncoding = VismapTexelEncoding::CoverageFloat;
    vismapClearBelowHorizon(half);
    const std::vector<double> full = shTransferFromVismap(open, 4);
    const std::vector<double> halved = shTransferFromVismap(half, 4);
    ASSERT_EQ(full.size(), halved.size());
    for (size_t k = 0; k < full.size(); ++k) EXPECT_NEAR(halved[k], 0.5 * full[k], 1e-15);
    // One texel at fraction 0.3 on +Z: 0.3 of that texel's binary transfer.
    Vismap one = makeCoverageVismap(VismapFrameType::Local, r, r, 0.0f);
    one.header = half.header;
    one.coverage[cubeFaceIndex(CubeFace::PosZ)][texelIndex(2, 5, r)] = 0.3f;
    Vismap binary = localMap(r, view, up, 0);
    binary.faces[cubeFaceIndex(CubeFace::PosZ)][texelIndex(2, 5, r)] = 1;
    const std::vector<double> a = shTransferFromVismap(one, 3), b = shTransferFromVismap(binary, 3);
    for (size_t k = 0; k < a.size(); ++k) EXPECT_NEAR(a[k], double(0.3f) * b[k], 1e-15);

    Vismap openCube = makeVismap(VismapFrameType::Global, r, r, 1);
    Vismap quarter = makeCoverageVismap(VismapFrameType::Global, r, r, 0.25f);
    const glm::dvec3 normal(0.3, -0.2, 0.9);
    const std::vector<double> haarOpen = haarTransferFromVismap(openCube, normal);
    const std::vector<double> haarQuarter = haarTransferFromVismap(quarter, normal);
    ASSERT_EQ(haarOpen.size(), haarQuarter.size());
    for (size_t k = 0; k < haarOpen.size(); ++k)
        EXPECT_NEAR(haarQuarter[k], 0.25 * haarOpen[k], 1e-15);
}

// A linear environment L(w) = 1 + a . w is exactly order 2; over an open hemisphere about n the
// irradiance over pi is 1 + (2/3) a . n. The transfer evaluates Y at texel centres, so this
// holds to the cube's discretization (1e-3 at R = 64).
TEST(TransferTest, LinearEnvironmentGivesAnalyticIrradiance) {
    const double c1 = std::sqrt(3 / (4 * kPi));
    const glm::dvec3 a(0.3, -0.4, 0.5);
    std::vector<glm::dvec3> lighting(4);
    lighting[0] = glm::dvec3(std::sqrt(4 * kPi));
    lighting[1] = glm::dvec3(a.y / c1);
    lighting[2] = glm::dvec3(a.z / c1);
    lighting[3] = glm::dvec3(a.x / c1);
    std::mt19937_64 rng(9);
    for (int n = 0; n < 5; ++n) {
        const glm::dvec3 normal = test::randomDirection(rng);
        const Vismap map = localMap(64, normal, test::randomDirection(rng));
        const glm::dvec3 e = relight(lighting, shTransferFromVismap(map, 2));
        EXPECT_NEAR(e.x, 1 + 2.0 / 3.0 * glm::dot(a, normal), 1e-3);
    }
}

TEST(TransferTest, ShRejectsWrongMaps) {
    const Vismap global = makeVismap(VismapFrameType::Global, 8, 8, 1);
    EXPECT_THROW(shTransferFromVismap(global, 2), std::invalid_argument);
    Vismap local = localMap(8, glm::dvec3(0, 0, 1), glm::dvec3(0, 1, 0));
    EXPECT_THROW(shTransferFromVismap(local, 0), std::invalid_argument);
    local.faces.pop_back();
    EXPECT_THROW(shTransferFromVismap(local, 2), std::invalid_argument);
    const Vismap local2 = localMap(8, glm::dvec3(0, 0, 0), glm::dvec3(0, 1, 0));
    EXPECT_THROW(shTransferFromVismap(local2, 2), std::invalid_argument);
}

Vismap randomGlobalMap(int r, std::mt19937_64& rng) {
    Vismap map = makeVismap(VismapFrameType::Global, r, r, 0);
    std::bernoulli_distribution visible(0.6);
    for (auto& face : map.faces)
        for (uint8_t& t : face) t = visible(rng) ? 1 : 0;
    return map;
}

// A smooth, non-symmetric latitude-longitude map (so that every basis function is exercised).
RGBImage testImage(int width, int height) {
    RGBImage image;
    image.width = width;
    image.height = height;
    image.pixels.resize(static_cast<size_t>(width) * height);
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x) {
            const double s = (x + 0.5) / width, t = (y + 0.5) / height;
            image.at(x, y) = glm::vec3(
                1 + std::sin(2 * kPi * s) * std::cos(kPi * t), 0.5 + 0.5 * t + (x % 7 == 0 ? 2 : 0),
                std::exp(-20 * ((s - 0.3) * (s - 0.3) + (t - 0.4) * (t - 0.4))));
        }
    return image;
}

// With every lighting coefficient kept, the wavelet-domain product equals the texel-domain sum
// of T * L over the cube map (orthonormality), T computed here from its definition.
TEST(TransferTest, HaarProductEqualsTexelDomainSum) {
    std::mt19937_64 rng(13);
    const int r = 16;
    Environment env;
    env.latlong = testImage(64, 32);
    env.scale = glm::dvec3(1.5, 1, 0.5);
    const std::vector<glm::dvec3> lighting = haarProjectEnvironment(env, r);
    // The texel-domain lighting: the inverse transform of the projection.
    std::vector<glm::dvec3> texelLighting = lighting;
    const size_t perFace = static_cast<size_t>(r) * r;
    for (int f = 0; f < 6; ++f)
        for (int c = 0; c < 3; ++c) {
            std::vector<double> channel(perFace);
            for (size_t t = 0; t < perFace; ++t) channel[t] = lighting[f * perFace + t][c];
            inverseHaar2D(channel.data(), r);
            for (size_t t = 0; t < perFace; ++t) texelLighting[f * perFace + t][c] = channel[t];
        }
    for (int n = 0; n < 3; ++n) {
        const Vismap map = randomGlobalMap(r, rng);
        const glm::dvec3 normal = test::randomDirection(rng) * 3.0;  // not unit: normalized
        const std::vector<double> transfer = haarTransferFromVismap(map, normal);
        ASSERT_EQ(transfer.size(), 6 * perFace);
        const glm::dvec3 wavelet = relight(lighting, transfer);
        glm::dvec3 texel(0.0);
        const glm::dvec3 unit = glm::normalize(normal);
        for (int f = 0; f < 6; ++f)
            for (int j = 0; j < r; ++j)
                for (int i = 0; i < r; ++i) {
                    const size_t t = f * perFace + texelIndex(i, j, r);
                    if (!map.faces[f][texelIndex(i, j, r)]) continue;
                    const glm::dvec3 d =
                        glm::normalize(texelCenterDirection(*cubeFaceFromIndex(f), i, j, r));
                    const double tt =
                        std::max(0.0, glm::dot(unit, d)) * texelSolidAngle(i, j, r) / kPi;
                    texel += tt * texelLighting[t];
                }
        for (int c = 0; c < 3; ++c) EXPECT_LT(test::relativeError(wavelet[c], texel[c]), 1e-9);
    }
}

// A constant environment L and an open cube map: albedo * sum = albedo * L * S with
// S = sum max(0, n . d) dOmega / pi, which is 1 up to the texel-centre approximation of the
// cosine (the error is measured and printed: it falls as 1 / R^2).
TEST(TransferTest, HaarConstantEnvironmentOpenCubeMap) {
    std::mt19937_64 rng(17);
    Environment env;
    env.scale = glm::dvec3(0.7);
    double worst[2] = {0, 0};
    const int resolutions[2] = {16, 32};
    for (int k = 0; k < 2; ++k) {
        const int r = resolutions[k];
        const std::vector<glm::dvec3> lighting = haarProjectEnvironment(env, r);
        const Vismap map = makeVismap(VismapFrameType::Global, r, r, 1);
        for (int n = 0; n < 20; ++n) {
            const glm::dvec3 normal = n == 0 ? glm::dvec3(0, 0, 1) : test::randomDirection(rng);
            const std::vector<double> transfer = haarTransferFromVismap(map, normal);
            double s = 0;
            for (int f = 0; f < 6; ++f)
                for (int j = 0; j < r; ++j)
                    for (int i = 0; i < r; ++i) {
                        const glm::dvec3 d =
                            glm::normalize(texelCenterDirection(*cubeFaceFromIndex(f), i, j, r));
                        s += std::max(0.0, glm::dot(normal, d)) * texelSolidAngle(i, j, r) / kPi;
                    }
            const glm::dvec3 albedo(0.25, 0.5, 1.0);
            const glm::dvec3 out = albedo * relight(lighting, transfer);
            for (int c = 0; c < 3; ++c)
                EXPECT_LT(test::relativeError(out[c], albedo[c] * 0.7 * s), 1e-9);
            worst[k] = std::max(worst[k], std::abs(s - 1));
        }
    }
    std::printf("open cube map, constant light: max |sum - 1| = %.3g at R = 16, %.3g at R = 32\n",
                worst[0], worst[1]);
    EXPECT_LT(worst[0], 2e-3);
    EXPECT_LT(worst[1], 5e-4);
    EXPECT_LT(worst[1], worst[0] / 3);
}

TEST(TransferTest, HaarRejectsWrongMaps) {
    const Vismap six = makeVismap(VismapFrameType::Global, 6, 6, 1);
    try {
        haarTransferFromVismap(six, glm::dvec3(0, 0, 1));
        FAIL() << "R = 6 accepted";
    } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("power of two"), std::string::npos) << e.what();
    }
    const Vismap local = makeVismap(VismapFrameType::Local, 8, 8, 0);
    EXPECT_THROW(haarTransferFromVismap(local, glm::dvec3(0, 0, 1)), std::invalid_argument);
    const Vismap global = makeVismap(VismapFrameType::Global, 8, 8, 1);
    EXPECT_THROW(haarTransferFromVismap(global, glm::dvec3(0.0)), std::invalid_argument);
    EXPECT_THROW(haarTransferFromVismap(global, glm::dvec3(NAN, 0, 1)), std::invalid_argument);
}

}  // namespace
}  // namespace pbrt::prt
