// Random numbers and the tiling of an image into sample blocks, shared by the samplers.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>

#include <glm/vec2.hpp>

#include "core/plugin/plugin.h"

namespace pbrt {

// PCG32 (O'Neill 2014): small, fast, and reproducible from a (seed, stream) pair, so every
// block gets its own sequence and results do not depend on the thread count.
class Rng {
  public:
    Rng(uint64_t seed, uint64_t stream) { reseed(seed, stream); }
    void reseed(uint64_t seed, uint64_t stream) {
        state_ = 0;
        increment_ = (stream << 1u) | 1u;
        nextUint();
        state_ += seed;
        nextUint();
    }
    uint32_t nextUint() {
        uint64_t old = state_;
        state_ = old * 6364136223846793005ULL + increment_;
        uint32_t shifted = static_cast<uint32_t>(((old >> 18u) ^ old) >> 27u);
        uint32_t rotation = static_cast<uint32_t>(old >> 59u);
        return (shifted >> rotation) | (shifted << ((-rotation) & 31u));
    }
    // Uniform in [0, 1).
    float nextFloat() { return static_cast<float>(nextUint() >> 8) * (1.0f / 16777216.0f); }

  private:
    uint64_t state_ = 0, increment_ = 1;
};

// The film's pixel bounds cut into square tiles, in scanline order.
class TileGrid {
  public:
    static constexpr int kTileSize = 16;
    void configure(const ImageGeometry& film) {
        film_ = film;
        tilesX_ = (film.x1 - film.x0 + kTileSize - 1) / kTileSize;
        tilesY_ = (film.y1 - film.y0 + kTileSize - 1) / kTileSize;
    }
    int count() const { return tilesX_ * tilesY_; }
    // Pixel bounds of tile `index`.
    void bounds(int index, SampleBlock& block) const {
        int tx = index % tilesX_, ty = index / tilesX_;
        block.index = index;
        block.x0 = film_.x0 + tx * kTileSize;
        block.y0 = film_.y0 + ty * kTileSize;
        block.x1 = std::min(block.x0 + kTileSize, film_.x1);
        block.y1 = std::min(block.y0 + kTileSize, film_.y1);
        block.face = -1;
    }
    int64_t pixelCount() const {
        return static_cast<int64_t>(film_.x1 - film_.x0) * (film_.y1 - film_.y0);
    }

  private:
    ImageGeometry film_;
    int tilesX_ = 0, tilesY_ = 0;
};

// A seed unique to (frame, block).
inline uint64_t blockSeed(int frame, int block) {
    uint64_t z =
        (static_cast<uint64_t>(static_cast<uint32_t>(frame)) << 32) ^ static_cast<uint32_t>(block);
    z += 0x9e3779b97f4a7c15ULL;  // splitmix64 finalizer
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
}

// A 64-bit mix of up to four values (splitmix64 rounds): seeds that differ in any input give
// unrelated streams.
inline uint64_t mixBits(uint64_t v) {
    v ^= v >> 31;
    v *= 0x7fb5d329728ea185ULL;
    v ^= v >> 27;
    v *= 0x81dadef4bc2dd44dULL;
    v ^= v >> 33;
    return v;
}
inline uint64_t hashValues(uint64_t a, uint64_t b, uint64_t c = 0, uint64_t d = 0) {
    uint64_t h = mixBits(a + 0x9e3779b97f4a7c15ULL);
    h = mixBits(h ^ (b + 0x632be59bd9b4e019ULL));
    h = mixBits(h ^ (c + 0x8cb92ba72f3d8dd7ULL));
    return mixBits(h ^ (d + 0xd6e8feb86659fd93ULL));
}

// The seed of one pixel's sequence: the sampler that places the camera dimensions and the
// SampleStream that draws the integrator's further dimensions both use it, so the two agree.
// `face` is the hemicube face (-1 for image blocks), `seed` the sampler's seed parameter.
inline uint64_t pixelSequenceHash(int64_t pixelX, int64_t pixelY, int frame, int face,
                                  uint32_t seed) {
    return hashValues(static_cast<uint64_t>(pixelX), static_cast<uint64_t>(pixelY),
                      (static_cast<uint64_t>(static_cast<uint32_t>(frame)) << 32) |
                          static_cast<uint32_t>(std::max(face, -1) + 1),
                      seed);
}

// pixel + offset (offset in [0,1)) as a float that still lies in the pixel: near 1, the float
// sum of a large pixel coordinate and the offset would round up into the next pixel.
inline float positionInPixel(int pixel, float offset) {
    const float p = static_cast<float>(pixel) + offset;
    const float end = static_cast<float>(pixel + 1);
    return p < end ? p : std::nextafter(end, static_cast<float>(pixel));
}

// Dimension `dimension` of sample `index` (of `count` in its pixel) of a padded, scrambled
// low-discrepancy sequence, decorrelated between pixels and dimensions by `pixelHash`.
// Dimensions are taken in pairs (2k, 2k+1), each pair a (0,2)-sequence over the pixel's samples:
// for a power-of-two count, the count points of one pair form a (0,2)-net (every elementary
// interval of area 1/count holds one). Other counts still give unbiased, well spread values.
// Always in [0, 1).
float lowDiscrepancySample(uint32_t index, uint32_t count, uint32_t dimension, uint64_t pixelHash);
// Both dimensions of pair `pair` at once (dimensions 2 pair and 2 pair + 1): the same values as
// two lowDiscrepancySample calls, with the shared index permutation computed once.
glm::vec2 lowDiscrepancySample2D(uint32_t index, uint32_t count, uint32_t pair, uint64_t pixelHash);

// The pieces of lowDiscrepancySample, exposed for tests.
namespace ld {
// Point j of the 2D (0,2)-sequence as 32-bit fractions: x = van der Corput (bit reversal),
// y = the second Sobol dimension.
uint32_t vanDerCorput(uint32_t j);
uint32_t sobolSecond(uint32_t j);
// A pseudo-random permutation of [0, count) evaluated per element (cycle-walking a bijective
// hash on the next power of two): index -> its image, for index < count.
uint32_t permuteIndex(uint32_t index, uint32_t count, uint64_t seed);
// A nested uniform (Owen) scramble of a 32-bit fraction: each digit is flipped by a hash of the
// seed and of the digits before it.
uint32_t nestedScramble(uint32_t value, uint64_t seed);
}  // namespace ld

// The further dimensions of one camera sample, for integrators: light and BSDF samples, Russian
// roulette. Dimensions 0-4 are the camera's (pixel position, lens, time); the stream starts
// after them. Deterministic for (pixel, pixelSample, frame, seed): images do not depend on the
// thread count or on block order.
class SampleStream {
  public:
    static constexpr uint32_t kFirstDimension = 5;

    SampleStream(const SampleBlock& block, const CameraSample& sample, int frame)
        : sequence_(block.sequence),
          index_(sample.pixelSample),
          count_(static_cast<uint32_t>(std::max(block.samplesPerPixel, 1))),
          pixelHash_(pixelSequenceHash(static_cast<int64_t>(std::floor(sample.imageX)),
                                       static_cast<int64_t>(std::floor(sample.imageY)), frame,
                                       block.face, block.seed)),
          rng_(hashValues(pixelHash_, sample.pixelSample), 0x5a3b) {}

    float get1D() {
        const uint32_t d = dimension_++;
        if (sequence_ == SampleSequence::LowDiscrepancy)
            return lowDiscrepancySample(index_, count_, d, pixelHash_);
        return rng_.nextFloat();
    }
    glm::vec2 get2D() {
        // A pair starts on an even dimension so that its two values are one (0,2) point.
        if (dimension_ & 1u) ++dimension_;
        if (sequence_ == SampleSequence::LowDiscrepancy) {
            const uint32_t pair = dimension_ >> 1;
            dimension_ += 2;
            return lowDiscrepancySample2D(index_, count_, pair, pixelHash_);
        }
        dimension_ += 2;
        const float u = rng_.nextFloat();
        return {u, rng_.nextFloat()};
    }

  private:
    SampleSequence sequence_;
    uint32_t index_, count_;
    uint64_t pixelHash_;
    Rng rng_;
    uint32_t dimension_ = kFirstDimension;
};

}  // namespace pbrt
