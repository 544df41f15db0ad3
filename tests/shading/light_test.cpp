// Lights: area lights on spheres, disks and meshes, infinite lights (constant and
// latitude-longitude maps), point, spot and distant lights, built through the public API.
//
// Solid angles are checked as E[1 / pdf] over the light's samples against closed forms;
// Monte Carlo comparisons allow kSigmas (5) standard errors estimated from the samples
// (100k-200k samples). Identities (sample vs pdfHit / pdfEscaped) use a relative 1e-4.
#include "shading/light.h"

#include <cmath>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/geometry/transform.h"
#include "core/image/image_io.h"
#include "shading_test_util.h"

namespace pbrt {
namespace {

using test::CollectedDiagnostics;
using test::Estimate;
using test::kSigmas;
using test::relativelyEqual;
using test::Uniform;

constexpr int kSamples = 100000;

Quadric sphere(double radius, const glm::dvec3& centre, double scale) {
    Quadric q;
    q.kind = Quadric::Kind::Sphere;
    q.radius = radius;
    q.zMin = -radius;
    q.zMax = radius;
    q.phiMax = 2 * M_PI;
    q.objectToWorld = translateMatrix(centre) * scaleMatrix(glm::dvec3(scale));
    q.worldToObject = glm::inverse(q.objectToWorld);
    return q;
}

Quadric disk(double radius, double height, double phiMax, const Mat4& objectToWorld,
             double innerRadius = 0) {
    Quadric q;
    q.kind = Quadric::Kind::Disk;
    q.radius = radius;
    q.innerRadius = innerRadius;
    q.height = height;
    q.phiMax = phiMax;
    q.objectToWorld = objectToWorld;
    q.worldToObject = glm::inverse(objectToWorld);
    return q;
}

// E[1 / pdf] and the checks every area-light sample must pass: the pdf is pdfHit at the
// sampled point, the direction points at the point, the radiance is L.
struct AreaStats {
    Estimate inverse;  // 1 / pdf, 0 for failed samples
    long successes = 0;
};

AreaStats sampleArea(const AreaLight& light, const glm::vec3& p, const RGB& L, uint64_t seed,
                     const std::function<void(const LightSample&)>& check = {}) {
    AreaStats stats;
    Uniform u(seed);
    for (int k = 0; k < kSamples; ++k) {
        LightSample s;
        if (!light.sample(p, u.next2(), &s)) {
            stats.inverse.add(0);
            continue;
        }
        ++stats.successes;
        EXPECT_GT(s.pdf, 0.0f);
        EXPECT_FALSE(s.atInfinity);
        EXPECT_NEAR(glm::length(s.wi - glm::normalize(s.point - p)), 0.0f, 1e-4f);
        EXPECT_NEAR(glm::length(s.lightNormal), 1.0f, 1e-4f);
        EXPECT_TRUE(relativelyEqual(s.pdf, light.pdfHit(p, s.point, s.lightNormal), 1e-4))
            << "pdf " << s.pdf << " pdfHit " << light.pdfHit(p, s.point, s.lightNormal);
        EXPECT_EQ(s.radiance, L);
        EXPECT_EQ(light.emitted(s.lightNormal, -s.wi), L);
        if (check) check(s);
        stats.inverse.add(1 / s.pdf);
    }
    return stats;
}

double sphereSolidAngle(double r, double d) {
    return 2 * M_PI * (1 - std::sqrt(1 - r * r / (d * d)));
}

// ---------------------------------------------------------------------------------------------
// Spheres

TEST(AreaLightSphere, FromOutside) {
    const glm::dvec3 centre(1, -2, 0.5);
    const double radius = 0.5, scale = 2, worldRadius = radius * scale;
    const RGB L(1, 2, 3);
    AreaLight light(L, false);
    ASSERT_TRUE(light.bindQuadric(sphere(radius, centre, scale), false));
    EXPECT_NEAR(light.area(), 4 * M_PI * worldRadius * worldRadius, 1e-4);
    const glm::vec3 c(centre);
    for (double d : {1.5, 3.0, 10.0}) {
        const glm::vec3 axis = glm::normalize(glm::vec3(0.2f, 0.9f, -0.3f));
        const glm::vec3 p = c + static_cast<float>(d) * axis;
        Estimate irradiance;
        const double cosMax = std::sqrt(1 - worldRadius * worldRadius / (d * d));
        const AreaStats stats = sampleArea(light, p, L, 11, [&](const LightSample& s) {
            EXPECT_NEAR(glm::length(s.point - c), worldRadius, 1e-4 * worldRadius);
            EXPECT_NEAR(glm::length(s.lightNormal - glm::normalize(s.point - c)), 0.0f, 1e-4f);
            // The near side: facing p.
            EXPECT_GE(glm::dot(s.lightNormal, -s.wi), -1e-3f);
            EXPECT_GE(glm::dot(s.wi, -axis), cosMax - 1e-5);
            irradiance.add(glm::dot(s.wi, -axis) / s.pdf);
        });
        EXPECT_EQ(stats.successes, kSamples) << d;
        EXPECT_NEAR(stats.inverse.mean(), sphereSolidAngle(worldRadius, d),
                    1e-4 * sphereSolidAngle(worldRadius, d))
            << d;
        // Uniform over the cone: the cosine-weighted integral is pi sin^2(theta_max).
        EXPECT_NEAR(irradiance.mean(), M_PI * worldRadius * worldRadius / (d * d),
                    kSigmas * irradiance.error() + 1e-6)
            << d;
    }
}

TEST(AreaLightSphere, SolidAngleAgreesWithRayCounting) {
    // Independent of the light's own formula: the fraction of uniform directions that hit.
    const glm::vec3 c(0.0f);
    const float r = 1, d = 2.5f;
    AreaLight light(RGB(1.0f), false);
    ASSERT_TRUE(light.bindQuadric(sphere(r, glm::dvec3(c), 1), false));
    const glm::vec3 p(0, 0, d);
    Uniform u(12);
    long hits = 0;
    const long n = 200000;
    for (long k = 0; k < n; ++k) {
        const glm::vec3 w = uniformSphere(u.next2());
        const float b = glm::dot(c - p, w);
        if (b > 0 && glm::dot(c - p, c - p) - b * b < r * r) ++hits;
    }
    LightSample s;
    ASSERT_TRUE(light.sample(p, {0.5f, 0.5f}, &s));
    const double fraction = sphereSolidAngle(r, d) / (4 * M_PI);
    EXPECT_NEAR(static_cast<double>(hits) / n, fraction,
                kSigmas * std::sqrt(fraction * (1 - fraction) / n));
    EXPECT_NEAR(4 * M_PI * hits / n, 1 / s.pdf, kSigmas * 4 * M_PI * std::sqrt(fraction / n));
}

TEST(AreaLightSphere, FromInside) {
    const glm::dvec3 centre(0.5, 0.5, -1);
    const RGB L(2.0f);
    const glm::vec3 p = glm::vec3(centre) + glm::vec3(0.3f, -0.2f, 0.1f);
    // One-sided, outward: nothing reaches a point inside.
    AreaLight outward(L, false);
    ASSERT_TRUE(outward.bindQuadric(sphere(1, centre, 1), false));
    EXPECT_EQ(sampleArea(outward, p, L, 13).successes, 0);
    // Two-sided, or turned inward: the whole sphere of directions, 4 pi.
    AreaLight twoSided(L, true);
    ASSERT_TRUE(twoSided.bindQuadric(sphere(1, centre, 1), false));
    AreaLight inward(L, false);
    ASSERT_TRUE(inward.bindQuadric(sphere(1, centre, 1), true));
    for (const AreaLight* light : {&twoSided, &inward}) {
        const AreaStats stats = sampleArea(*light, p, L, 14, [&](const LightSample& s) {
            EXPECT_NEAR(glm::length(s.point - glm::vec3(centre)), 1.0f, 1e-4f);
        });
        EXPECT_EQ(stats.successes, kSamples);
        EXPECT_NEAR(stats.inverse.mean(), 4 * M_PI, kSigmas * stats.inverse.error());
    }
    // The flipped sphere's normals point inwards.
    LightSample s;
    ASSERT_TRUE(inward.sample(p, {0.3f, 0.6f}, &s));
    EXPECT_GT(glm::dot(s.lightNormal, glm::vec3(centre) - s.point), 0.0f);
}

TEST(AreaLightSphere, SidednessFromOutside) {
    const RGB L(1.0f);
    const glm::vec3 p(0, 0, 4);
    AreaLight flipped(L, false);
    ASSERT_TRUE(flipped.bindQuadric(sphere(1, glm::dvec3(0), 1), true));
    EXPECT_EQ(sampleArea(flipped, p, L, 15).successes, 0);
    AreaLight twoSidedFlipped(L, true);
    ASSERT_TRUE(twoSidedFlipped.bindQuadric(sphere(1, glm::dvec3(0), 1), true));
    EXPECT_EQ(sampleArea(twoSidedFlipped, p, L, 15).successes, kSamples);
    AreaLight plain(L, false);
    ASSERT_TRUE(plain.bindQuadric(sphere(1, glm::dvec3(0), 1), false));
    EXPECT_EQ(plain.emitted({0, 0, 1}, {0, 0, 1}), L);
    EXPECT_EQ(plain.emitted({0, 0, 1}, {0, 0, -1}), RGB(0.0f));
    EXPECT_EQ(twoSidedFlipped.emitted({0, 0, 1}, {0, 0, -1}), L);
}

TEST(AreaLightSphere, RejectsPartialSpheresAndNonSimilarities) {
    AreaLight light(RGB(1.0f), false);
    Quadric partial = sphere(1, glm::dvec3(0), 1);
    partial.zMax = 0.5;
    EXPECT_FALSE(light.bindQuadric(partial, false));
    Quadric squashed = sphere(1, glm::dvec3(0), 1);
    squashed.objectToWorld = scaleMatrix({1, 2, 1});
    squashed.worldToObject = glm::inverse(squashed.objectToWorld);
    EXPECT_FALSE(light.bindQuadric(squashed, false));
}

// ---------------------------------------------------------------------------------------------
// Disks

double diskSolidAngle(double R, double z) {
    return 2 * M_PI * (1 - z / std::sqrt(z * z + R * R));
}

TEST(AreaLightDisk, OnItsAxis) {
    const RGB L(0.5f, 1, 1.5f);
    const double radius = 1, height = 0.5, scale = 1.5, R = radius * scale;
    const Mat4 toWorld = translateMatrix({0.2, 0.3, 1}) * scaleMatrix(glm::dvec3(scale));
    const glm::vec3 centre(transformPoint(toWorld, {0, 0, height}));
    const glm::vec3 tAxis = glm::normalize(glm::vec3(transformVector(toWorld, {0, 1, 0})));
    for (double phiMax : {2 * M_PI, M_PI}) {
        AreaLight light(L, false);
        ASSERT_TRUE(light.bindQuadric(disk(radius, height, phiMax, toWorld), false));
        EXPECT_NEAR(light.area(), 0.5 * phiMax * R * R, 1e-4);
        for (double z : {0.3, 2.0, 8.0}) {
            const glm::vec3 p = centre + glm::vec3(0, 0, static_cast<float>(z));
            const AreaStats stats = sampleArea(light, p, L, 21, [&](const LightSample& s) {
                EXPECT_NEAR(s.point.z, centre.z, 1e-4f);
                EXPECT_LE(glm::length(s.point - centre), R * (1 + 1e-5));
                EXPECT_NEAR(glm::length(s.lightNormal - glm::vec3(0, 0, 1)), 0.0f, 1e-5f);
                if (phiMax < 2 * M_PI) {
                    EXPECT_GE(glm::dot(s.point - centre, tAxis), -1e-5f);
                }
            });
            EXPECT_EQ(stats.successes, kSamples);
            const double expected = diskSolidAngle(R, z) * phiMax / (2 * M_PI);
            EXPECT_NEAR(stats.inverse.mean(), expected, kSigmas * stats.inverse.error())
                << "phiMax " << phiMax << " z " << z;
        }
    }
}

TEST(AreaLightDisk, SidednessAndAnnulusAndRotation) {
    const RGB L(1.0f);
    const Mat4 toWorld = translateMatrix({1, 2, 3}) * rotateMatrix(60, {1, 1, 0});
    const glm::vec3 centre(transformPoint(toWorld, {0, 0, 0}));
    const glm::vec3 n = glm::normalize(glm::vec3(transformVector(toWorld, {0, 0, 1})));
    const double z = 1.2;
    const glm::vec3 above = centre + static_cast<float>(z) * n;
    const glm::vec3 below = centre - static_cast<float>(z) * n;

    AreaLight front(L, false), back(L, false), annulus(L, false);
    ASSERT_TRUE(front.bindQuadric(disk(1, 0, 2 * M_PI, toWorld), false));
    ASSERT_TRUE(back.bindQuadric(disk(1, 0, 2 * M_PI, toWorld), true));
    ASSERT_TRUE(annulus.bindQuadric(disk(1, 0, 2 * M_PI, toWorld, 0.5), false));

    const AreaStats fromAbove = sampleArea(front, above, L, 22, [&](const LightSample& s) {
        EXPECT_NEAR(glm::dot(s.point - centre, n), 0.0f, 1e-5f);
        EXPECT_LE(glm::length(s.point - centre), 1 + 1e-5f);
        EXPECT_NEAR(glm::length(s.lightNormal - n), 0.0f, 1e-5f);
    });
    EXPECT_NEAR(fromAbove.inverse.mean(), diskSolidAngle(1, z),
                kSigmas * fromAbove.inverse.error());
    EXPECT_EQ(sampleArea(front, below, L, 23).successes, 0);
    EXPECT_EQ(sampleArea(back, above, L, 24).successes, 0);
    const AreaStats flipped = sampleArea(back, below, L, 25);
    EXPECT_NEAR(flipped.inverse.mean(), diskSolidAngle(1, z), kSigmas * flipped.inverse.error());

    EXPECT_NEAR(annulus.area(), M_PI * (1 - 0.25), 1e-5);
    const AreaStats ring = sampleArea(annulus, above, L, 26, [&](const LightSample& s) {
        EXPECT_GE(glm::length(s.point - centre), 0.5f - 1e-5f);
    });
    EXPECT_NEAR(ring.inverse.mean(), diskSolidAngle(1, z) - diskSolidAngle(0.5, z),
                kSigmas * ring.inverse.error());
}

// ---------------------------------------------------------------------------------------------
// Meshes

double rectangleSolidAngle(double a, double b, double h) {
    return 4 * std::asin(a * b / std::sqrt((a * a + h * h) * (b * b + h * h)));
}

TriangleMesh unitSquare() {
    TriangleMesh m;
    m.positions = {{-0.5f, -0.5f, 0}, {0.5f, -0.5f, 0}, {0.5f, 0.5f, 0}, {-0.5f, 0.5f, 0}};
    m.indices = {0, 1, 2, 0, 2, 3};  // counter-clockwise seen from +z
    return m;
}

TEST(AreaLightMesh, UnitSquare) {
    const RGB L(3, 2, 1);
    AreaLight light(L, false);
    ASSERT_TRUE(light.bindMesh(unitSquare(), false));
    EXPECT_NEAR(light.area(), 1.0f, 1e-6f);
    for (double h : {0.2, 0.7, 3.0}) {
        const glm::vec3 p(0, 0, static_cast<float>(h));
        const AreaStats stats = sampleArea(light, p, L, 31, [&](const LightSample& s) {
            EXPECT_NEAR(s.point.z, 0.0f, 1e-6f);
            EXPECT_LE(std::abs(s.point.x), 0.5f + 1e-6f);
            EXPECT_LE(std::abs(s.point.y), 0.5f + 1e-6f);
            EXPECT_NEAR(glm::length(s.lightNormal - glm::vec3(0, 0, 1)), 0.0f, 1e-6f);
        });
        EXPECT_EQ(stats.successes, kSamples);
        EXPECT_NEAR(stats.inverse.mean(), rectangleSolidAngle(0.5, 0.5, h),
                    kSigmas * stats.inverse.error())
            << h;
    }
}

TEST(AreaLightMesh, UnevenTrianglesAreSampledByArea) {
    // A 2 x 0.5 rectangle cut into three triangles of different areas.
    const float a = 1, b = 0.25f, xm = 0.5f;
    TriangleMesh m;
    m.positions = {{-a, -b, 0}, {a, -b, 0}, {a, b, 0}, {-a, b, 0}, {xm, -b, 0}};
    m.indices = {0, 4, 3, 4, 1, 2, 4, 2, 3};
    const RGB L(1.0f);
    AreaLight light(L, false);
    ASSERT_TRUE(light.bindMesh(m, false));
    EXPECT_NEAR(light.area(), 4 * a * b, 1e-6f);
    const double h = 0.5;
    long right = 0, top = 0;
    const AreaStats stats =
        sampleArea(light, glm::vec3(0, 0, static_cast<float>(h)), L, 32, [&](const LightSample& s) {
            EXPECT_LE(std::abs(s.point.x), a + 1e-6f);
            EXPECT_LE(std::abs(s.point.y), b + 1e-6f);
            if (s.point.x > 0.5f * a) ++right;
            if (s.point.y > 0.5f * b) ++top;
        });
    EXPECT_NEAR(stats.inverse.mean(), rectangleSolidAngle(a, b, h),
                kSigmas * stats.inverse.error());
    // Uniform over the area: a quarter of the rectangle has x > a / 2, a quarter y > b / 2.
    const double sd = std::sqrt(0.25 * 0.75 / kSamples);
    EXPECT_NEAR(static_cast<double>(right) / kSamples, 0.25, kSigmas * sd);
    EXPECT_NEAR(static_cast<double>(top) / kSamples, 0.25, kSigmas * sd);
}

TEST(AreaLightMesh, EmissionSideFollowsTheWinding) {
    const RGB L(1.0f);
    const glm::vec3 above(0.1f, 0.1f, 0.8f), below(0.1f, 0.1f, -0.8f);
    AreaLight plain(L, false), flipped(L, false), twoSided(L, true);
    ASSERT_TRUE(plain.bindMesh(unitSquare(), false));
    ASSERT_TRUE(flipped.bindMesh(unitSquare(), true));
    ASSERT_TRUE(twoSided.bindMesh(unitSquare(), false));
    EXPECT_EQ(sampleArea(plain, above, L, 33).successes, kSamples);
    EXPECT_EQ(sampleArea(plain, below, L, 33).successes, 0);
    EXPECT_EQ(sampleArea(flipped, above, L, 33).successes, 0);
    const AreaStats back = sampleArea(flipped, below, L, 33, [&](const LightSample& s) {
        EXPECT_NEAR(glm::length(s.lightNormal - glm::vec3(0, 0, -1)), 0.0f, 1e-6f);
    });
    EXPECT_EQ(back.successes, kSamples);
    EXPECT_EQ(sampleArea(twoSided, below, L, 33).successes, kSamples);

    // With shading normals the emitting side is theirs (as pbrt): flip does not apply.
    TriangleMesh down = unitSquare();
    down.normals.assign(4, glm::vec3(0, 0, -1));
    AreaLight byNormals(L, false), byNormalsFlipped(L, false);
    ASSERT_TRUE(byNormals.bindMesh(down, false));
    ASSERT_TRUE(byNormalsFlipped.bindMesh(down, true));
    EXPECT_EQ(sampleArea(byNormals, above, L, 34).successes, 0);
    EXPECT_EQ(sampleArea(byNormals, below, L, 34).successes, kSamples);
    EXPECT_EQ(sampleArea(byNormalsFlipped, below, L, 34).successes, kSamples);
}

TEST(AreaLightMesh, DegenerateMeshIsRejected) {
    TriangleMesh m;
    m.positions = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}};
    m.indices = {0, 1, 2};
    AreaLight light(RGB(1.0f), false);
    EXPECT_FALSE(light.bindMesh(m, false));
}

// ---------------------------------------------------------------------------------------------
// Infinite lights

std::string writeMap(const std::string& name, int width, int height, int brightX, int brightY,
                     const RGB& background, const RGB& bright) {
    RGBImage image;
    image.width = width;
    image.height = height;
    image.pixels.assign(static_cast<size_t>(width * height), background);
    image.at(brightX, brightY) = bright;
    const std::string path = (std::filesystem::path(::testing::TempDir()) / name).string();
    writeEXR(path, image);
    return path;
}

LightDesc infiniteDesc(const RGB& L, const std::string& map = "", const Mat4& toWorld = Mat4(1.0)) {
    LightDesc d;
    d.type = "infinite";
    d.params.add(test::rgbParam("L", L.r, L.g, L.b));
    if (!map.empty()) d.params.add(test::stringParam("mapname", map));
    d.lightToWorld = toWorld;
    return d;
}

std::unique_ptr<Light> createOne(const LightDesc& desc, CollectedDiagnostics& diag) {
    SceneDescription scene;
    scene.lights.push_back(desc);
    std::vector<std::unique_ptr<Light>> lights = createLights(scene, diag.diagnostics);
    EXPECT_EQ(lights.size(), 1u);
    return lights.empty() ? nullptr : std::move(lights[0]);
}

// The checks every infinite light passes.
void checkInfinite(const Light& light, const std::string& what) {
    ASSERT_TRUE(light.isInfinite()) << what;
    ASSERT_FALSE(light.isDelta()) << what;
    const glm::vec3 p(0.3f, -1, 2);  // the point does not matter at infinity
    const int n = 200000;

    // The density integrates to 1 over the sphere; the uniform estimate of the luminance.
    Estimate density, uniformLuminance;
    Uniform u(41);
    for (int k = 0; k < n; ++k) {
        const glm::vec3 w = uniformSphere(u.next2());
        density.add(light.pdfEscaped(p, w) / kUniformSpherePdf);
        uniformLuminance.add(luminance(light.escaped(w)) / kUniformSpherePdf);
    }
    EXPECT_NEAR(density.mean(), 1.0, kSigmas * density.error() + 1e-6) << what;

    Estimate importanceLuminance;
    long pdfMismatch = 0;
    Uniform us(42);
    for (int k = 0; k < n; ++k) {
        LightSample s;
        if (!light.sample(p, us.next2(), &s)) {
            importanceLuminance.add(0);
            continue;
        }
        ASSERT_TRUE(s.atInfinity) << what;
        ASSERT_NEAR(glm::length(s.wi), 1.0f, 1e-5f) << what;
        const float pdf = light.pdfEscaped(p, s.wi);
        if (!relativelyEqual(s.pdf, pdf, 1e-4)) {
            if (pdfMismatch++ < 5)
                ADD_FAILURE() << what << ": sample pdf " << s.pdf << " pdfEscaped " << pdf
                              << " at (" << s.wi.x << ", " << s.wi.y << ", " << s.wi.z << ")";
        }
        const RGB e = light.escaped(s.wi);
        for (int ch = 0; ch < 3; ++ch)
            ASSERT_TRUE(relativelyEqual(s.radiance[ch], e[ch], 1e-3, 1e-6))
                << what << ": radiance " << s.radiance[ch] << " escaped " << e[ch];
        importanceLuminance.add(luminance(s.radiance) / s.pdf);
    }
    EXPECT_EQ(pdfMismatch, 0) << what;
    EXPECT_NEAR(importanceLuminance.mean(), uniformLuminance.mean(),
                kSigmas * std::sqrt(importanceLuminance.error() * importanceLuminance.error() +
                                    uniformLuminance.error() * uniformLuminance.error()) +
                    1e-5)
        << what;
}

TEST(InfiniteLight, Constant) {
    CollectedDiagnostics diag;
    const RGB L(0.5f, 1, 2);
    std::unique_ptr<Light> light = createOne(infiniteDesc(L), diag);
    ASSERT_TRUE(light);
    checkInfinite(*light, "constant");
    EXPECT_EQ(light->escaped({0, 0, 1}), L);
    EXPECT_FLOAT_EQ(light->pdfEscaped({}, {1, 0, 0}), kUniformSpherePdf);
    EXPECT_EQ(diag.count(), 0u);
    // The integral of a constant radiance over the sphere: 4 pi luminance.
    Uniform u(43);
    Estimate integral;
    for (int k = 0; k < 10000; ++k) {
        LightSample s;
        ASSERT_TRUE(light->sample({}, u.next2(), &s));
        integral.add(luminance(s.radiance) / s.pdf);
    }
    EXPECT_NEAR(integral.mean(), 4 * M_PI * luminance(L), 1e-4 * 4 * M_PI * luminance(L));
}

TEST(InfiniteLight, MapWithOneBrightTexel) {
    const int w = 16, h = 8, bx = 5, by = 2;
    const RGB background(0.1f, 0.1f, 0.1f), bright(50, 40, 30), L(2, 2, 2);
    const std::string path = writeMap("one_bright_texel.exr", w, h, bx, by, background, bright);
    CollectedDiagnostics diag;
    std::unique_ptr<Light> light = createOne(infiniteDesc(L, path), diag);
    ASSERT_TRUE(light);
    EXPECT_EQ(diag.count(), 0u);
    checkInfinite(*light, "map");

    // The documented convention: theta from +z at the top row, phi = atan2(y, x) from +x at
    // the left column. The bright texel's centre, computed here independently:
    const double theta = M_PI * (by + 0.5) / h, phi = 2 * M_PI * (bx + 0.5) / w;
    const glm::vec3 dir(glm::dvec3(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi),
                                   std::cos(theta)));
    const RGB e = light->escaped(dir);
    for (int ch = 0; ch < 3; ++ch)
        EXPECT_NEAR(e[ch], L[ch] * bright[ch], 1e-3 * L[ch] * bright[ch]);
    // Mirrored conventions land on dim texels.
    EXPECT_LT(maxComponent(light->escaped({dir.x, -dir.y, dir.z})), 1.0f);
    EXPECT_LT(maxComponent(light->escaped({dir.x, dir.y, -dir.z})), 1.0f);
    EXPECT_NEAR(light->escaped({0, 0, 1}).g, L.g * background.g, 1e-5f);

    // Most samples go to the bright texel: its share of luminance * sin(theta).
    const double sinBright = std::sin(theta);
    double total = 0;
    for (int y = 0; y < h; ++y) total += std::sin(M_PI * (y + 0.5) / h) * w * luminance(background);
    total += (luminance(bright) - luminance(background)) * sinBright;
    const double share = luminance(bright) * sinBright / total;
    Uniform u(44);
    long inBright = 0;
    const long n = 100000;
    for (long k = 0; k < n; ++k) {
        LightSample s;
        if (!light->sample({}, u.next2(), &s)) continue;
        const glm::vec2 st = directionToLatLong(s.wi);
        if (static_cast<int>(st.x * w) == bx && static_cast<int>(st.y * h) == by) ++inBright;
    }
    EXPECT_NEAR(static_cast<double>(inBright) / n, share,
                kSigmas * std::sqrt(share * (1 - share) / n));
    EXPECT_GT(share, 0.8);
}

TEST(InfiniteLight, RotatedMap) {
    const int w = 16, h = 8, bx = 11, by = 6;
    const RGB background(0.2f, 0.3f, 0.1f), bright(20, 20, 20);
    const std::string path = writeMap("rotated_map.exr", w, h, bx, by, background, bright);
    const Mat4 toWorld = rotateMatrix(90, {1, 0, 0}) * rotateMatrix(30, {0, 0, 1});
    CollectedDiagnostics diag;
    std::unique_ptr<Light> light = createOne(infiniteDesc(RGB(1.0f), path, toWorld), diag);
    ASSERT_TRUE(light);
    checkInfinite(*light, "rotated map");
    const glm::vec3 local = latLongToDirection({(bx + 0.5f) / w, (by + 0.5f) / h});
    const glm::vec3 world(transformVector(toWorld, glm::dvec3(local)));
    EXPECT_NEAR(light->escaped(world).r, bright.r, 1e-3f * bright.r);
    EXPECT_LT(light->escaped(local).r, 1.0f);
}

TEST(InfiniteLight, LatLongRoundTrip) {
    for (float s = 0.01f; s < 1; s += 0.05f)
        for (float t = 0.01f; t < 1; t += 0.05f) {
            const glm::vec3 w = latLongToDirection({s, t});
            EXPECT_NEAR(glm::length(w), 1.0f, 1e-5f);
            const glm::vec2 back = directionToLatLong(w);
            EXPECT_NEAR(back.x, s, 1e-5f) << s << " " << t;
            EXPECT_NEAR(back.y, t, 1e-5f) << s << " " << t;
        }
    Uniform u(45);
    for (int k = 0; k < 10000; ++k) {
        const glm::vec3 w = uniformSphere(u.next2());
        const glm::vec2 st = directionToLatLong(w);
        ASSERT_GE(st.x, 0.0f);
        ASSERT_LE(st.x, 1.0f);
        ASSERT_GE(st.y, 0.0f);
        ASSERT_LE(st.y, 1.0f);
        EXPECT_NEAR(glm::length(latLongToDirection(st) - w), 0.0f, 1e-4f);
    }
    // The axes of the convention.
    EXPECT_NEAR(directionToLatLong({0, 0, 1}).y, 0.0f, 1e-6f);
    EXPECT_NEAR(directionToLatLong({0, 0, -1}).y, 1.0f, 1e-6f);
    EXPECT_NEAR(directionToLatLong({1, 0, 0}).x, 0.0f, 1e-6f);
    EXPECT_NEAR(directionToLatLong({0, 1, 0}).x, 0.25f, 1e-6f);
    EXPECT_NEAR(directionToLatLong({-1, 0, 0}).x, 0.5f, 1e-6f);
    EXPECT_NEAR(directionToLatLong({0, -1, 0}).x, 0.75f, 1e-6f);
}

TEST(InfiniteLight, ParametersAndErrors) {
    const std::string path = writeMap("params_map.exr", 4, 2, 0, 0, RGB(1.0f), RGB(1.0f));
    CollectedDiagnostics diag;
    LightDesc v4;
    v4.type = "infinite";
    v4.params.add(test::stringParam("filename", path));
    v4.params.add(test::intParam("nsamples", 8));
    v4.params.add(test::floatParam("scale", 3));
    std::unique_ptr<Light> light = createOne(v4, diag);
    ASSERT_TRUE(light);
    EXPECT_EQ(light->sampleCount(), 8);
    EXPECT_NEAR(light->escaped({0, 0, 1}).r, 3.0f, 1e-5f);

    LightDesc missing = infiniteDesc(RGB(1.0f), "/nonexistent/dir/no_such_map.exr");
    EXPECT_THROW(createOne(missing, diag), SceneError);
}

// ---------------------------------------------------------------------------------------------
// Point, spot and distant lights

TEST(PointLight, InverseSquare) {
    CollectedDiagnostics diag;
    LightDesc d;
    d.type = "point";
    d.params.add(test::point3Param("from", 1, 2, 3));
    d.params.add(test::rgbParam("I", 4, 8, 12));
    d.params.add(test::floatParam("scale", 0.5));
    d.lightToWorld = translateMatrix({0, 0, 1});
    std::unique_ptr<Light> light = createOne(d, diag);
    ASSERT_TRUE(light);
    EXPECT_TRUE(light->isDelta());
    EXPECT_FALSE(light->isInfinite());
    const glm::vec3 position(1, 2, 4);
    for (const glm::vec3& p : {glm::vec3(0.0f), glm::vec3(1, 2, 0), glm::vec3(-3, 5, 10)}) {
        LightSample s;
        ASSERT_TRUE(light->sample(p, {0.5f, 0.5f}, &s));
        const float d2 = glm::dot(position - p, position - p);
        EXPECT_NEAR(glm::length(s.wi - glm::normalize(position - p)), 0.0f, 1e-6f);
        EXPECT_NEAR(s.radiance.r, 2 / d2, 1e-5f / d2);
        EXPECT_NEAR(s.radiance.g, 4 / d2, 1e-5f / d2);
        EXPECT_NEAR(s.radiance.b, 6 / d2, 1e-5f / d2);
        EXPECT_EQ(s.pdf, 1.0f);
        EXPECT_NEAR(glm::length(s.point - position), 0.0f, 1e-6f);
    }
    LightSample s;
    EXPECT_FALSE(light->sample(position, {0.5f, 0.5f}, &s));
}

TEST(SpotLight, ConeAndFalloff) {
    CollectedDiagnostics diag;
    LightDesc d;
    d.type = "spot";
    d.params.add(test::point3Param("from", 0, 0, 0));
    d.params.add(test::point3Param("to", 0, 0, 1));
    d.params.add(test::floatParam("coneangle", 30));
    d.params.add(test::floatParam("conedeltaangle", 10));
    d.params.add(test::rgbParam("I", 8, 8, 8));
    std::unique_ptr<Light> light = createOne(d, diag);
    ASSERT_TRUE(light);
    auto at = [&](float angle, LightSample* s) {
        const float t = test::degrees(angle);
        return light->sample(glm::vec3(2 * std::sin(t), 0, 2 * std::cos(t)), {0.5f, 0.5f}, s);
    };
    LightSample s;
    for (float inside : {0.0f, 10.0f, 19.5f}) {
        ASSERT_TRUE(at(inside, &s)) << inside;
        EXPECT_NEAR(s.radiance.r, 2.0f, 1e-5f) << inside;  // I / d^2, d = 2
    }
    float previous = 2.0f;
    for (float edge = 20.5f; edge < 30; edge += 1) {
        ASSERT_TRUE(at(edge, &s)) << edge;
        const float cosT = std::cos(test::degrees(edge));
        const float delta = (cosT - std::cos(test::degrees(30))) /
                            (std::cos(test::degrees(20)) - std::cos(test::degrees(30)));
        EXPECT_NEAR(s.radiance.r, 2.0f * delta * delta * delta * delta, 1e-4f) << edge;
        EXPECT_GT(s.radiance.r, 0.0f) << edge;
        EXPECT_LT(s.radiance.r, previous) << edge;
        previous = s.radiance.r;
    }
    for (float outside : {30.5f, 45.0f, 120.0f, 180.0f})
        EXPECT_FALSE(at(outside, &s) && !isBlack(s.radiance)) << outside;
}

TEST(DistantLight, Direction) {
    CollectedDiagnostics diag;
    LightDesc d;
    d.type = "distant";
    d.params.add(test::point3Param("from", 1, 1, 1));
    d.params.add(test::point3Param("to", 0, 0, 0));
    d.params.add(test::rgbParam("L", 1, 2, 3));
    std::unique_ptr<Light> light = createOne(d, diag);
    ASSERT_TRUE(light);
    LightSample s;
    ASSERT_TRUE(light->sample({5, 5, 5}, {0.1f, 0.9f}, &s));
    EXPECT_NEAR(glm::length(s.wi - glm::normalize(glm::vec3(1, 1, 1))), 0.0f, 1e-6f);
    EXPECT_EQ(s.radiance, RGB(1, 2, 3));
    EXPECT_TRUE(s.atInfinity);
    EXPECT_TRUE(light->isDelta());

    d.lightToWorld = rotateMatrix(90, {0, 0, 1});  // x -> y
    d.params = ParamSet();
    d.params.add(test::point3Param("from", 0, 0, 0));
    d.params.add(test::point3Param("to", -1, 0, 0));
    light = createOne(d, diag);
    ASSERT_TRUE(light);
    ASSERT_TRUE(light->sample({}, {0.5f, 0.5f}, &s));
    EXPECT_NEAR(glm::length(s.wi - glm::vec3(0, 1, 0)), 0.0f, 1e-6f);
}

TEST(Lights, UnknownTypesAreSkippedWithOneWarning) {
    CollectedDiagnostics diag;
    SceneDescription scene;
    for (const char* type : {"goniometric", "goniometric", "projection", "area"}) {
        LightDesc d;
        d.type = type;
        scene.lights.push_back(d);
    }
    EXPECT_TRUE(createLights(scene, diag.diagnostics).empty());
    EXPECT_EQ(diag.count(), 3u);
    EXPECT_TRUE(diag.anyContains("goniometric"));
}

TEST(Lights, AreaLightParams) {
    CollectedDiagnostics diag;
    LightDesc d;
    d.type = "diffuse";
    d.params.add(test::rgbParam("L", 1, 2, 3));
    d.params.add(test::boolParam("twosided", true));
    d.params.add(test::floatParam("scale", 2));
    d.params.add(test::intParam("nsamples", 4));
    const AreaLightParams p = areaLightParams(d, diag.diagnostics);
    EXPECT_EQ(p.radiance, RGB(2, 4, 6));
    EXPECT_TRUE(p.twoSided);
    EXPECT_EQ(p.samples, 4);
    EXPECT_EQ(diag.count(), 0u);

    LightDesc unknown;
    unknown.type = "textured";
    EXPECT_EQ(areaLightParams(unknown, diag.diagnostics).radiance, RGB(0.0f));
    EXPECT_EQ(diag.count(), 1u);

    LightDesc negative;
    negative.type = "area";
    negative.params.add(test::rgbParam("L", -1, 0, 0));
    EXPECT_THROW(areaLightParams(negative, diag.diagnostics), SceneError);
}

}  // namespace
}  // namespace pbrt
