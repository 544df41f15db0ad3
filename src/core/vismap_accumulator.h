// Accumulates visibility samples into the texels of a vismap (one image or cube faces) and
// binarizes them: a texel is 1 (visible) when the mean of its samples is at least 1/2. Shared by
// the vismap films; texels of different blocks are disjoint, so add() needs no lock when each
// block touches only its own texels.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/transform.h"
#include "core/vismap.h"

namespace pbrt {

class VismapAccumulator {
  public:
    VismapAccumulator(VismapFrameType type, uint32_t width, uint32_t height);

    // Adds a sample of value v (0..1) to texel (x, y) of face; out-of-range texels are ignored.
    void add(int face, int x, int y, float v) {
        if (face < 0 || face >= faces_ || x < 0 || y < 0 || static_cast<uint32_t>(x) >= width_ ||
            static_cast<uint32_t>(y) >= height_)
            return;
        size_t k = (static_cast<size_t>(face) * height_ + y) * width_ + x;
        sum_[k] += v;
        count_[k] += 1;
    }

    // The binarized map, with the frame's position, view (+z) and up (+y) taken from
    // cameraToWorld. Below-horizon texels of a local frame are 0.
    Vismap finish(const Mat4& cameraToWorld, int64_t frameIndex) const;

  private:
    VismapFrameType type_;
    uint32_t width_, height_;
    int faces_;
    std::vector<float> sum_;
    std::vector<uint32_t> count_;
};

}  // namespace pbrt
