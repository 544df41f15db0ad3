#include "core/vismap_film.h"

#include <cmath>
#include <limits>
#include <memory>
#include <mutex>
#include <stdexcept>

#include "core/image_io.h"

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

namespace {

// A frame takes blocks of samples (into the accumulator) or beam samples (their values, NaN
// where none arrived), each allocated on first use: a batch of GL frames holds only the values.
class VismapFilmFrame final : public FilmFrame {
  public:
    VismapFilmFrame(const VismapFilm::Settings& settings, std::string path,
                    const FrameContext& frame)
        : settings_(settings),
          path_(std::move(path)),
          cameraToWorld_(frame.cameraToWorld),
          index_(frame.index),
          faces_(static_cast<int>(vismapFaceCount(settings.type))) {}

    void addBlock(const SampleBlock& block, const ValueBlock& values) override {
        if (!beam_.empty())
            throw std::logic_error("vismap film: a frame takes blocks or beam samples, not both");
        // Blocks of one frame arrive concurrently: the accumulator is made before the first.
        std::call_once(accumulatorMade_, [&] {
            accumulator_ = std::make_unique<VismapAccumulator>(settings_.type, settings_.width,
                                                               settings_.height);
        });
        const int face = settings_.type == VismapFrameType::Image ? 0 : block.face;
        for (size_t k = 0; k < block.samples.size(); ++k)
            accumulator_->add(face, static_cast<int>(block.samples[k].imageX),
                              static_cast<int>(block.samples[k].imageY), values.values[k].x);
    }

    void addBeam(const BeamSample& beam) override {
        if (accumulator_)
            throw std::logic_error("vismap film: a frame takes blocks or beam samples, not both");
        const int w = static_cast<int>(settings_.width), h = static_cast<int>(settings_.height);
        if (beam.face < 0 || beam.face >= faces_ || beam.x0 < 0 || beam.y0 < 0 || beam.x1 > w ||
            beam.y1 > h || beam.x0 > beam.x1 || beam.y0 > beam.y1 ||
            beam.values.size() != static_cast<size_t>(beam.x1 - beam.x0) * (beam.y1 - beam.y0))
            throw std::logic_error("vismap film: a beam sample outside the frame's texels");
        std::call_once(beamMade_, [&] {
            beam_.assign(static_cast<size_t>(faces_) * w * h,
                         std::numeric_limits<float>::quiet_NaN());
        });
        const float* v = beam.values.data();
        for (int y = beam.y0; y < beam.y1; ++y) {
            float* row = &beam_[(static_cast<size_t>(beam.face) * h + y) * w];
            for (int x = beam.x0; x < beam.x1; ++x) row[x] = *v++;
        }
    }

    void setIntegrals(const FrameIntegrals& integrals) override { integrals_ = integrals; }

    std::vector<std::string> write() override {
        writeVismapFile(path_, finish());
        return {path_};
    }

  private:
    // The texel's value: its samples' mean, or its beam value; 0 where nothing arrived.
    float texel(size_t k) const {
        if (accumulator_) return accumulator_->mean(k);
        if (beam_.empty() || std::isnan(beam_[k])) return 0;
        return beam_[k];
    }

    Vismap finish() const {
        const VismapFrameType type = settings_.type;
        const uint32_t w = settings_.width, h = settings_.height;
        const size_t perFace = static_cast<size_t>(w) * h;
        if (settings_.encoding == VismapTexelEncoding::CoverageFloat) {
            Vismap map = makeCoverageVismap(type, w, h, 0.0f);
            setVismapFrame(map.header, cameraToWorld_, index_);
            map.header.exactVisible = integrals_.visible;
            map.header.exactCosineWeighted = integrals_.cosineWeightedVisible;
            for (int f = 0; f < faces_; ++f)
                for (size_t t = 0; t < perFace; ++t) map.coverage[f][t] = texel(f * perFace + t);
            // Below-horizon texels: the writer forces them to 0; it reads only the coverage.
            return map;
        }
        // The accumulator's own rule (2 * sum >= count) is the one the binary films always had.
        if (accumulator_) return accumulator_->finish(cameraToWorld_, index_);
        Vismap map = makeVismap(type, w, h, 0);
        setVismapFrame(map.header, cameraToWorld_, index_);
        for (int f = 0; f < faces_; ++f)
            for (size_t t = 0; t < perFace; ++t)
                map.faces[f][t] = texel(f * perFace + t) >= 0.5f ? 1 : 0;
        vismapClearBelowHorizon(map);
        return map;
    }

    const VismapFilm::Settings& settings_;
    std::string path_;
    Mat4 cameraToWorld_;
    int64_t index_;
    int faces_;
    std::once_flag accumulatorMade_, beamMade_;
    std::unique_ptr<VismapAccumulator> accumulator_;
    std::vector<float> beam_;
    FrameIntegrals integrals_;
};

}  // namespace

uint64_t VismapFilm::frameBytes(VismapFrameType type, uint32_t width, uint32_t height) {
    // 8 bytes a texel to accumulate (or 4 for a beam value), 4 for a coverage map and 1 for its
    // binary view: 13 at most.
    return vismapFaceCount(type) * static_cast<uint64_t>(width) * height * 13;
}

ImageGeometry VismapFilm::geometry() const {
    const int w = static_cast<int>(settings_.width), h = static_cast<int>(settings_.height);
    return {w, h, 0, 0, w, h};
}

std::unique_ptr<FilmFrame> VismapFilm::beginFrame(const FrameContext& frame) const {
    return std::make_unique<VismapFilmFrame>(
        settings_, insertFileSuffix(settings_.filename, frame.fileSuffix), frame);
}

std::vector<std::string> VismapFilm::frameFiles(const FrameContext& frame) const {
    return {insertFileSuffix(settings_.filename, frame.fileSuffix)};
}

bool VismapFilm::frameFileComplete(const std::string& path, const FrameContext& frame) const {
    return vismapFileHoldsFrame(path, settings_.type, settings_.width, settings_.height,
                                frame.index, frame.cameraToWorld, settings_.encoding);
}

}  // namespace pbrt
