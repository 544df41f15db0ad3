// Padded, scrambled (0,2)-sequences: the low-discrepancy dimensions behind
// lowDiscrepancySample (see sampling.h).
//
// Each pair of dimensions (2k, 2k+1) is the 2D (0,2)-sequence whose first coordinate is the van
// der Corput sequence (the index's bits reversed) and whose second is the second Sobol
// dimension. Its first 2^m points form a (0,m,2)-net. A pixel's samples use the first `count`
// points of every pair; which point a sample gets is a permutation of its index that differs
// per pixel and pair ("padding": the pairs are decorrelated from each other), and each
// coordinate is then nested-scrambled (Owen), which keeps the net property, makes each point
// uniformly distributed on [0,1)^2 (so estimates are unbiased, whatever the count) and
// decorrelates pixels.
#include "core/plugin/sampling.h"

namespace pbrt {

namespace ld {

namespace {

uint32_t reverseBits(uint32_t v) {
    v = ((v >> 1) & 0x55555555u) | ((v & 0x55555555u) << 1);
    v = ((v >> 2) & 0x33333333u) | ((v & 0x33333333u) << 2);
    v = ((v >> 4) & 0x0f0f0f0fu) | ((v & 0x0f0f0f0fu) << 4);
    v = ((v >> 8) & 0x00ff00ffu) | ((v & 0x00ff00ffu) << 8);
    return (v >> 16) | (v << 16);
}

// The generator matrix of the second Sobol dimension, one 32-bit column per index bit, the
// first output digit in the most significant bit. The primitive polynomial x + 1 (degree 1,
// initial direction number m1 = 1) gives the recurrence v_i = v_{i-1} xor (v_{i-1} >> 1) from
// v_0 = 1/2: column i holds binomial(i, r) mod 2 in digit r, the upper-triangular Pascal matrix
// mod 2.
struct SobolSecondMatrix {
    uint32_t columns[32];
    constexpr SobolSecondMatrix() : columns() {
        uint32_t v = 0x80000000u;
        for (int i = 0; i < 32; ++i) {
            columns[i] = v;
            v ^= v >> 1;
        }
    }
};
constexpr SobolSecondMatrix kSobolSecond;

// Round constants: fractional parts of square roots of small primes (arbitrary, fixed).
constexpr uint32_t kEven1 = 0x6a09e666u;  // sqrt(2), last bit cleared
constexpr uint32_t kEven2 = 0xbb67ae84u;  // sqrt(3), last bit cleared
constexpr uint32_t kEven3 = 0x3c6ef372u;  // sqrt(5)
constexpr uint32_t kOdd1 = 0xa54ff53bu;   // sqrt(7), last bit set
constexpr uint32_t kOdd2 = 0x510e527fu;   // sqrt(11)

uint32_t low32(uint64_t v) {
    return static_cast<uint32_t>(v);
}
uint32_t high32(uint64_t v) {
    return static_cast<uint32_t>(v >> 32);
}

}  // namespace

uint32_t vanDerCorput(uint32_t j) {
    return reverseBits(j);
}

uint32_t sobolSecond(uint32_t j) {
    uint32_t v = 0;
    for (int i = 0; j != 0; ++i, j >>= 1)
        if (j & 1u) v ^= kSobolSecond.columns[i];
    return v;
}

uint32_t permuteIndex(uint32_t index, uint32_t count, uint64_t seed) {
    if (count <= 1) return 0;
    // The smallest all-ones mask covering count - 1: the hash below is a bijection on
    // [0, mask], and cycle walking (apply it again while the value is >= count) turns it into
    // a bijection on [0, count). At most half the values lie outside, so walks are short.
    uint32_t mask = count - 1;
    mask |= mask >> 1;
    mask |= mask >> 2;
    mask |= mask >> 4;
    mask |= mask >> 8;
    mask |= mask >> 16;
    const int bits = __builtin_popcount(mask);
    const int shiftA = std::max(1, (bits + 1) / 2);
    const int shiftB = std::max(1, (bits + 2) / 3);
    const uint32_t s0 = low32(seed), s1 = high32(seed);
    const uint32_t multiplier = (s1 | 1u) * kOdd1;  // odd
    const uint32_t offset = mixBits(seed) >> 17;
    uint32_t i = index;
    do {
        // Every step is a bijection on [0, mask]: xor with a constant, multiplication by an odd
        // number mod 2^bits, adding mod 2^bits, and x ^= x >> s.
        i ^= s0 & mask;
        i = (i * multiplier) & mask;
        i ^= i >> shiftA;
        i = (i + offset) & mask;
        i = (i * kOdd2) & mask;
        i ^= i >> shiftB;
        i ^= (s1 >> 7) & mask;
        i = (i * (multiplier ^ 0x9e3779b8u)) & mask;  // still odd
        i ^= i >> shiftA;
    } while (i >= count);
    return i;
}

uint32_t nestedScramble(uint32_t value, uint64_t seed) {
    // Reversed, digit k of the fraction is bit k: then x ^= x * even, x *= odd and x += c each
    // change bit k only by a function of bits below it (the digits before it) and of the seed,
    // which is exactly a nested scramble: points in the same elementary interval stay together.
    const uint32_t s0 = low32(seed), s1 = high32(seed);
    uint32_t x = reverseBits(value);
    x += s0;
    x ^= x * kEven1;
    x *= s1 | 1u;
    x ^= x * kEven2;
    x += s1 ^ (s0 >> 16);
    x ^= x * kEven3;
    x *= kOdd2;
    x ^= x * (s0 & ~1u);
    return reverseBits(x);
}

}  // namespace ld

namespace {

// One mixing round per seed (pixelHash is already well mixed): these run for every dimension
// of every sample, so they are kept cheap.
uint64_t permutationSeed(uint64_t pixelHash, uint32_t pair) {
    return mixBits(pixelHash ^ (0x7065726dULL + pair * 0x9e3779b97f4a7c15ULL));  // "perm"
}

uint64_t scrambleSeed(uint64_t pixelHash, uint32_t dimension) {
    return mixBits(pixelHash ^ (0x6f77656eULL + dimension * 0xd1b54a32d192ed03ULL));  // "owen"
}

// A 32-bit fraction as a float in [0, 1): its top 24 bits, exactly representable.
float toUnitFloat(uint32_t v) {
    return static_cast<float>(v >> 8) * (1.0f / 16777216.0f);
}

uint32_t pointIndex(uint32_t index, uint32_t count, uint32_t pair, uint64_t pixelHash) {
    // An index beyond the count (a caller that drew more samples than it announced) still gets
    // a point of the sequence, just not one of the permuted net.
    return index < count ? ld::permuteIndex(index, count, permutationSeed(pixelHash, pair)) : index;
}

}  // namespace

float lowDiscrepancySample(uint32_t index, uint32_t count, uint32_t dimension, uint64_t pixelHash) {
    const uint32_t pair = dimension >> 1;
    const uint32_t j = pointIndex(index, count, pair, pixelHash);
    const uint32_t v = (dimension & 1u) ? ld::sobolSecond(j) : ld::vanDerCorput(j);
    return toUnitFloat(ld::nestedScramble(v, scrambleSeed(pixelHash, dimension)));
}

glm::vec2 lowDiscrepancySample2D(uint32_t index, uint32_t count, uint32_t pair,
                                 uint64_t pixelHash) {
    const uint32_t j = pointIndex(index, count, pair, pixelHash);
    return {
        toUnitFloat(ld::nestedScramble(ld::vanDerCorput(j), scrambleSeed(pixelHash, 2 * pair))),
        toUnitFloat(ld::nestedScramble(ld::sobolSecond(j), scrambleSeed(pixelHash, 2 * pair + 1)))};
}

}  // namespace pbrt
