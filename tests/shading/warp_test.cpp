// Sample warps, their densities, the piecewise-constant distributions and the shading frame.
//
// Monte Carlo tolerances are kSigmas (5) standard errors, estimated from the samples; bin
// counts are compared with their binomial standard deviation sqrt(N p (1 - p)).
#include "shading/warp.h"

#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "shading_test_util.h"

namespace pbrt {
namespace {

using test::Estimate;
using test::kSigmas;
using test::Uniform;

constexpr int kHistogramSamples = 200000;

// Expected count N p, allowed deviation kSigmas * sqrt(N p (1 - p)) + 1.
void expectBinomial(long observed, double probability, long n, const std::string& what) {
    const double expected = static_cast<double>(n) * probability;
    const double sd = std::sqrt(static_cast<double>(n) * probability * (1 - probability));
    EXPECT_NEAR(static_cast<double>(observed), expected, kSigmas * sd + 1.0) << what;
}

// ---------------------------------------------------------------------------------------------
// Distribution1D

TEST(Distribution1D, PdfIntegratesToOne) {
    const Distribution1D d({1, 0, 3, 2, 0, 4});
    // Piecewise constant: the midpoint rule over the pieces is exact.
    double integral = 0;
    for (int i = 0; i < d.count(); ++i) integral += d.pdf((i + 0.5f) / d.count()) / d.count();
    EXPECT_NEAR(integral, 1.0, 1e-6);
    EXPECT_FLOAT_EQ(d.integral(), 10.0f / 6.0f);
    double sum = 0;
    for (int i = 0; i < d.count(); ++i) sum += d.discreteProbability(i);
    EXPECT_NEAR(sum, 1.0, 1e-6);
}

TEST(Distribution1D, SampledPdfMatchesPdfOfThePoint) {
    const Distribution1D d({1, 0, 3, 2, 0, 4});
    Uniform u(1);
    for (int k = 0; k < 20000; ++k) {
        float pdf = -1;
        int offset = -1;
        const float x = d.sample(u.next(), &pdf, &offset);
        ASSERT_GE(x, 0.0f);
        ASSERT_LT(x, 1.0f);
        ASSERT_GT(pdf, 0.0f);
        EXPECT_FLOAT_EQ(pdf, d.pdf(x)) << "x " << x;
        EXPECT_EQ(offset, std::min(static_cast<int>(x * d.count()), d.count() - 1)) << "x " << x;
    }
}

// Every float u in [0, 1) (a sweep of all 2^24 values the Rng produces): the point returned
// lies in the piece reported, whose pdf is the one returned, and never in a zero piece.
TEST(Distribution1D, EveryUniformFloatLandsInItsPiece) {
    const Distribution1D d({0.3f, 0, 0.7f, 1e-3f, 0, 5, 0});
    long mismatches = 0, inZero = 0;
    float firstBad = -1;
    for (uint32_t k = 0; k < (1u << 24); ++k) {
        const float u = static_cast<float>(k) * (1.0f / 16777216.0f);
        float pdf = 0;
        int offset = -1;
        const float x = d.sample(u, &pdf, &offset);
        const int piece = std::min(static_cast<int>(x * d.count()), d.count() - 1);
        if (piece != offset || d.pdf(x) != pdf) {
            if (mismatches++ == 0) firstBad = u;
        }
        if (d.pdf(x) == 0) ++inZero;
    }
    EXPECT_EQ(mismatches, 0) << "first at u = " << firstBad;
    EXPECT_EQ(inZero, 0);
}

TEST(Distribution1D, HistogramMatchesTheFunction) {
    const std::vector<float> values = {1, 0, 3, 2, 0, 4, 0.5f, 8};
    const Distribution1D d(values);
    double total = 0;
    for (float v : values) total += v;
    std::vector<long> continuous(values.size(), 0), discrete(values.size(), 0);
    Uniform u(2);
    for (int k = 0; k < kHistogramSamples; ++k) {
        int offset = -1;
        const float x = d.sample(u.next(), nullptr, &offset);
        ++continuous[static_cast<size_t>(std::min(static_cast<int>(x * d.count()), 7))];
        float probability = 0;
        const int i = d.sampleDiscrete(u.next(), &probability);
        ++discrete[static_cast<size_t>(i)];
        EXPECT_NEAR(probability, values[static_cast<size_t>(i)] / total, 1e-6);
        EXPECT_NEAR(d.discreteProbability(i), probability, 1e-6);
    }
    for (size_t i = 0; i < values.size(); ++i) {
        const double p = values[i] / total;
        if (values[i] == 0) {
            EXPECT_EQ(continuous[i], 0) << "zero piece " << i << " sampled";
            EXPECT_EQ(discrete[i], 0) << "zero piece " << i << " sampled";
        } else {
            expectBinomial(continuous[i], p, kHistogramSamples, "piece " + std::to_string(i));
            expectBinomial(discrete[i], p, kHistogramSamples, "piece " + std::to_string(i));
        }
    }
}

TEST(Distribution1D, WithinAPieceTheSampleIsUniform) {
    // One piece of four: the position inside it must be uniform (4 sub-bins).
    const Distribution1D d({0, 0, 1, 0});
    std::vector<long> bins(4, 0);
    Uniform u(3);
    for (int k = 0; k < kHistogramSamples; ++k) {
        const float x = d.sample(u.next(), nullptr, nullptr);
        ASSERT_GE(x, 0.5f);
        ASSERT_LT(x, 0.75f);
        ++bins[static_cast<size_t>(std::min(static_cast<int>((x - 0.5f) * 16), 3))];
    }
    for (int b = 0; b < 4; ++b)
        expectBinomial(bins[static_cast<size_t>(b)], 0.25, kHistogramSamples,
                       "sub-bin " + std::to_string(b));
}

TEST(Distribution1D, AllZeroFallsBackToUniform) {
    const Distribution1D d({0, 0, 0, 0});
    std::vector<long> bins(4, 0);
    Uniform u(4);
    for (int k = 0; k < kHistogramSamples; ++k) {
        float pdf = 0;
        const float x = d.sample(u.next(), &pdf, nullptr);
        EXPECT_FLOAT_EQ(pdf, 1.0f);
        EXPECT_FLOAT_EQ(d.pdf(x), 1.0f);
        ++bins[static_cast<size_t>(std::min(static_cast<int>(x * 4), 3))];
    }
    for (int b = 0; b < 4; ++b)
        expectBinomial(bins[static_cast<size_t>(b)], 0.25, kHistogramSamples,
                       "bin " + std::to_string(b));
    float probability = 0;
    const int i = d.sampleDiscrete(0.6f, &probability);
    EXPECT_EQ(i, 2);
    EXPECT_FLOAT_EQ(probability, 0.25f);
    // The probability a discrete sample reports and the table's discrete probability agree.
    for (int k = 0; k < 4; ++k) EXPECT_FLOAT_EQ(d.discreteProbability(k), 0.25f) << k;
}

TEST(Distribution1D, EndpointsOfU) {
    const Distribution1D d({0, 2, 0, 1, 0});
    float pdf = 0;
    int offset = -1;
    const float x0 = d.sample(0.0f, &pdf, &offset);
    EXPECT_EQ(offset, 1);
    EXPECT_FLOAT_EQ(x0, 0.2f);
    EXPECT_FLOAT_EQ(pdf, 2.0f / 0.6f);
    const float x1 = d.sample(0.99999994f, &pdf, &offset);
    EXPECT_EQ(offset, 3);
    EXPECT_LT(x1, 0.8f);
    EXPECT_GE(x1, 0.6f);
    EXPECT_FLOAT_EQ(pdf, 1.0f / 0.6f);
    EXPECT_EQ(d.sampleDiscrete(0.0f, nullptr), 1);
    EXPECT_EQ(d.sampleDiscrete(0.99999994f, nullptr), 3);
}

// ---------------------------------------------------------------------------------------------
// Distribution2D

TEST(Distribution2D, PdfIntegratesToOneAndMatchesSamples) {
    const int nu = 4, nv = 3;
    const std::vector<float> values = {1, 2, 0, 1,  //
                                       0, 0, 0, 0,  // a zero row
                                       3, 0, 5, 0.25f};
    const Distribution2D d(values, nu, nv);
    double integral = 0, total = 0;
    for (int v = 0; v < nv; ++v)
        for (int x = 0; x < nu; ++x)
            integral += d.pdf({(x + 0.5f) / nu, (v + 0.5f) / nv}) / (nu * nv);
    for (float w : values) total += w;
    EXPECT_NEAR(integral, 1.0, 1e-6);

    std::vector<long> cells(values.size(), 0);
    Uniform u(5);
    for (int k = 0; k < kHistogramSamples; ++k) {
        float pdf = 0;
        const glm::vec2 p = d.sample(u.next2(), &pdf);
        ASSERT_GE(p.x, 0.0f);
        ASSERT_LT(p.x, 1.0f);
        ASSERT_GE(p.y, 0.0f);
        ASSERT_LT(p.y, 1.0f);
        ASSERT_GT(pdf, 0.0f);
        EXPECT_FLOAT_EQ(pdf, d.pdf(p)) << p.x << " " << p.y;
        const int cx = std::min(static_cast<int>(p.x * nu), nu - 1);
        const int cy = std::min(static_cast<int>(p.y * nv), nv - 1);
        ++cells[static_cast<size_t>(cy * nu + cx)];
    }
    for (size_t i = 0; i < values.size(); ++i) {
        if (values[i] == 0) {
            EXPECT_EQ(cells[i], 0) << "zero cell " << i << " sampled";
        } else {
            expectBinomial(cells[i], values[i] / total, kHistogramSamples,
                           "cell " + std::to_string(i));
        }
        // The density of a cell is its share of the total times the number of cells.
        const int cx = static_cast<int>(i) % nu, cy = static_cast<int>(i) / nu;
        EXPECT_NEAR(d.pdf({(cx + 0.5f) / nu, (cy + 0.5f) / nv}), values[i] / total * nu * nv, 1e-5);
    }
}

TEST(Distribution2D, AllZeroFallsBackToUniform) {
    const Distribution2D d(std::vector<float>(6, 0.0f), 3, 2);
    std::vector<long> cells(6, 0);
    Uniform u(6);
    for (int k = 0; k < kHistogramSamples; ++k) {
        float pdf = 0;
        const glm::vec2 p = d.sample(u.next2(), &pdf);
        EXPECT_FLOAT_EQ(pdf, 1.0f);
        EXPECT_FLOAT_EQ(d.pdf(p), 1.0f);
        ++cells[static_cast<size_t>(std::min(static_cast<int>(p.y * 2), 1) * 3 +
                                    std::min(static_cast<int>(p.x * 3), 2))];
    }
    for (int i = 0; i < 6; ++i)
        expectBinomial(cells[static_cast<size_t>(i)], 1.0 / 6, kHistogramSamples,
                       "cell " + std::to_string(i));
}

// ---------------------------------------------------------------------------------------------
// Direction warps. A density is checked by integrating it against an independent uniform
// sampler of the sphere (E_uniform[pdf(w) / (1 / 4 pi)] = 1) and by the fraction of samples
// falling in a cap, whose exact value follows from the density.

TEST(Warp, CosineHemisphere) {
    Uniform u(7);
    const int n = kHistogramSamples;
    long above = 0;
    Estimate integral, coverage;
    for (int k = 0; k < n; ++k) {
        const glm::vec3 w = cosineHemisphere(u.next2());
        ASSERT_NEAR(glm::length(w), 1.0f, 1e-5f);
        ASSERT_GE(w.z, 0.0f);
        if (w.z > 0.5f) ++above;
        // f = cos^2: integral over the hemisphere 2 pi / 3; f / pdf = pi cos is bounded.
        integral.add(w.z * w.z / (w.z * kInvPi));
        // The density, integrated with uniform-sphere samples: 1.
        const glm::vec3 s = uniformSphere(u.next2());
        coverage.add(s.z > 0 ? (s.z * kInvPi) / kUniformSpherePdf : 0.0);
    }
    // P(cos theta > c) = 1 - c^2 for density cos / pi.
    expectBinomial(above, 0.75, n, "cap z > 0.5");
    EXPECT_NEAR(integral.mean(), 2 * M_PI / 3, kSigmas * integral.error());
    EXPECT_NEAR(coverage.mean(), 1.0, kSigmas * coverage.error());
}

TEST(Warp, UniformSphereAndHemisphere) {
    Uniform u(8);
    const int n = kHistogramSamples;
    long cap = 0, octant = 0, hemiCap = 0;
    Estimate x2, z, hemiCoverage;
    for (int k = 0; k < n; ++k) {
        const glm::vec3 w = uniformSphere(u.next2());
        ASSERT_NEAR(glm::length(w), 1.0f, 1e-5f);
        if (w.z > 0.6f) ++cap;
        if (w.x > 0 && w.y > 0 && w.z > 0) ++octant;
        x2.add(w.x * w.x);
        z.add(w.z);
        const glm::vec3 h = uniformHemisphere(u.next2());
        ASSERT_NEAR(glm::length(h), 1.0f, 1e-5f);
        ASSERT_GE(h.z, 0.0f);
        if (h.z > 0.6f) ++hemiCap;
        const glm::vec3 s = uniformSphere(u.next2());
        hemiCoverage.add(s.z > 0 ? kUniformHemispherePdf / kUniformSpherePdf : 0.0);
    }
    expectBinomial(cap, 0.2, n, "sphere cap z > 0.6");  // (1 - c) / 2
    expectBinomial(octant, 0.125, n, "octant");
    expectBinomial(hemiCap, 0.4, n, "hemisphere cap z > 0.6");  // 1 - c
    EXPECT_NEAR(x2.mean(), 1.0 / 3, kSigmas * x2.error());
    EXPECT_NEAR(z.mean(), 0.0, kSigmas * z.error());
    EXPECT_NEAR(hemiCoverage.mean(), 1.0, kSigmas * hemiCoverage.error());
    EXPECT_NEAR(kUniformSpherePdf * 4 * M_PI, 1.0, 1e-6);
    EXPECT_NEAR(kUniformHemispherePdf * 2 * M_PI, 1.0, 1e-6);
}

TEST(Warp, UniformCone) {
    for (double cosMax : {0.99, 0.8, 0.0, -0.5}) {
        Uniform u(9);
        const int n = kHistogramSamples;
        const double c = 0.5 * (1 + cosMax);  // a sub-cap inside the cone
        const double pdf = 1 / (2 * M_PI * (1 - cosMax));
        long inner = 0;
        Estimate coverage;
        for (int k = 0; k < n; ++k) {
            const glm::vec3 w = uniformCone(u.next2(), cosMax);
            ASSERT_NEAR(glm::length(w), 1.0f, 1e-5f);
            ASSERT_GE(w.z, cosMax - 1e-6);
            if (w.z > c) ++inner;
            const glm::vec3 s = uniformSphere(u.next2());
            coverage.add(s.z >= cosMax ? pdf / kUniformSpherePdf : 0.0);
        }
        expectBinomial(inner, (1 - c) / (1 - cosMax), n, "cone " + std::to_string(cosMax));
        // E[1 / pdf] over the cone's samples is its solid angle, 2 pi (1 - cosMax): with a
        // constant density this is the density integrating to one over the domain.
        EXPECT_NEAR(coverage.mean(), 1.0, kSigmas * coverage.error() + 1e-9) << cosMax;
    }
}

TEST(Warp, ConcentricDiskAndTriangle) {
    Uniform u(10);
    const int n = kHistogramSamples;
    long inner = 0, corner = 0;
    Estimate b0, b1;
    for (int k = 0; k < n; ++k) {
        const glm::vec2 d = concentricDisk(u.next2());
        ASSERT_LE(glm::length(d), 1.0f + 1e-6f);
        if (glm::length(d) < 0.5f) ++inner;
        const glm::vec2 b = uniformTriangle(u.next2());
        ASSERT_GE(b.x, 0.0f);
        ASSERT_GE(b.y, 0.0f);
        ASSERT_LE(b.x + b.y, 1.0f + 1e-6f);
        if (b.x > 0.5f) ++corner;  // the sub-triangle at vertex 0: a quarter of the area
        b0.add(b.x);
        b1.add(b.y);
    }
    expectBinomial(inner, 0.25, n, "disk r < 1/2");
    expectBinomial(corner, 0.25, n, "triangle corner");
    EXPECT_NEAR(b0.mean(), 1.0 / 3, kSigmas * b0.error());
    EXPECT_NEAR(b1.mean(), 1.0 / 3, kSigmas * b1.error());
    EXPECT_EQ(concentricDisk({0.5f, 0.5f}), glm::vec2(0.0f));
}

TEST(Warp, PowerHeuristic) {
    EXPECT_FLOAT_EQ(powerHeuristic(1, 1), 0.5f);
    EXPECT_FLOAT_EQ(powerHeuristic(3, 1), 0.9f);
    EXPECT_FLOAT_EQ(powerHeuristic(1, 3) + powerHeuristic(3, 1), 1.0f);
    EXPECT_FLOAT_EQ(powerHeuristic(0, 0), 0.0f);
    EXPECT_FLOAT_EQ(powerHeuristic(2, 0), 1.0f);
}

// ---------------------------------------------------------------------------------------------
// ShadingFrame

void expectOrthonormalFrame(const glm::vec3& n) {
    const ShadingFrame f(n);
    const std::string at = "n = (" + std::to_string(n.x) + ", " + std::to_string(n.y) + ", " +
                           std::to_string(n.z) + ")";
    EXPECT_NEAR(glm::length(f.s), 1.0f, 1e-5f) << at;
    EXPECT_NEAR(glm::length(f.t), 1.0f, 1e-5f) << at;
    EXPECT_NEAR(glm::dot(f.s, f.t), 0.0f, 1e-5f) << at;
    EXPECT_NEAR(glm::dot(f.s, f.n), 0.0f, 1e-5f) << at;
    EXPECT_NEAR(glm::dot(f.t, f.n), 0.0f, 1e-5f) << at;
    // Right-handed: s x t = n.
    const glm::vec3 c = glm::cross(f.s, f.t);
    EXPECT_NEAR(glm::length(c - n), 0.0f, 1e-5f) << at;
    const glm::vec3 v(0.3f, -0.7f, 0.2f);
    EXPECT_NEAR(glm::length(f.toWorld(f.toLocal(v)) - v), 0.0f, 1e-5f) << at;
    EXPECT_NEAR(glm::length(f.toLocal(n) - glm::vec3(0, 0, 1)), 0.0f, 1e-5f) << at;
}

TEST(ShadingFrame, OrthonormalAndRightHanded) {
    for (const glm::vec3& n :
         {glm::vec3(0, 0, 1), glm::vec3(0, 0, -1), glm::vec3(1, 0, 0), glm::vec3(0, 1, 0),
          glm::vec3(-1, 0, 0), glm::vec3(0, -1, 0), glm::normalize(glm::vec3(1e-4f, 0, -1)),
          glm::normalize(glm::vec3(0, 1e-4f, -1)), glm::normalize(glm::vec3(1, 1, 1)),
          glm::normalize(glm::vec3(-0.3f, 0.2f, -0.9f))})
        expectOrthonormalFrame(n);
    Uniform u(11);
    for (int k = 0; k < 2000; ++k) expectOrthonormalFrame(uniformSphere(u.next2()));
    const ShadingFrame identity;
    EXPECT_EQ(identity.toWorld({1, 2, 3}), glm::vec3(1, 2, 3));
}

}  // namespace
}  // namespace pbrt
