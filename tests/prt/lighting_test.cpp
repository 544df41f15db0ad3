// Environment lighting: the latitude-longitude lookup convention, SH projection (constant,
// linear and rotated environments), Haar projection, and keeping the largest coefficients on
// grace_latlong.
#include "prt/lighting.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <random>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

#include "core/hemicube/hemicube.h"
#include "core/image/image_io.h"
#include "prt/haar.h"
#include "prt/sh.h"
#include "prt_test_util.h"
#include "shading/light.h"
#include "support/prerequisites.h"

namespace pbrt::prt {
namespace {

using test::kPi;

RGBImage imageOf(int width, int height, const std::function<glm::vec3(const glm::dvec3&)>& f) {
    RGBImage image;
    image.width = width;
    image.height = height;
    image.pixels.resize(static_cast<size_t>(width) * height);
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x) {
            const double theta = kPi * (y + 0.5) / height, phi = 2 * kPi * (x + 0.5) / width;
            image.at(x, y) = f({std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi),
                                std::cos(theta)});
        }
    return image;
}

glm::dvec3 reconstruct(const std::vector<glm::dvec3>& coefficients, int order,
                       const glm::dvec3& w) {
    std::vector<double> y(order * order);
    shEvaluate(order, w, y.data());
    glm::dvec3 sum(0.0);
    for (int k = 0; k < order * order; ++k) sum += coefficients[k] * y[k];
    return sum;
}

TEST(LightingTest, ConstantEnvironmentHasOnlyL0) {
    Environment env;
    env.scale = glm::dvec3(0.5, 1, 2);
    env.lightToWorld = rotationMatrix(30, glm::dvec3(1, 2, 3));
    const std::vector<glm::dvec3> l = shProjectEnvironment(env, 6);
    ASSERT_EQ(l.size(), 36u);
    EXPECT_EQ(l[0], env.scale * std::sqrt(4 * kPi));
    for (size_t k = 1; k < l.size(); ++k) EXPECT_EQ(l[k], glm::dvec3(0.0)) << k;
    EXPECT_EQ(environmentRadiance(env, glm::dvec3(0, 3, 0)), env.scale);

    // A constant image: the exact texel solid angles sum to 4 pi, so L_0 is exact; the other
    // coefficients vanish up to the midpoint quadrature in theta (measured: 1.0e-3 of L_0 at
    // 32 x 16 texels, supersample 2).
    env.latlong = imageOf(32, 16, [](const glm::dvec3&) { return glm::vec3(2.0f); });
    const std::vector<glm::dvec3> m = shProjectEnvironment(env, 6);
    EXPECT_LT(test::relativeError(m[0].z, 4 * std::sqrt(4 * kPi)), 1e-12);
    for (size_t k = 1; k < m.size(); ++k) EXPECT_LT(glm::length(m[k]), 2e-3 * m[0].z) << k;
}

// The lookup follows the infinite light's convention: the centre of texel (x, y) returns that
// texel, found through shading's directionToLatLong / latLongToDirection; the top row is +z.
TEST(LightingTest, LookupConvention) {
    RGBImage image;
    image.width = 8;
    image.height = 4;
    image.pixels.resize(32);
    for (int k = 0; k < 32; ++k) image.pixels[k] = glm::vec3(k, 2 * k, 100 - k);
    Environment env;
    env.latlong = image;
    for (int y = 0; y < 4; ++y)
        for (int x = 0; x < 8; ++x) {
            const glm::vec3 d = latLongToDirection(glm::vec2((x + 0.5f) / 8, (y + 0.5f) / 4));
            const glm::vec2 st = directionToLatLong(d);
            EXPECT_NEAR(st.x * 8 - 0.5f, x, 1e-4);
            const glm::dvec3 l = environmentRadiance(env, glm::dvec3(d) * 5.0);
            EXPECT_NEAR(l.x, image.at(x, y).x, 1e-4) << x << " " << y;
            EXPECT_NEAR(l.y, image.at(x, y).y, 1e-4);
        }
    // Straight up is the top row (clamped), averaged over phi neighbours bilinearly.
    const glm::dvec3 top = environmentRadiance(env, glm::dvec3(0, 0, 1));
    EXPECT_LT(top.x, 8.0);
    // The light-to-world rotation: world direction R w sees what w saw before.
    Environment rotated = env;
    rotated.lightToWorld = rotationMatrix(70, glm::dvec3(1, -1, 0.5));
    std::mt19937_64 rng(1);
    for (int n = 0; n < 20; ++n) {
        const glm::dvec3 w = test::randomDirection(rng);
        const glm::dvec3 a = environmentRadiance(rotated, rotated.lightToWorld * w);
        const glm::dvec3 b = environmentRadiance(env, w);
        EXPECT_NEAR(a.x, b.x, 1e-9);
        EXPECT_NEAR(a.z, b.z, 1e-9);
    }
    // Negative and non-finite texels count as 0.
    env.latlong.pixels.assign(32, glm::vec3(-1.0f, NAN, INFINITY));
    EXPECT_EQ(environmentRadiance(env, glm::dvec3(1, 0, 0)), glm::dvec3(0.0));
}

// L(w) = 1 + a . w lies in bands 0 and 1: the projection recovers it (to the bilinear lookup's
// and the quadrature's error) and leaves the higher bands near 0.
TEST(LightingTest, LinearEnvironmentProjection) {
    const glm::dvec3 a(0.3, -0.2, 0.6);
    Environment env;
    env.latlong = imageOf(256, 128, [&](const glm::dvec3& w) {
        return glm::vec3(static_cast<float>(1 + glm::dot(a, w)));
    });
    const std::vector<glm::dvec3> l = shProjectEnvironment(env, 4);
    const double c1 = std::sqrt(3 / (4 * kPi));
    EXPECT_NEAR(l[0].x, std::sqrt(4 * kPi), 1e-3);
    EXPECT_NEAR(l[1].x, a.y / c1, 1e-3);
    EXPECT_NEAR(l[2].x, a.z / c1, 1e-3);
    EXPECT_NEAR(l[3].x, a.x / c1, 1e-3);
    for (size_t k = 4; k < l.size(); ++k) EXPECT_LT(std::abs(l[k].x), 1e-3) << k;
}

// Projecting a rotated environment equals rotating the lookup: the reconstruction of the
// rotated environment at w is the reconstruction of the original at R^-1 w (to rounding: a band
// is closed under rotation).
TEST(LightingTest, RotatedProjectionEqualsRotatedLookup) {
    Environment env;
    env.latlong = imageOf(64, 32, [](const glm::dvec3& w) {
        return glm::vec3(std::exp(3 * (w.x - 1)) + 0.1, w.z * w.z, 0.5 + 0.5 * w.y);
    });
    const int order = 8;
    const std::vector<glm::dvec3> base = shProjectEnvironment(env, order);
    Environment rotated = env;
    const glm::dmat3 r = rotationMatrix(40, glm::dvec3(0.2, 1, -0.3));
    rotated.lightToWorld = r * rotated.lightToWorld;
    const std::vector<glm::dvec3> turned = shProjectEnvironment(rotated, order);
    std::mt19937_64 rng(2);
    double difference = 0;
    for (int n = 0; n < 50; ++n) {
        const glm::dvec3 w = test::randomDirection(rng);
        const glm::dvec3 a = reconstruct(turned, order, w);
        const glm::dvec3 b = reconstruct(base, order, glm::transpose(r) * w);
        for (int c = 0; c < 3; ++c) {
            EXPECT_NEAR(a[c], b[c], 1e-9);
            difference = std::max(difference, std::abs(a[c] - reconstruct(base, order, w)[c]));
        }
    }
    EXPECT_GT(difference, 1e-2);  // the rotation did change the lighting
}

TEST(LightingTest, HaarProjectionOfConstant) {
    Environment env;
    env.scale = glm::dvec3(0.5, 1, 3);
    const int r = 8;
    const std::vector<glm::dvec3> l = haarProjectEnvironment(env, r);
    ASSERT_EQ(l.size(), static_cast<size_t>(6 * r * r));
    for (int f = 0; f < 6; ++f)
        for (int k = 0; k < r * r; ++k) {
            const glm::dvec3 expected =
                k == 0 ? env.scale * static_cast<double>(r) : glm::dvec3(0.0);
            EXPECT_LT(glm::length(l[f * r * r + k] - expected), 1e-12) << f << " " << k;
        }
    EXPECT_THROW(haarProjectEnvironment(env, 12), std::invalid_argument);
    EXPECT_THROW(haarProjectEnvironment(env, 8, 0), std::invalid_argument);
}

TEST(LightingTest, KeepLargestByLuminance) {
    std::vector<glm::dvec3> c = {{1, 0, 0}, {0, 0.5, 0}, {0, 0, -4}, {0, -0.5, 0}, {0, 0, 0}};
    // Luminances: 0.2126, 0.3576, -0.2888, -0.3576, 0.
    std::vector<glm::dvec3> two = c;
    keepLargest(two, 2);
    EXPECT_EQ(two[1], c[1]);
    EXPECT_EQ(two[3], c[3]);
    EXPECT_EQ(two[0], glm::dvec3(0.0));
    EXPECT_EQ(two[2], glm::dvec3(0.0));
    std::vector<glm::dvec3> three = c;
    keepLargest(three, 3);
    EXPECT_EQ(three[2], c[2]);
    EXPECT_EQ(three[0], glm::dvec3(0.0));
    std::vector<glm::dvec3> all = c;
    keepLargest(all, 99);
    EXPECT_EQ(all, c);
}

TEST(LightingTest, RotationMatrix) {
    const glm::dmat3 r = rotationMatrix(90, glm::dvec3(0, 0, 2));
    const glm::dvec3 v = r * glm::dvec3(1, 0, 0);
    EXPECT_NEAR(v.x, 0, 1e-15);
    EXPECT_NEAR(v.y, 1, 1e-15);
    EXPECT_NEAR(v.z, 0, 1e-15);
}

// On grace_latlong, keeping more of the largest Haar lighting coefficients lowers the lighting's
// L2 error (strictly; Parseval) and the error of relit open vertices (on the whole).
TEST(LightingTest, KeepLargestErrorFallsOnGrace) {
    const std::string path =
        std::string(PBRT_SHARED_SCENES_DIR) + "/pbrt-v2/textures/grace_latlong.exr";
    if (!std::filesystem::exists(path)) PBRT_SKIP_OR_FAIL(path << " is absent");
    Environment env;
    env.latlong = readEXR(path);
    const int r = 32;
    const std::vector<glm::dvec3> full = haarProjectEnvironment(env, r, 2);
    // Transfer of open vertices with a few normals: T = max(0, n . d) dOmega / pi.
    std::mt19937_64 rng(4);
    std::vector<std::vector<double>> transfers;
    for (int n = 0; n < 8; ++n) {
        const glm::dvec3 normal = test::randomDirection(rng);
        std::vector<double> t(6 * r * r, 0.0);
        for (int f = 0; f < 6; ++f) {
            for (int j = 0; j < r; ++j)
                for (int i = 0; i < r; ++i) {
                    const glm::dvec3 d =
                        glm::normalize(texelCenterDirection(*cubeFaceFromIndex(f), i, j, r));
                    t[f * r * r + j * r + i] =
                        std::max(0.0, glm::dot(normal, d)) * texelSolidAngle(i, j, r) / kPi;
                }
            haar2D(t.data() + f * r * r, r);
        }
        transfers.push_back(t);
    }
    auto luminanceOf = [](const glm::dvec3& c) {
        return 0.2126 * c.r + 0.7152 * c.g + 0.0722 * c.b;
    };
    auto relit = [&](const std::vector<glm::dvec3>& l, const std::vector<double>& t) {
        double s = 0;
        for (size_t k = 0; k < t.size(); ++k) s += luminanceOf(l[k]) * t[k];
        return s;
    };
    double previousL2 = 1e300, firstRelit = 0, lastRelit = 0;
    const size_t counts[] = {8, 32, 128, 512, 2048, 6144};
    for (size_t n : counts) {
        std::vector<glm::dvec3> kept = full;
        keepLargest(kept, n);
        double l2 = 0;
        for (size_t k = 0; k < full.size(); ++k) {
            const double d = luminanceOf(full[k] - kept[k]);
            l2 += d * d;
        }
        double relitError = 0;
        for (const auto& t : transfers)
            relitError += std::abs(relit(kept, t) - relit(full, t)) / relit(full, t);
        relitError /= transfers.size();
        std::printf("grace, R = %d: %5zu coefficients: lighting L2 error %.4g, relit error %.4g\n",
                    r, n, std::sqrt(l2), relitError);
        EXPECT_LT(l2, previousL2) << n;
        previousL2 = l2;
        if (n == counts[0]) firstRelit = relitError;
        lastRelit = relitError;
    }
    EXPECT_EQ(previousL2, 0.0);  // all 6144 kept
    EXPECT_EQ(lastRelit, 0.0);
    EXPECT_GT(firstRelit, 1e-3);
}

}  // namespace
}  // namespace pbrt::prt
