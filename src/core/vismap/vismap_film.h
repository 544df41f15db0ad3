// The vismap films' one implementation, behind the "vismap" (an image) and "hemicube_vismap"
// (hemicube faces or cube maps) plugins: each frame accumulates blocks of samples or beam
// samples into its texels and writes one vismap (docs/formats.md), binary or coverage, as its
// own file (base.<frame>.ext) or, for a filename ending in ".vismaps", into a bundle
// (core/vismap/bundle.h); the film names each frame's file and judges, for --resume, whether
// it holds the frame whole.
//   Blocks of samples: a texel is the mean of its samples, binarized at 1/2 (binary), or the
//   mean itself (coverage).
//   Beam samples: a texel is its value, binarized at 1/2 (binary), or the value (coverage).
// Texels that nothing reached are 0, as are the below-horizon texels of a local frame.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/geometry/transform.h"
#include "core/plugin/plugin.h"
#include "core/vismap/bundle.h"
#include "core/vismap/vismap.h"

namespace pbrt {

// Sums and counts of the samples of every texel of a frame (one image or cube faces). Texels
// of different blocks are disjoint, so add() needs no lock when each block touches only its own.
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
    // Texel k (face-major) as the mean of its samples; 0 where none arrived.
    float mean(size_t k) const { return count_[k] ? sum_[k] / static_cast<float>(count_[k]) : 0; }

  private:
    VismapFrameType type_;
    uint32_t width_, height_;
    int faces_;
    std::vector<float> sum_;
    std::vector<uint32_t> count_;
};

class VismapFilm : public Film {
  public:
    struct Settings {
        VismapFrameType type = VismapFrameType::Image;
        uint32_t width = 0, height = 0;  // per face
        std::string filename;            // a sequence's frames insert their suffix
        // CoverageFloat when the integrator's values are visible fractions
        // (Capability::CoverageValues), else BinaryRle.
        VismapTexelEncoding encoding = VismapTexelEncoding::BinaryRle;
    };
    explicit VismapFilm(Settings settings);

    // Bytes a frame takes while it is accumulated and written (for the films' memory checks).
    static uint64_t frameBytes(VismapFrameType type, uint32_t width, uint32_t height);

    ImageGeometry geometry() const override;
    std::unique_ptr<FilmFrame> beginFrame(const FrameContext& frame) const override;
    std::vector<std::string> frameFiles(const FrameContext& frame) const override;
    bool frameFileComplete(const std::string& path, const FrameContext& frame) const override;
    void beginRun(int64_t begin, int64_t end) override;
    void willRender(const std::vector<int64_t>& frames) override;
    std::vector<std::string> endRun() override;

  private:
    Settings settings_;
    std::shared_ptr<BundleWriter> bundle_;  // for a filename ending in ".vismaps"
};

}  // namespace pbrt
