// The padded, scrambled (0,2)-sequences behind lowDiscrepancySample and SampleStream.
#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <utility>
#include <vector>

#include "core/plugin/sampling.h"

namespace pbrt {
namespace {

using Points = std::vector<std::pair<float, float>>;

Points pairPoints(uint32_t count, uint32_t pair, uint64_t pixelHash) {
    Points p;
    for (uint32_t i = 0; i < count; ++i)
        p.emplace_back(lowDiscrepancySample(i, count, 2 * pair, pixelHash),
                       lowDiscrepancySample(i, count, 2 * pair + 1, pixelHash));
    return p;
}

// Every elementary interval [i/2^a, (i+1)/2^a) x [j/2^b, (j+1)/2^b) with a + b = log2(count)
// holds exactly one point. Returns the first shape that fails, or "".
std::string netProblem(const Points& points) {
    int m = 0;
    while ((1u << m) < points.size()) ++m;
    if ((1u << m) != points.size()) return "count is not a power of two";
    for (int a = 0; a <= m; ++a) {
        const int b = m - a;
        std::vector<int> cells(points.size(), 0);
        for (const auto& [x, y] : points) {
            // Multiplying a float by a power of two is exact, so floor is the true cell.
            const int cx = static_cast<int>(std::floor(x * static_cast<float>(1 << a)));
            const int cy = static_cast<int>(std::floor(y * static_cast<float>(1 << b)));
            ++cells[static_cast<size_t>(cy) * (1u << a) + cx];
        }
        for (int c : cells)
            if (c != 1)
                return "2^" + std::to_string(a) + " x 2^" + std::to_string(b) + " cell with " +
                       std::to_string(c) + " points";
    }
    return "";
}

TEST(LowDiscrepancy, UnscrambledSequenceIsTheZeroTwoSequence) {
    // Bit reversal and the Pascal matrix mod 2: the first points of Sobol's first two
    // dimensions.
    const uint32_t x[] = {0x00000000u, 0x80000000u, 0x40000000u, 0xc0000000u, 0x20000000u};
    const uint32_t y[] = {0x00000000u, 0x80000000u, 0xc0000000u, 0x40000000u, 0xa0000000u};
    for (uint32_t j = 0; j < 5; ++j) {
        EXPECT_EQ(ld::vanDerCorput(j), x[j]) << j;
        EXPECT_EQ(ld::sobolSecond(j), y[j]) << j;
    }
    // Column i of the matrix holds binomial(i, r) mod 2 in digit r (the top bit is digit 0).
    for (uint32_t i = 0; i < 32; ++i) {
        const uint32_t column = ld::sobolSecond(1u << i);
        for (uint32_t r = 0; r < 32; ++r) {
            const bool odd = r <= i && ((r & i) == r);  // Lucas: binomial(i, r) odd
            EXPECT_EQ(((column >> (31 - r)) & 1u) != 0, odd) << "column " << i << " digit " << r;
        }
    }
    // Unscrambled, the first 2^m points are already a net.
    for (uint32_t count : {16u, 256u, 4096u}) {
        Points p;
        for (uint32_t j = 0; j < count; ++j)
            p.emplace_back(ld::vanDerCorput(j) * 0x1p-32f, ld::sobolSecond(j) * 0x1p-32f);
        EXPECT_EQ(netProblem(p), "") << count;
    }
}

TEST(LowDiscrepancy, PermutationIsABijectionForEveryCount) {
    for (uint32_t count : {1u, 2u, 3u, 5u, 16u, 17u, 100u, 256u, 1000u, 4096u}) {
        for (uint64_t seed : {0ULL, 1ULL, 0x123456789abcdefULL}) {
            std::vector<int> hits(count, 0);
            for (uint32_t i = 0; i < count; ++i) {
                const uint32_t j = ld::permuteIndex(i, count, seed);
                ASSERT_LT(j, count);
                ++hits[j];
            }
            for (uint32_t j = 0; j < count; ++j) EXPECT_EQ(hits[j], 1) << count << " " << j;
        }
    }
    // Different seeds give different permutations.
    std::set<std::vector<uint32_t>> seen;
    for (uint64_t seed = 0; seed < 50; ++seed) {
        std::vector<uint32_t> perm;
        for (uint32_t i = 0; i < 64; ++i)
            perm.push_back(ld::permuteIndex(i, 64, hashValues(seed, 1)));
        seen.insert(perm);
    }
    EXPECT_EQ(seen.size(), 50u);
}

TEST(LowDiscrepancy, ScrambleIsNested) {
    // Two fractions that share their first k digits still share them after scrambling, and the
    // digit after them still differs.
    for (uint64_t seed : {3ULL, 0xfeedfaceULL, 0xffffffffffffffffULL}) {
        Rng rng(seed, 7);
        for (int trial = 0; trial < 2000; ++trial) {
            const uint32_t a = rng.nextUint(), b = rng.nextUint();
            const uint32_t sa = ld::nestedScramble(a, seed), sb = ld::nestedScramble(b, seed);
            const int common = a == b ? 32 : __builtin_clz(a ^ b);
            const int after = sa == sb ? 32 : __builtin_clz(sa ^ sb);
            ASSERT_EQ(after, common) << std::hex << a << " " << b;
        }
    }
}

TEST(LowDiscrepancy, PairsOfOnePixelAreZeroTwoNets) {
    for (uint32_t count : {16u, 64u, 256u}) {
        for (uint64_t pixel : {uint64_t{1}, uint64_t{2}, pixelSequenceHash(5, 9, 3, -1, 0)}) {
            for (uint32_t pair : {0u, 1u, 2u, 3u, 7u}) {
                Points p = pairPoints(count, pair, pixel);
                EXPECT_EQ(netProblem(p), "")
                    << "count " << count << " pixel " << pixel << " pair " << pair;
            }
        }
    }
}

TEST(LowDiscrepancy, TwoDimensionalCallMatchesTheOneDimensionalOnes) {
    for (uint32_t i = 0; i < 32; ++i) {
        glm::vec2 v = lowDiscrepancySample2D(i, 32, 3, 99);
        EXPECT_EQ(v.x, lowDiscrepancySample(i, 32, 6, 99));
        EXPECT_EQ(v.y, lowDiscrepancySample(i, 32, 7, 99));
    }
}

TEST(LowDiscrepancy, PixelsAndPairsGetDifferentPointSets) {
    std::set<Points> sets;
    for (uint64_t pixel = 0; pixel < 8; ++pixel)
        for (uint32_t pair = 0; pair < 4; ++pair)
            sets.insert(
                pairPoints(64, pair, pixelSequenceHash(static_cast<int64_t>(pixel), 0, 0, -1, 0)));
    EXPECT_EQ(sets.size(), 32u);
    // The pairs of one pixel are not aligned with each other: sample i's x in pair 0 and pair 1
    // are uncorrelated (padding).
    const uint64_t h = pixelSequenceHash(3, 4, 0, -1, 0);
    double sum = 0;
    for (uint32_t i = 0; i < 256; ++i)
        sum +=
            (lowDiscrepancySample(i, 256, 0, h) - 0.5) * (lowDiscrepancySample(i, 256, 2, h) - 0.5);
    EXPECT_LT(std::abs(sum / 256 * 12), 0.25);  // a correlation coefficient
    // The seed and the frame change the sequence too.
    EXPECT_NE(pairPoints(16, 0, pixelSequenceHash(3, 4, 0, -1, 0)),
              pairPoints(16, 0, pixelSequenceHash(3, 4, 0, -1, 1)));
    EXPECT_NE(pairPoints(16, 0, pixelSequenceHash(3, 4, 0, -1, 0)),
              pairPoints(16, 0, pixelSequenceHash(3, 4, 1, -1, 0)));
}

TEST(LowDiscrepancy, ValuesLieInTheUnitInterval) {
    for (uint32_t count : {1u, 3u, 16u, 100u, 1024u}) {
        for (uint64_t pixel = 0; pixel < 64; ++pixel) {
            for (uint32_t i = 0; i < count; ++i) {
                for (uint32_t d = 0; d < 12; ++d) {
                    const float v = lowDiscrepancySample(i, count, d, hashValues(pixel, 5));
                    ASSERT_GE(v, 0.0f);
                    ASSERT_LT(v, 1.0f);
                }
            }
        }
    }
    // The extreme inputs, too (an index past the count is allowed).
    for (uint64_t h : {0ULL, ~0ULL})
        for (uint32_t i : {0u, 1u, 0xffffffffu}) {
            const float v = lowDiscrepancySample(i, 0xffffffffu, 1, h);
            EXPECT_GE(v, 0.0f);
            EXPECT_LT(v, 1.0f);
            EXPECT_LT(lowDiscrepancySample(i, 4, 0, h), 1.0f);
        }
}

// The RMS error of the per-pixel estimate of the integral of x*y (exactly 1/4) over many pixels.
double rmsError(uint32_t count, uint32_t pair, int pixels) {
    double squared = 0;
    for (int p = 0; p < pixels; ++p) {
        const uint64_t h = pixelSequenceHash(p % 37, p / 37, 0, -1, 0);
        double sum = 0;
        for (uint32_t i = 0; i < count; ++i)
            sum += static_cast<double>(lowDiscrepancySample(i, count, 2 * pair, h)) *
                   lowDiscrepancySample(i, count, 2 * pair + 1, h);
        const double e = sum / count - 0.25;
        squared += e * e;
    }
    return std::sqrt(squared / pixels);
}

TEST(LowDiscrepancy, SmoothIntegrandConvergesFasterThanIndependentSamples) {
    // Independent samples: var(xy) = 1/9 - 1/16 = 7/144, so the RMS error of a 256-sample mean
    // is sqrt(7/144/256) = 0.0138.
    const double independent = std::sqrt(7.0 / 144.0 / 256.0);
    for (uint32_t pair : {0u, 1u, 3u}) {
        const double e = rmsError(256, pair, 400);
        EXPECT_LT(e, 0.05 * independent) << "pair " << pair << ": " << e;
    }
}

TEST(LowDiscrepancy, OtherCountsStayUnbiased) {
    // Means over many pixels of x, y and x*y with counts that are not powers of two: unbiased
    // (each scrambled point is uniform), so the mean of the per-pixel estimates is within a few
    // standard errors of the integral.
    for (uint32_t count : {3u, 5u, 12u, 100u}) {
        const int pixels = 4000;
        double mx = 0, my = 0, mxy = 0;
        for (int p = 0; p < pixels; ++p) {
            const uint64_t h = pixelSequenceHash(p, 17, 2, -1, 0);
            for (uint32_t i = 0; i < count; ++i) {
                const double x = lowDiscrepancySample(i, count, 4, h);
                const double y = lowDiscrepancySample(i, count, 5, h);
                mx += x;
                my += y;
                mxy += x * y;
            }
        }
        const double n = static_cast<double>(pixels) * count;
        // Standard errors with independent samples (an upper bound for these): 0.29/sqrt(n),
        // 0.22/sqrt(n).
        EXPECT_NEAR(mx / n, 0.5, 4 * 0.29 / std::sqrt(n)) << count;
        EXPECT_NEAR(my / n, 0.5, 4 * 0.29 / std::sqrt(n)) << count;
        EXPECT_NEAR(mxy / n, 0.25, 4 * 0.22 / std::sqrt(n)) << count;
        // And it still does better than independent samples per pixel.
        EXPECT_LT(rmsError(count, 1, 400), std::sqrt(7.0 / 144.0 / count)) << count;
    }
}

TEST(LowDiscrepancy, SampleStreamContinuesThePixelsSequence) {
    SampleBlock block;
    block.samplesPerPixel = 16;
    block.sequence = SampleSequence::LowDiscrepancy;
    block.seed = 4;
    const uint64_t h = pixelSequenceHash(7, 3, 2, -1, 4);
    Points fifthPair;
    for (uint32_t s = 0; s < 16; ++s) {
        CameraSample cs;
        cs.imageX = 7.25f;
        cs.imageY = 3.75f;
        cs.pixelSample = s;
        SampleStream stream(block, cs, 2);
        EXPECT_EQ(stream.get1D(), lowDiscrepancySample(s, 16, 5, h));
        glm::vec2 u = stream.get2D();  // dimensions 6 and 7
        EXPECT_EQ(u.x, lowDiscrepancySample(s, 16, 6, h));
        EXPECT_EQ(u.y, lowDiscrepancySample(s, 16, 7, h));
        fifthPair.emplace_back(u.x, u.y);
    }
    EXPECT_EQ(netProblem(fifthPair), "");
}

TEST(LowDiscrepancy, PositionInPixelNeverRoundsIntoTheNextPixel) {
    const float almostOne = 1.0f - 0x1p-24f;
    for (int x : {0, 1, 511, 4095, 65535}) {
        const float p = positionInPixel(x, almostOne);
        EXPECT_LT(p, static_cast<float>(x + 1)) << x;
        EXPECT_EQ(static_cast<int>(std::floor(p)), x) << x;
        EXPECT_EQ(positionInPixel(x, 0.0f), static_cast<float>(x));
    }
}

}  // namespace
}  // namespace pbrt
