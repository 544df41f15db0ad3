// BSDFs: sampling against evaluation, densities, albedos, reciprocity, sidedness, Fresnel
// terms and the specular lobes.
//
// The frame is deliberately general: the shading normal is not world z and the geometric
// normal is 4 degrees off it. Monte Carlo comparisons allow kSigmas (5) standard errors,
// estimated from the samples themselves (200k samples for densities and albedos); exact
// identities (sample vs evaluation, reciprocity) use a relative 1e-4.
#include "shading/bsdf.h"

#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "shading/spectrum.h"
#include "shading_test_util.h"

namespace pbrt {
namespace {

using test::degrees;
using test::directionAround;
using test::Estimate;
using test::Estimate3;
using test::kSigmas;
using test::relativelyEqual;
using test::Uniform;

constexpr int kMonteCarloSamples = 200000;

const glm::vec3 kShadingNormal = glm::normalize(glm::vec3(0.3f, -0.5f, 0.8f));
const glm::vec3 kGeometricNormal = directionAround(kShadingNormal, degrees(4), 1.0f);

Lobe lambert(const RGB& kd) {
    Lobe l;
    l.kind = Lobe::Kind::Lambert;
    l.color = kd;
    return l;
}

Lobe orenNayar(const RGB& kd, float sigmaDegrees) {
    Lobe l;
    l.kind = Lobe::Kind::OrenNayar;
    l.color = kd;
    const float s = degrees(sigmaDegrees), s2 = s * s;
    l.orenA = 1 - s2 / (2 * (s2 + 0.33f));
    l.orenB = 0.45f * s2 / (s2 + 0.09f);
    return l;
}

Lobe microfacetDielectric(const RGB& ks, float alpha, float eta = 1.5f) {
    Lobe l;
    l.kind = Lobe::Kind::MicrofacetDielectric;
    l.color = ks;
    l.alpha = alpha;
    l.eta = RGB(eta);
    return l;
}

Lobe microfacetConductor(const RGB& eta, const RGB& k, float alpha) {
    Lobe l;
    l.kind = Lobe::Kind::MicrofacetConductor;
    l.color = RGB(1.0f);
    l.eta = eta;
    l.k = k;
    l.alpha = alpha;
    return l;
}

RGB copperEta() {
    return *namedSpectrum("metal-Cu-eta");
}
RGB copperK() {
    return *namedSpectrum("metal-Cu-k");
}

struct Config {
    std::string name;
    std::vector<Lobe> lobes;
    bool lambertOnly = false;
    bool energyBounded = true;  // every lobe has colour <= 1 and is a single lobe
    BSDF make(const glm::vec3& ns = kShadingNormal, const glm::vec3& ng = kGeometricNormal) const {
        BSDF b(ns, ng);
        for (const Lobe& l : lobes) b.add(l);
        return b;
    }
};

std::vector<Config> configs() {
    return {
        {"lambert", {lambert(RGB(0.8f, 0.5f, 0.2f))}, true, true},
        {"lambert-white", {lambert(RGB(1.0f))}, true, true},
        {"oren-nayar-20", {orenNayar(RGB(1.0f), 20)}, false, true},
        {"plastic-gloss-0.05", {microfacetDielectric(RGB(1.0f), 0.05f)}, false, true},
        {"plastic-gloss-0.3", {microfacetDielectric(RGB(1.0f), 0.3f)}, false, true},
        {"copper-0.2", {microfacetConductor(copperEta(), copperK(), 0.2f)}, false, true},
        // A perfect reflector (eta = k = 0 gives F = 1): the white furnace for D and G.
        {"furnace-0.3", {microfacetConductor(RGB(0.0f), RGB(0.0f), 0.3f)}, false, true},
        {"lambert+gloss",
         {lambert(RGB(0.5f, 0.4f, 0.3f)), microfacetDielectric(RGB(0.6f), 0.1f)},
         false,
         false},
    };
}

struct View {
    std::string name;
    glm::vec3 wo;
};

std::vector<View> views() {
    std::vector<View> out;
    for (float theta : {0.0f, 45.0f, 85.0f})
        out.push_back({std::to_string(static_cast<int>(theta)) + "deg",
                       directionAround(kShadingNormal, degrees(theta), 0.7f)});
    return out;
}

std::string where(const Config& c, const View& v) {
    return c.name + " at " + v.name;
}

TEST(BSDF, TheTestFrameIsGeneral) {
    EXPECT_LT(std::abs(kShadingNormal.z), 0.9f);
    EXPECT_NEAR(glm::dot(kShadingNormal, kGeometricNormal), std::cos(degrees(4)), 1e-5f);
    for (const View& v : views()) EXPECT_GT(glm::dot(v.wo, kGeometricNormal), 0.0f) << v.name;
}

// (a) A non-specular sample carries f(wo, wi) and pdf(wo, wi).
TEST(BSDF, SampleAgreesWithEvaluation) {
    for (const Config& c : configs()) {
        const BSDF b = c.make();
        for (const View& v : views()) {
            Uniform u(101);
            int sampled = 0;
            for (int k = 0; k < 5000; ++k) {
                BSDFSample s;
                const float uLobe = u.next();
                if (!b.sample(v.wo, uLobe, u.next2(), true, &s)) continue;
                ++sampled;
                ASSERT_FALSE(s.specular) << where(c, v);
                EXPECT_NEAR(glm::length(s.wi), 1.0f, 1e-4f) << where(c, v);
                const RGB f = b.f(v.wo, s.wi);
                const float pdf = b.pdf(v.wo, s.wi);
                for (int ch = 0; ch < 3; ++ch)
                    EXPECT_TRUE(relativelyEqual(s.f[ch], f[ch], 1e-4))
                        << where(c, v) << ": f " << s.f[ch] << " vs " << f[ch];
                EXPECT_TRUE(relativelyEqual(s.pdf, pdf, 1e-4))
                    << where(c, v) << ": pdf " << s.pdf << " vs " << pdf;
                EXPECT_GT(s.pdf, 0.0f) << where(c, v);
            }
            EXPECT_GT(sampled, 2500) << where(c, v);
        }
    }
}

// (b) The density integrates to 1 over the sphere for diffuse lobes and to at most 1 for
// microfacet ones (reflected directions below the surface are lost); the fraction of
// successful samples equals that integral.
TEST(BSDF, PdfIntegratesToAtMostOne) {
    for (const Config& c : configs()) {
        const BSDF b = c.make();
        for (const View& v : views()) {
            Uniform u(202);
            Estimate integral;
            for (int k = 0; k < kMonteCarloSamples; ++k)
                integral.add(b.pdf(v.wo, uniformSphere(u.next2())) / kUniformSpherePdf);
            const double tolerance = kSigmas * integral.error();
            if (c.lambertOnly) {
                EXPECT_NEAR(integral.mean(), 1.0, tolerance) << where(c, v);
            } else {
                EXPECT_LE(integral.mean(), 1.0 + tolerance) << where(c, v);
            }
            // At normal incidence a Trowbridge-Reitz lobe loses exactly the half vectors more
            // than 45 degrees off the normal: it integrates to 1 / (1 + alpha^2).
            if (v.name == "0deg") {
                double expected = 0;
                for (const Lobe& l : c.lobes)
                    expected += l.kind == Lobe::Kind::Lambert || l.kind == Lobe::Kind::OrenNayar
                                    ? 1.0
                                    : 1.0 / (1.0 + l.alpha * l.alpha);
                expected /= static_cast<double>(c.lobes.size());
                EXPECT_NEAR(integral.mean(), expected, tolerance) << where(c, v);
            }

            Uniform us(203);
            long successes = 0;
            const long n = 100000;
            for (long k = 0; k < n; ++k) {
                BSDFSample s;
                const float uLobe = us.next();
                if (b.sample(v.wo, uLobe, us.next2(), true, &s)) ++successes;
            }
            const double p = std::min(integral.mean(), 1.0);
            const double sd = std::sqrt(p * (1 - p) / n + integral.error() * integral.error());
            EXPECT_NEAR(static_cast<double>(successes) / n, p, kSigmas * sd + 1e-4)
                << where(c, v) << ": success rate vs integral of the pdf";
        }
    }
}

struct Albedo {
    Estimate3 importance, uniform;
};

Albedo albedos(const BSDF& b, const glm::vec3& wo, uint64_t seed) {
    Albedo a;
    const glm::vec3& ns = b.shadingNormal();
    Uniform u(seed);
    for (int k = 0; k < kMonteCarloSamples; ++k) {
        BSDFSample s;
        const float uLobe = u.next();
        if (b.sample(wo, uLobe, u.next2(), true, &s) && s.pdf > 0)
            a.importance.add(s.f * std::abs(glm::dot(s.wi, ns)) / s.pdf);
        else
            a.importance.add(RGB(0.0f));
        const glm::vec3 w = uniformSphere(u.next2());
        a.uniform.add(b.f(wo, w) * std::abs(glm::dot(w, ns)) / kUniformSpherePdf);
    }
    return a;
}

// (c) The importance-sampled albedo equals the uniformly sampled one; white single lobes do
// not create energy.
TEST(BSDF, ImportanceAndUniformAlbedosAgree) {
    for (const Config& c : configs()) {
        const BSDF b = c.make();
        for (const View& v : views()) {
            const Albedo a = albedos(b, v.wo, 303);
            for (int ch = 0; ch < 3; ++ch) {
                const Estimate& is = a.importance.c[ch];
                const Estimate& un = a.uniform.c[ch];
                const double tolerance =
                    kSigmas * std::sqrt(is.error() * is.error() + un.error() * un.error()) + 1e-4;
                EXPECT_NEAR(is.mean(), un.mean(), tolerance) << where(c, v) << " channel " << ch;
                if (c.energyBounded) {
                    EXPECT_LE(is.mean(), 1.0 + kSigmas * is.error() + 1e-4)
                        << where(c, v) << " channel " << ch;
                }
            }
        }
    }
}

TEST(BSDF, WhiteFurnaceAtNormalIncidence) {
    // A perfect conductor of low roughness reflects nearly everything at normal incidence.
    BSDF b(kShadingNormal, kShadingNormal);
    b.add(microfacetConductor(RGB(0.0f), RGB(0.0f), 0.05f));
    const Albedo a = albedos(b, kShadingNormal, 304);
    EXPECT_GT(a.importance.c[0].mean(), 0.97);
    EXPECT_LE(a.importance.c[0].mean(), 1.0 + kSigmas * a.importance.c[0].error() + 1e-4);
}

TEST(BSDF, LambertAlbedoIsKd) {
    // Shading and geometric normals aligned: cosine sampling makes f |cos| / pdf = Kd exactly.
    const RGB kd(0.8f, 0.5f, 0.2f);
    BSDF b(kShadingNormal, kShadingNormal);
    b.add(lambert(kd));
    for (const View& v : views()) {
        const Albedo a = albedos(b, v.wo, 305);
        for (int ch = 0; ch < 3; ++ch) {
            EXPECT_NEAR(a.importance.c[ch].mean(), kd[ch], 1e-4 * kd[ch]) << v.name;
            EXPECT_NEAR(a.uniform.c[ch].mean(), kd[ch], kSigmas * a.uniform.c[ch].error())
                << v.name;
        }
    }
}

TEST(BSDF, OrenNayarMatchesTheFormula) {
    // Oren-Nayar (qualitative model, pbrt's form) at a few pairs, computed independently in
    // spherical coordinates about the shading normal.
    const float sigma = 20;
    const Lobe l = orenNayar(RGB(1.0f), sigma);
    BSDF b(kShadingNormal, kShadingNormal);
    b.add(l);
    struct Pair {
        float thetaO, phiO, thetaI, phiI;
    };
    for (const Pair& p : {Pair{30, 0, 60, 0}, Pair{60, 0.5f, 20, 2.0f}, Pair{70, 0, 70, 3.14159f},
                          Pair{10, 1, 45, 1.2f}}) {
        const glm::vec3 wo = directionAround(kShadingNormal, degrees(p.thetaO), p.phiO);
        const glm::vec3 wi = directionAround(kShadingNormal, degrees(p.thetaI), p.phiI);
        const float alpha = std::max(degrees(p.thetaO), degrees(p.thetaI));
        const float beta = std::min(degrees(p.thetaO), degrees(p.thetaI));
        const float cosDPhi = std::max(0.0f, std::cos(p.phiI - p.phiO));
        const float expected =
            kInvPi * (l.orenA + l.orenB * cosDPhi * std::sin(alpha) * std::tan(beta));
        EXPECT_NEAR(b.f(wo, wi).g, expected, 1e-4f * expected) << p.thetaO << " " << p.thetaI;
    }
}

// (d) Reciprocity.
TEST(BSDF, Reciprocity) {
    for (const Config& c : configs()) {
        const BSDF b = c.make();
        Uniform u(404);
        int compared = 0;
        for (int k = 0; k < 20000; ++k) {
            const glm::vec3 wo = uniformSphere(u.next2()), wi = uniformSphere(u.next2());
            const RGB a = b.f(wo, wi), r = b.f(wi, wo);
            if (!isBlack(a)) ++compared;
            for (int ch = 0; ch < 3; ++ch)
                ASSERT_TRUE(relativelyEqual(a[ch], r[ch], 1e-4, 1e-7))
                    << c.name << ": f(wo, wi) " << a[ch] << " f(wi, wo) " << r[ch];
        }
        EXPECT_GT(compared, 5000) << c.name;
    }
}

// (e) Nothing is reflected through the geometric surface, even where the shading normal
// says both directions are on one side.
TEST(BSDF, ZeroAcrossTheGeometricSurface) {
    for (const Config& c : configs()) {
        const BSDF b = c.make();
        Uniform u(505);
        int wedge = 0;
        for (int k = 0; k < 20000; ++k) {
            glm::vec3 wo = uniformSphere(u.next2()), wi = uniformSphere(u.next2());
            if (glm::dot(wo, kGeometricNormal) * glm::dot(wi, kGeometricNormal) > 0)
                wi = wi - 2 * glm::dot(wi, kGeometricNormal) * kGeometricNormal;
            ASSERT_TRUE(isBlack(b.f(wo, wi))) << c.name;
            ASSERT_TRUE(isBlack(b.f(wi, wo))) << c.name;
        }
        // The wedge between the two planes: above the shading surface, below the geometric one.
        for (float phi = 0; phi < 6.28f; phi += 0.05f) {
            const glm::vec3 wi = directionAround(kShadingNormal, degrees(89), phi);
            if (!(glm::dot(wi, kShadingNormal) > 0 && glm::dot(wi, kGeometricNormal) < 0)) continue;
            ++wedge;
            for (const View& v : views()) EXPECT_TRUE(isBlack(b.f(v.wo, wi))) << c.name;
        }
        EXPECT_GT(wedge, 0);
    }
}

// (f) Two-sided: seen from the back (both directions flipped) the surface is the same.
TEST(BSDF, TwoSided) {
    for (const Config& c : configs()) {
        const BSDF b = c.make();
        Uniform u(606);
        for (int k = 0; k < 20000; ++k) {
            const glm::vec3 wo = uniformSphere(u.next2()), wi = uniformSphere(u.next2());
            const RGB front = b.f(wo, wi), back = b.f(-wo, -wi);
            for (int ch = 0; ch < 3; ++ch)
                ASSERT_TRUE(relativelyEqual(front[ch], back[ch], 1e-4, 1e-7)) << c.name;
            ASSERT_TRUE(relativelyEqual(b.pdf(wo, wi), b.pdf(-wo, -wi), 1e-4, 1e-7)) << c.name;
        }
        // Sampling from the back stays on the back, is consistent with evaluation there, and
        // gives the albedo of the front.
        for (const View& v : views()) {
            Uniform u(607);
            for (int k = 0; k < 2000; ++k) {
                BSDFSample s;
                const float uLobe = u.next();
                if (!b.sample(-v.wo, uLobe, u.next2(), true, &s)) continue;
                EXPECT_LE(glm::dot(s.wi, kShadingNormal), 0.0f) << where(c, v);
                EXPECT_TRUE(relativelyEqual(s.pdf, b.pdf(-v.wo, s.wi), 1e-4)) << where(c, v);
                EXPECT_TRUE(relativelyEqual(s.f.g, b.f(-v.wo, s.wi).g, 1e-4)) << where(c, v);
            }
            const Albedo front = albedos(b, v.wo, 608), back = albedos(b, -v.wo, 609);
            for (int ch = 0; ch < 3; ++ch) {
                const Estimate &f = front.importance.c[ch], &r = back.importance.c[ch];
                EXPECT_NEAR(
                    f.mean(), r.mean(),
                    kSigmas * std::sqrt(f.error() * f.error() + r.error() * r.error()) + 1e-4)
                    << where(c, v) << " channel " << ch;
            }
        }
    }
}

// ---------------------------------------------------------------------------------------------
// Fresnel terms

TEST(Fresnel, DielectricAtNormalIncidence) {
    for (float eta : {1.33f, 1.5f, 2.4f}) {
        const float r0 = ((eta - 1) / (eta + 1)) * ((eta - 1) / (eta + 1));
        EXPECT_NEAR(fresnelDielectric(1, eta), r0, 1e-6f) << eta;
        EXPECT_NEAR(fresnelDielectric(-1, eta), r0, 1e-6f) << eta;  // from inside: the same
        EXPECT_NEAR(fresnelDielectric(1, 1 / eta), r0, 1e-6f) << eta;
    }
    EXPECT_NEAR(fresnelDielectric(0.5f, 1.0f), 0.0f, 1e-7f);   // index matched: no reflection
    EXPECT_NEAR(fresnelDielectric(1e-6f, 1.5f), 1.0f, 1e-4f);  // grazing: everything
}

TEST(Fresnel, DielectricTotalInternalReflection) {
    const float eta = 1.5f;
    const float critical = std::asin(1 / eta);
    for (float theta = critical + 0.01f; theta < kPi / 2; theta += 0.05f)
        EXPECT_EQ(fresnelDielectric(-std::cos(theta), eta), 1.0f) << theta;
    EXPECT_LT(fresnelDielectric(-std::cos(critical - 0.02f), eta), 1.0f);
    // Outside, at the same angles, there is no total reflection.
    EXPECT_LT(fresnelDielectric(std::cos(critical + 0.1f), eta), 0.2f);
}

TEST(Fresnel, DielectricConventionsAndReversibility) {
    for (float eta : {1.33f, 1.5f, 2.0f}) {
        for (float theta = 0; theta < 1.5f; theta += 0.1f) {
            const float c = std::cos(theta);
            // Arriving from inside with index eta is arriving from outside with 1 / eta.
            EXPECT_NEAR(fresnelDielectric(-c, eta), fresnelDielectric(c, 1 / eta), 1e-6f);
            // Stokes: the reflectance is the same along the reversed refracted path.
            const float sinT = std::sin(theta) / eta;
            const float cosT = std::sqrt(1 - sinT * sinT);
            EXPECT_NEAR(fresnelDielectric(c, eta), fresnelDielectric(-cosT, eta), 1e-5f)
                << eta << " " << theta;
            // Against Fresnel's equations written out here.
            const float rs = (c - eta * cosT) / (c + eta * cosT);
            const float rp = (eta * c - cosT) / (eta * c + cosT);
            EXPECT_NEAR(fresnelDielectric(c, eta), 0.5f * (rs * rs + rp * rp), 1e-5f);
        }
    }
}

TEST(Fresnel, ConductorWithoutAbsorptionIsDielectric) {
    for (float eta : {1.2f, 1.5f, 2.5f})
        for (float theta = 0; theta < 1.55f; theta += 0.05f) {
            const float c = std::cos(theta);
            const RGB f = fresnelConductor(c, RGB(eta), RGB(0.0f));
            EXPECT_NEAR(f.r, fresnelDielectric(c, eta), 1e-4f) << eta << " " << theta;
        }
    // Normal incidence: ((n - 1)^2 + k^2) / ((n + 1)^2 + k^2).
    const RGB eta = copperEta(), k = copperK();
    const RGB f = fresnelConductor(1, eta, k);
    for (int ch = 0; ch < 3; ++ch) {
        const float n = eta[ch], kk = k[ch];
        EXPECT_NEAR(f[ch], ((n - 1) * (n - 1) + kk * kk) / ((n + 1) * (n + 1) + kk * kk), 1e-4f);
    }
    // Copper reflects red most; grazing, every conductor reflects everything.
    EXPECT_GT(f.r, f.b);
    const RGB grazing = fresnelConductor(1e-4f, eta, k);
    for (int ch = 0; ch < 3; ++ch) EXPECT_NEAR(grazing[ch], 1.0f, 2e-3f);
}

// ---------------------------------------------------------------------------------------------
// Specular lobes

Lobe glass(float eta = 1.5f) {
    Lobe l;
    l.kind = Lobe::Kind::SpecularDielectric;
    l.color = RGB(1.0f);
    l.color2 = RGB(1.0f);
    l.eta = RGB(eta);
    return l;
}

glm::vec3 mirror(const glm::vec3& w, const glm::vec3& n) {
    return 2 * glm::dot(w, n) * n - w;
}

void checkGlass(const glm::vec3& wo, bool fromOutside, float theta) {
    const float eta = 1.5f;
    const glm::vec3& n = kShadingNormal;
    BSDF b(n, n);
    b.add(glass(eta));
    const float cosI = std::abs(glm::dot(wo, n));
    const float expectedF = fresnelDielectric(fromOutside ? cosI : -cosI, eta);
    const std::string at = (fromOutside ? "outside " : "inside ") + std::to_string(theta);
    Uniform u(707);
    const long count = 100000;
    long reflected = 0, refracted = 0;
    for (long k = 0; k < count; ++k) {
        BSDFSample s;
        const float uLobe = u.next();
        ASSERT_TRUE(b.sample(wo, uLobe, u.next2(), false, &s)) << at;
        ASSERT_TRUE(s.specular) << at;
        const float cosO = std::abs(glm::dot(s.wi, n));
        const RGB throughput = s.f * cosO / s.pdf;
        if (!s.transmission) {
            ++reflected;
            EXPECT_LT(glm::length(s.wi - mirror(wo, n)), 1e-5f) << at;
            EXPECT_NEAR(s.pdf, expectedF, 1e-5f) << at;
            EXPECT_NEAR(throughput.g, 1.0f, 1e-4f) << at;  // Kr
        } else {
            ++refracted;
            // The other side, in the plane of incidence, with Snell's law.
            EXPECT_LT(glm::dot(s.wi, n) * glm::dot(wo, n), 0.0f) << at;
            const glm::vec3 tangentO = wo - glm::dot(wo, n) * n;
            const glm::vec3 tangentI = s.wi - glm::dot(s.wi, n) * n;
            const float sinI = glm::length(tangentO), sinT = glm::length(tangentI);
            EXPECT_NEAR(sinT, fromOutside ? sinI / eta : sinI * eta, 1e-5f) << at;
            if (sinI > 1e-4f) {
                EXPECT_NEAR(glm::dot(tangentO, tangentI), -sinI * sinT, 1e-5f) << at;
            }
            EXPECT_NEAR(glm::length(s.wi), 1.0f, 1e-5f) << at;
            EXPECT_NEAR(s.pdf, 1 - expectedF, 1e-5f) << at;
            // Radiance crossing into the denser medium is compressed by (1 / eta)^2.
            const float scale = fromOutside ? 1 / (eta * eta) : eta * eta;
            EXPECT_NEAR(throughput.g, scale, 1e-4f * scale) << at;
        }
    }
    const double sd = std::sqrt(expectedF * (1 - expectedF) / count);
    EXPECT_NEAR(static_cast<double>(reflected) / count, expectedF, kSigmas * sd + 1e-9) << at;
    if (expectedF == 1) {
        EXPECT_EQ(refracted, 0) << at;
    }
    // Glass has no non-specular part.
    BSDFSample s;
    EXPECT_FALSE(b.sample(wo, 0.5f, {0.5f, 0.5f}, true, &s));
    EXPECT_TRUE(isBlack(b.f(wo, mirror(wo, n))));
    EXPECT_EQ(b.pdf(wo, mirror(wo, n)), 0.0f);
}

TEST(SpecularDielectric, FromOutside) {
    for (float theta : {0.0f, 30.0f, 60.0f, 80.0f})
        checkGlass(directionAround(kShadingNormal, degrees(theta), 0.4f), true, theta);
}

TEST(SpecularDielectric, FromInside) {
    // 41.8 degrees is the critical angle for eta 1.5; 50 is past it (total reflection).
    for (float theta : {0.0f, 20.0f, 35.0f, 50.0f, 70.0f})
        checkGlass(directionAround(-kShadingNormal, degrees(theta), 0.4f), false, theta);
}

TEST(SpecularReflection, Mirror) {
    const RGB kr(0.9f, 0.5f, 0.1f);
    BSDF b(kShadingNormal, kShadingNormal);
    Lobe l;
    l.kind = Lobe::Kind::SpecularReflection;
    l.color = kr;
    b.add(l);
    EXPECT_TRUE(b.hasSpecular());
    EXPECT_FALSE(b.hasNonSpecular());
    for (const View& v : views()) {
        for (const glm::vec3& wo : {v.wo, -v.wo}) {
            BSDFSample s;
            ASSERT_TRUE(b.sample(wo, 0.3f, {0.2f, 0.7f}, false, &s)) << v.name;
            EXPECT_TRUE(s.specular);
            EXPECT_FALSE(s.transmission);
            EXPECT_LT(glm::length(s.wi - mirror(wo, kShadingNormal)), 1e-5f) << v.name;
            const RGB throughput = s.f * std::abs(glm::dot(s.wi, kShadingNormal)) / s.pdf;
            for (int ch = 0; ch < 3; ++ch) EXPECT_NEAR(throughput[ch], kr[ch], 1e-4f) << v.name;
            EXPECT_FALSE(b.sample(wo, 0.3f, {0.2f, 0.7f}, true, &s));
            EXPECT_TRUE(isBlack(b.f(wo, mirror(wo, kShadingNormal))));
        }
    }
}

TEST(SpecularReflection, PolishedConductor) {
    BSDF b(kShadingNormal, kShadingNormal);
    Lobe l;
    l.kind = Lobe::Kind::SpecularConductor;
    l.color = RGB(1.0f);
    l.eta = copperEta();
    l.k = copperK();
    b.add(l);
    for (const View& v : views()) {
        BSDFSample s;
        ASSERT_TRUE(b.sample(v.wo, 0.5f, {0.5f, 0.5f}, false, &s));
        const float c = glm::dot(s.wi, kShadingNormal);
        EXPECT_LT(glm::length(s.wi - mirror(v.wo, kShadingNormal)), 1e-5f);
        const RGB expected = fresnelConductor(c, l.eta, l.k);
        const RGB throughput = s.f * c / s.pdf;
        for (int ch = 0; ch < 3; ++ch) EXPECT_NEAR(throughput[ch], expected[ch], 1e-4f);
    }
}

TEST(BSDF, MixedSpecularAndDiffuseSampling) {
    // Lambert plus a mirror, sampled with specular lobes: an unbiased estimate of Kd + Kr.
    const RGB kd(0.3f, 0.2f, 0.1f), kr(0.4f, 0.5f, 0.6f);
    BSDF b(kShadingNormal, kShadingNormal);
    b.add(lambert(kd));
    Lobe m;
    m.kind = Lobe::Kind::SpecularReflection;
    m.color = kr;
    b.add(m);
    EXPECT_TRUE(b.hasSpecular());
    EXPECT_TRUE(b.hasNonSpecular());
    for (const View& v : views()) {
        Uniform u(808);
        Estimate3 albedo;
        long specular = 0;
        for (int k = 0; k < kMonteCarloSamples; ++k) {
            BSDFSample s;
            const float uLobe = u.next();
            if (!b.sample(v.wo, uLobe, u.next2(), false, &s)) {
                albedo.add(RGB(0.0f));
                continue;
            }
            if (s.specular) ++specular;
            albedo.add(s.f * std::abs(glm::dot(s.wi, kShadingNormal)) / s.pdf);
        }
        for (int ch = 0; ch < 3; ++ch)
            EXPECT_NEAR(albedo.c[ch].mean(), kd[ch] + kr[ch], kSigmas * albedo.c[ch].error())
                << v.name;
        const double sd = std::sqrt(0.25 / kMonteCarloSamples);
        EXPECT_NEAR(static_cast<double>(specular) / kMonteCarloSamples, 0.5, kSigmas * sd);
    }
}

TEST(BSDF, EmptyAndFull) {
    BSDF b(kShadingNormal, kShadingNormal);
    BSDFSample s;
    EXPECT_EQ(b.lobeCount(), 0);
    EXPECT_FALSE(b.sample(kShadingNormal, 0.5f, {0.5f, 0.5f}, false, &s));
    EXPECT_TRUE(isBlack(b.f(kShadingNormal, kShadingNormal)));
    b.add(lambert(RGB(0.5f)));
    b.add(lambert(RGB(0.5f)));
    b.add(lambert(RGB(0.5f)));  // beyond the two lobes a BSDF holds: ignored
    EXPECT_EQ(b.lobeCount(), 2);
    EXPECT_NEAR(b.f(kShadingNormal, kShadingNormal).r, 1.0f * kInvPi, 1e-6f);
}

TEST(TrowbridgeReitz, DistributionIsNormalized) {
    // The projected microfacet area is the macro surface: integral of D(wh) cos(theta_h) = 1.
    for (float alpha : {0.05f, 0.3f, 0.8f}) {
        const TrowbridgeReitz d{alpha};
        Uniform u(909);
        Estimate projected;
        long within1 = 0, within3 = 0;
        for (int k = 0; k < kMonteCarloSamples; ++k) {
            const glm::vec3 wh = uniformHemisphere(u.next2());
            projected.add(d.D(wh) * wh.z / kUniformHemispherePdf);
            // sampleWh follows D cos, whose CDF is P(tan theta < T) = T^2 / (alpha^2 + T^2).
            const glm::vec3 s = d.sampleWh(u.next2());
            ASSERT_NEAR(glm::length(s), 1.0f, 1e-5f);
            ASSERT_GE(s.z, 0.0f);
            const float tanTheta = std::sqrt(std::max(0.0f, 1 - s.z * s.z)) / s.z;
            if (tanTheta < alpha) ++within1;
            if (tanTheta < 3 * alpha) ++within3;
        }
        EXPECT_NEAR(projected.mean(), 1.0, kSigmas * projected.error()) << alpha;
        const double n = kMonteCarloSamples;
        EXPECT_NEAR(within1 / n, 0.5, kSigmas * std::sqrt(0.25 / n)) << alpha;
        EXPECT_NEAR(within3 / n, 0.9, kSigmas * std::sqrt(0.09 / n)) << alpha;
        // G1 of a direction: masking reduces, never increases, the visible area.
        EXPECT_FLOAT_EQ(d.G(glm::vec3(0, 0, 1), glm::vec3(0, 0, 1)), 1.0f);
        const glm::vec3 grazing = glm::normalize(glm::vec3(1, 0, 0.1f));
        EXPECT_LT(d.G(grazing, glm::vec3(0, 0, 1)), 1.0f);
        EXPECT_GT(d.G(grazing, glm::vec3(0, 0, 1)), 0.0f);
    }
}

}  // namespace
}  // namespace pbrt
