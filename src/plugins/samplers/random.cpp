// Sampler "random": independent uniform samples per pixel, in 16x16-pixel blocks.
// Parameters: see info() below (the table is the only source).
#include "core/plugin/plugin.h"
#include "core/plugin/sampling.h"

namespace pbrt {

class RandomSampler final : public Sampler {
  public:
    static const PluginInfo& info() {
        static const PluginInfo kInfo{
            PluginCategory::Sampler,
            "random",
            "Independent uniform random samples in each pixel (also stands in for pbrt's "
            "independent and adaptive samplers).",
            {{"integer", "pixelsamples", "4", "samples per pixel"}},
            {Capability::PixelSamples},
            {}};
        return kInfo;
    }

    static std::unique_ptr<RandomSampler> create(const PluginParams& params, const CreateContext&) {
        int n = params.getInt("pixelsamples");
        if (n < 1 || n > 1 << 20)
            params.fail(
                "pixelsamples",
                "'integer pixelsamples' must be between 1 and 1048576, got " + std::to_string(n));
        return std::make_unique<RandomSampler>(n);
    }

    explicit RandomSampler(int samplesPerPixel) : samplesPerPixel_(samplesPerPixel) {}

    void configure(const ImageGeometry& film) override { tiles_.configure(film); }
    int blockCount() const override { return tiles_.count(); }
    int64_t samplesPerFrame() const override { return tiles_.pixelCount() * samplesPerPixel_; }

    void generateBlock(int frame, int index, SampleBlock& block) const override {
        tiles_.bounds(index, block);
        block.samplesPerPixel = samplesPerPixel_;
        block.sequence = SampleSequence::Independent;
        block.seed = 0;
        Rng rng(blockSeed(frame, index), 0x5eed);
        block.samples.clear();
        block.samples.reserve(static_cast<size_t>(block.x1 - block.x0) * (block.y1 - block.y0) *
                              samplesPerPixel_);
        for (int y = block.y0; y < block.y1; ++y)
            for (int x = block.x0; x < block.x1; ++x)
                for (int s = 0; s < samplesPerPixel_; ++s) {
                    CameraSample cs;
                    cs.imageX = positionInPixel(x, rng.nextFloat());
                    cs.imageY = positionInPixel(y, rng.nextFloat());
                    cs.lensU = rng.nextFloat();
                    cs.lensV = rng.nextFloat();
                    cs.time = rng.nextFloat();
                    cs.pixelSample = static_cast<uint32_t>(s);
                    block.samples.push_back(cs);
                }
    }

  private:
    int samplesPerPixel_;
    TileGrid tiles_;
};

}  // namespace pbrt

PBRT_REGISTER_PLUGIN(pbrt::RandomSampler)
