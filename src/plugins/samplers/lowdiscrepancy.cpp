// The low-discrepancy sampler: padded, Owen-scrambled (0,2)-sequences in each pixel
// (core/plugin/sampling.h), in 16x16-pixel blocks. One source, built as several modules: the
// compile definitions PBRT_LD_SAMPLER_NAME and PBRT_LD_SAMPLER_PIXELSAMPLES pick the pbrt name it
// answers to ("lowdiscrepancy" of pbrt-v1/v2, "halton", "sobol", "zsobol" of pbrt-v3/v4) and
// that name's default sample count. Parameters: see info() below (the table is the only source).
#include <string>

#include "core/plugin/plugin.h"
#include "core/plugin/sampling.h"

#ifndef PBRT_LD_SAMPLER_NAME
#define PBRT_LD_SAMPLER_NAME "lowdiscrepancy"
#endif
#ifndef PBRT_LD_SAMPLER_PIXELSAMPLES
#define PBRT_LD_SAMPLER_PIXELSAMPLES 4
#endif

namespace pbrt {

namespace {

constexpr int kMaxPixelSamples = 1 << 20;

#define PBRT_LD_STRINGIFY2(x) #x
#define PBRT_LD_STRINGIFY(x) PBRT_LD_STRINGIFY2(x)

std::string detailsFor(const std::string& name) {
    std::string text =
        "Each pixel's samples use the first pixelsamples points of a 2D (0,2)-sequence (van "
        "der Corput and the second Sobol dimension) for every pair of dimensions: pixel "
        "position, lens, then time and the integrator's further dimensions (SampleStream). "
        "Which point a sample gets is permuted per pixel and pair, and every coordinate is "
        "Owen-scrambled from a hash of the pixel, frame, seed and dimension, so the "
        "samples of a pair form a (0,2)-net (every elementary interval of area "
        "1/pixelsamples holds one sample), estimates are unbiased and pixels are "
        "uncorrelated. A count that is not a power of two is rounded up to the next one.";
    if (name != "lowdiscrepancy")
        text += " pbrt's '" + name +
                "' sampler builds its points differently; this one converges alike, with "
                "other values.";
    return text;
}

}  // namespace

class LowDiscrepancySampler final : public Sampler {
  public:
    static const PluginInfo& info() {
        static const PluginInfo kInfo{
            PluginCategory::Sampler,
            PBRT_LD_SAMPLER_NAME,
            "Low-discrepancy samples in each pixel: padded, Owen-scrambled (0,2)-sequences "
            "(a power-of-two count per pixel), in 16x16-pixel blocks.",
            {{"integer", "pixelsamples", PBRT_LD_STRINGIFY(PBRT_LD_SAMPLER_PIXELSAMPLES),
              "samples per pixel, 1 to 1048576; one that is not a power of two is rounded up "
              "to the next power of two (with a warning): the (0,2)-nets need one"},
             {"integer", "seed", "0",
              "pbrt-v4: changes the scrambling of every pixel (another noise pattern, same "
              "convergence)"},
             {"string", "randomization", "",
              "pbrt-v4 (none, permutedigits, fastowen, owen); accepted and ignored: samples "
              "are always Owen-scrambled"},
             {"integer", "dimensions", "",
              "pbrt-v2/v3 dimensions prepared in advance; accepted and ignored (every "
              "dimension is a padded (0,2) pair, without limit)"},
             {"bool", "samplepixelcenter", "false",
              "pbrt-v3 halton: put every sample at its pixel's centre (lens, time and the "
              "further dimensions still vary)"}},
            {Capability::PixelSamples, Capability::LowDiscrepancy},
            {},
            detailsFor(PBRT_LD_SAMPLER_NAME)};
        return kInfo;
    }

    static std::unique_ptr<LowDiscrepancySampler> create(const PluginParams& params,
                                                         const CreateContext& context) {
        const std::string& name = info().name;
        const int n = params.getInt("pixelsamples");
        if (n < 1 || n > kMaxPixelSamples)
            params.fail(
                "pixelsamples",
                "'integer pixelsamples' must be between 1 and 1048576, got " + std::to_string(n));
        int rounded = 1;
        while (rounded < n) rounded *= 2;
        if (rounded != n)
            context.diagnostics.warning(
                params.locationOf("pixelsamples"),
                "sampler '" + name + "' rounds 'integer pixelsamples' " + std::to_string(n) +
                    " up to " + std::to_string(rounded) + ": its (0,2)-nets need a power of two");
        for (const char* ignored : {"randomization", "dimensions"}) params.raw().markUsed(ignored);
        const uint32_t seed = static_cast<uint32_t>(params.getInt("seed"));
        return std::make_unique<LowDiscrepancySampler>(rounded, seed,
                                                       params.getBool("samplepixelcenter"));
    }

    LowDiscrepancySampler(int samplesPerPixel, uint32_t seed, bool pixelCentre)
        : samplesPerPixel_(samplesPerPixel), seed_(seed), pixelCentre_(pixelCentre) {}

    void configure(const ImageGeometry& film) override { tiles_.configure(film); }
    int blockCount() const override { return tiles_.count(); }
    int64_t samplesPerFrame() const override { return tiles_.pixelCount() * samplesPerPixel_; }

    void generateBlock(int frame, int index, SampleBlock& block) const override {
        tiles_.bounds(index, block);
        block.samplesPerPixel = samplesPerPixel_;
        block.sequence = SampleSequence::LowDiscrepancy;
        block.seed = seed_;
        block.samples.clear();
        block.samples.reserve(static_cast<size_t>(block.x1 - block.x0) * (block.y1 - block.y0) *
                              samplesPerPixel_);
        const uint32_t count = static_cast<uint32_t>(samplesPerPixel_);
        for (int y = block.y0; y < block.y1; ++y)
            for (int x = block.x0; x < block.x1; ++x) {
                // The same hash SampleStream computes from the sample's pixel.
                const uint64_t h = pixelSequenceHash(x, y, frame, block.face, seed_);
                for (uint32_t s = 0; s < count; ++s) {
                    const glm::vec2 pixel = lowDiscrepancySample2D(s, count, 0, h);  // dims 0-1
                    const glm::vec2 lens = lowDiscrepancySample2D(s, count, 1, h);   // dims 2-3
                    CameraSample cs;
                    cs.imageX = pixelCentre_ ? x + 0.5f : positionInPixel(x, pixel.x);
                    cs.imageY = pixelCentre_ ? y + 0.5f : positionInPixel(y, pixel.y);
                    cs.lensU = lens.x;
                    cs.lensV = lens.y;
                    cs.time = lowDiscrepancySample(s, count, 4, h);
                    cs.pixelSample = s;
                    block.samples.push_back(cs);
                }
            }
    }

  private:
    int samplesPerPixel_;
    uint32_t seed_;
    bool pixelCentre_;
    TileGrid tiles_;
};

}  // namespace pbrt

PBRT_REGISTER_PLUGIN(pbrt::LowDiscrepancySampler)
