#include "core/vismap_accumulator.h"

namespace pbrt {

VismapAccumulator::VismapAccumulator(VismapFrameType type, uint32_t width, uint32_t height)
    : type_(type),
      width_(width),
      height_(height),
      faces_(static_cast<int>(vismapFaceCount(type))),
      sum_(static_cast<size_t>(faces_) * width * height, 0.0f),
      count_(sum_.size(), 0) {}

Vismap VismapAccumulator::finish(const Mat4& cameraToWorld, int64_t frameIndex) const {
    Vismap map = makeVismap(type_, width_, height_, 0);
    setVismapFrame(map.header, cameraToWorld, frameIndex);
    const size_t perFace = static_cast<size_t>(width_) * height_;
    for (int f = 0; f < faces_; ++f)
        for (size_t t = 0; t < perFace; ++t) {
            size_t k = f * perFace + t;
            map.faces[f][t] = (count_[k] > 0 && 2 * sum_[k] >= count_[k]) ? 1 : 0;
        }
    vismapClearBelowHorizon(map);
    return map;
}

}  // namespace pbrt
