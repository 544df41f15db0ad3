// Accumulates visibility samples into the texels of a vismap (one image or cube faces) and
// binarizes them: a texel is 1 (visible) when the mean of its samples is at least 1/2. Shared by
// the vismap films; texels of different blocks are disjoint, so add() needs no lock when each
// block touches only its own texels.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/plugin.h"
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

// The frame of a vismap film: samples of face blocks (block.face) or of an image (face 0) go
// to the texel under imageX/imageY; write() stores the binarized map as one vismap file.
class VismapFilmFrame final : public FilmFrame {
  public:
    VismapFilmFrame(VismapFrameType type, uint32_t width, uint32_t height, std::string path,
                    const FrameContext& frame)
        : accumulator_(type, width, height),
          image_(type == VismapFrameType::Image),
          path_(std::move(path)),
          cameraToWorld_(frame.cameraToWorld),
          index_(frame.index) {}

    void addBlock(const SampleBlock& block, const ValueBlock& values) override {
        const int face = image_ ? 0 : block.face;
        for (size_t k = 0; k < block.samples.size(); ++k)
            accumulator_.add(face, static_cast<int>(block.samples[k].imageX),
                             static_cast<int>(block.samples[k].imageY), values.values[k].x);
    }

    std::vector<std::string> write() override {
        writeVismapFile(path_, accumulator_.finish(cameraToWorld_, index_));
        return {path_};
    }

  private:
    VismapAccumulator accumulator_;
    bool image_;
    std::string path_;
    Mat4 cameraToWorld_;
    int index_;
};

}  // namespace pbrt
