#include "core/vismap/vismap_film.h"

#include <algorithm>
#include <atomic>
#include <limits>
#include <memory>
#include <mutex>
#include <stdexcept>

#include "core/image/image_io.h"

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

// A frame takes blocks of samples (into the accumulator) or beam samples (their values: a byte
// a texel for a binary map, a float for a coverage map), each allocated on first use, so that a
// batch of GL frames holds no more than its readback.
class VismapFilmFrame final : public FilmFrame {
  public:
    VismapFilmFrame(const VismapFilm::Settings& settings, std::string path, BundleWriter* bundle,
                    const FrameContext& frame)
        : settings_(settings),
          path_(std::move(path)),
          bundle_(bundle),
          cameraToWorld_(frame.cameraToWorld),
          index_(frame.index),
          faces_(static_cast<int>(vismapFaceCount(settings.type))) {}

    void addBlock(const SampleBlock& block, const ValueBlock& values) override {
        if (beamsMade_)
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
        const size_t texels = static_cast<size_t>(faces_) * w * h;
        std::call_once(beamMade_, [&] {
            if (coverage())
                coverage_.assign(texels, 0.0f);
            else
                binary_.assign(texels, 0);
            beamsMade_ = true;
        });
        const float* v = beam.values.data();
        for (int y = beam.y0; y < beam.y1; ++y) {
            const size_t row = (static_cast<size_t>(beam.face) * h + y) * w;
            for (int x = beam.x0; x < beam.x1; ++x, ++v) {
                if (coverage())
                    coverage_[row + x] = *v;
                else
                    binary_[row + x] = *v >= 0.5f ? 1 : 0;
            }
        }
    }

    void setIntegrals(const FrameIntegrals& integrals) override { integrals_ = integrals; }

    std::vector<std::string> write() override {
        if (bundle_) return bundle_->add(index_, encodeVismap(finish()));
        writeVismapFile(path_, finish());
        return {path_};
    }

  private:
    bool coverage() const { return settings_.encoding == VismapTexelEncoding::CoverageFloat; }

    Vismap finish() const {
        const VismapFrameType type = settings_.type;
        const uint32_t w = settings_.width, h = settings_.height;
        const size_t perFace = static_cast<size_t>(w) * h;
        if (coverage()) {
            Vismap map = makeCoverageVismap(type, w, h, 0.0f);
            setVismapFrame(map.header, cameraToWorld_, index_);
            map.header.exactVisible = integrals_.visible;
            map.header.exactCosineWeighted = integrals_.cosineWeightedVisible;
            for (int f = 0; f < faces_; ++f)
                for (size_t t = 0; t < perFace; ++t) {
                    const size_t k = f * perFace + t;
                    map.coverage[f][t] = accumulator_        ? accumulator_->mean(k)
                                         : coverage_.empty() ? 0.0f
                                                             : coverage_[k];
                }
            // Below-horizon texels: the writer forces them to 0; it reads only the coverage.
            return map;
        }
        // The accumulator's own rule (2 * sum >= count) is the one the binary films always had.
        if (accumulator_) return accumulator_->finish(cameraToWorld_, index_);
        Vismap map = makeVismap(type, w, h, 0);
        setVismapFrame(map.header, cameraToWorld_, index_);
        if (!binary_.empty())
            for (int f = 0; f < faces_; ++f)
                std::copy(binary_.begin() + f * perFace, binary_.begin() + (f + 1) * perFace,
                          map.faces[f].begin());
        vismapClearBelowHorizon(map);
        return map;
    }

    const VismapFilm::Settings& settings_;
    std::string path_;
    BundleWriter* bundle_;
    Mat4 cameraToWorld_;
    int64_t index_;
    int faces_;
    std::once_flag accumulatorMade_, beamMade_;
    std::unique_ptr<VismapAccumulator> accumulator_;
    std::atomic<bool> beamsMade_{false};
    std::vector<uint8_t> binary_;  // 1 visible, 0 blocked or not reached
    std::vector<float> coverage_;  // the visible fraction; 0 where not reached
    FrameIntegrals integrals_;
};

}  // namespace

uint64_t VismapFilm::frameBytes(VismapFrameType type, uint32_t width, uint32_t height) {
    // 8 bytes a texel to accumulate (or 4 for a coverage beam value), 4 for a coverage map and
    // 1 for its binary view: 13 at most.
    return vismapFaceCount(type) * static_cast<uint64_t>(width) * height * 13;
}

ImageGeometry VismapFilm::geometry() const {
    const int w = static_cast<int>(settings_.width), h = static_cast<int>(settings_.height);
    return {w, h, 0, 0, w, h};
}

VismapFilm::VismapFilm(Settings settings) : settings_(std::move(settings)) {
    if (isBundlePath(settings_.filename))
        bundle_ = std::make_shared<BundleWriter>(settings_.filename);
}

std::unique_ptr<FilmFrame> VismapFilm::beginFrame(const FrameContext& frame) const {
    return std::make_unique<VismapFilmFrame>(
        settings_, bundle_ ? std::string() : insertFileSuffix(settings_.filename, frame.fileSuffix),
        bundle_.get(), frame);
}

std::vector<std::string> VismapFilm::frameFiles(const FrameContext& frame) const {
    if (bundle_) return {bundle_->chunkPathFor(frame.index)};
    return {insertFileSuffix(settings_.filename, frame.fileSuffix)};
}

bool VismapFilm::frameFileComplete(const std::string& path, const FrameContext& frame) const {
    if (!bundle_)
        return vismapFileHoldsFrame(path, settings_.type, settings_.width, settings_.height,
                                    frame.index, frame.cameraToWorld, settings_.encoding);
    try {
        const std::optional<std::string> bytes = bundle_->existingFrame(frame.index);
        return bytes && vismapHoldsFrame(decodeVismap(*bytes, path), settings_.type,
                                         settings_.width, settings_.height, frame.index,
                                         frame.cameraToWorld, settings_.encoding);
    } catch (const std::exception&) {
        return false;
    }
}

void VismapFilm::beginRun(int64_t begin, int64_t end) {
    if (bundle_) bundle_->beginRun(begin, end);
}

void VismapFilm::willRender(const std::vector<int64_t>& frames) {
    if (bundle_) bundle_->willRender(frames);
}

std::vector<std::string> VismapFilm::endRun() {
    return bundle_ ? bundle_->finish() : std::vector<std::string>{};
}

}  // namespace pbrt
