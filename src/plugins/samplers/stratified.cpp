// Sampler "stratified": an xsamples x ysamples grid in each pixel, optionally jittered.
// Parameters: see info() below (the table is the only source).
#include "core/plugin/plugin.h"
#include "core/plugin/sampling.h"

namespace pbrt {

class StratifiedSampler final : public Sampler {
  public:
    static const PluginInfo& info() {
        static const PluginInfo kInfo{
            PluginCategory::Sampler,
            "stratified",
            "A jittered (or centred) grid of samples in each pixel, in 16x16-pixel blocks.",
            {{"integer", "xsamples", "2", "strata per pixel in x"},
             {"integer", "ysamples", "2", "strata per pixel in y"},
             {"bool", "jitter", "true", "jitter samples within their strata; false = centres"},
             {"integer", "pixelsamples", "",
              "ignored (pbrt-v3/v4 spelling); use xsamples and "
              "ysamples"}},
            {Capability::PixelSamples},
            {}};
        return kInfo;
    }

    static std::unique_ptr<StratifiedSampler> create(const PluginParams& params,
                                                     const CreateContext& context) {
        int nx = params.getInt("xsamples"), ny = params.getInt("ysamples");
        for (const char* name : {"xsamples", "ysamples"}) {
            int n = params.getInt(name);
            if (n < 1 || n > 1024)
                params.fail(name, std::string("'integer ") + name +
                                      "' must be between 1 and 1024, got " + std::to_string(n));
        }
        if (params.has("pixelsamples"))
            context.diagnostics.warning(params.locationOf("pixelsamples"),
                                        "sampler 'stratified' ignores 'integer pixelsamples'; "
                                        "it takes 'integer xsamples' and 'integer ysamples'");
        return std::make_unique<StratifiedSampler>(nx, ny, params.getBool("jitter"));
    }

    StratifiedSampler(int nx, int ny, bool jitter) : nx_(nx), ny_(ny), jitter_(jitter) {}

    void configure(const ImageGeometry& film) override { tiles_.configure(film); }
    int blockCount() const override { return tiles_.count(); }
    int64_t samplesPerFrame() const override { return tiles_.pixelCount() * nx_ * ny_; }

    void generateBlock(int frame, int index, SampleBlock& block) const override {
        tiles_.bounds(index, block);
        block.samplesPerPixel = nx_ * ny_;
        block.sequence = SampleSequence::Independent;
        block.seed = 0;
        Rng rng(blockSeed(frame, index), 0x57a7);
        block.samples.clear();
        block.samples.reserve(static_cast<size_t>(block.x1 - block.x0) * (block.y1 - block.y0) *
                              nx_ * ny_);
        for (int y = block.y0; y < block.y1; ++y)
            for (int x = block.x0; x < block.x1; ++x)
                for (int sy = 0; sy < ny_; ++sy)
                    for (int sx = 0; sx < nx_; ++sx) {
                        float jx = jitter_ ? rng.nextFloat() : 0.5f;
                        float jy = jitter_ ? rng.nextFloat() : 0.5f;
                        CameraSample cs;
                        cs.imageX = positionInPixel(x, (static_cast<float>(sx) + jx) / nx_);
                        cs.imageY = positionInPixel(y, (static_cast<float>(sy) + jy) / ny_);
                        cs.lensU = jitter_ ? rng.nextFloat() : 0.5f;
                        cs.lensV = jitter_ ? rng.nextFloat() : 0.5f;
                        cs.time = jitter_ ? rng.nextFloat() : 0.5f;
                        cs.pixelSample = static_cast<uint32_t>(sy * nx_ + sx);
                        block.samples.push_back(cs);
                    }
    }

  private:
    int nx_, ny_;
    bool jitter_;
    TileGrid tiles_;
};

}  // namespace pbrt

PBRT_REGISTER_PLUGIN(pbrt::StratifiedSampler)
