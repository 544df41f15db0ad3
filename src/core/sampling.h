// Random numbers and the tiling of an image into sample blocks, shared by the samplers.
#pragma once

#include <algorithm>
#include <cstdint>

#include "core/plugin.h"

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

}  // namespace pbrt
