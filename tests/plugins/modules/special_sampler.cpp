// Test sampler providing "test-special": one sample at the centre of each pixel, one block.
#include "core/plugin/plugin.h"

namespace pbrt {

class SpecialSampler final : public Sampler {
  public:
    static const PluginInfo& info() {
        static const PluginInfo kInfo{PluginCategory::Sampler,
                                      "test_special",
                                      "Test sampler providing 'test-special'.",
                                      {{"integer", "answer", "42", "a parameter to check"}},
                                      {Capability::TestSpecial},
                                      {}};
        return kInfo;
    }
    static std::unique_ptr<SpecialSampler> create(const PluginParams& params,
                                                  const CreateContext&) {
        params.getInt("answer");
        return std::make_unique<SpecialSampler>();
    }
    void configure(const ImageGeometry& film) override { film_ = film; }
    int blockCount() const override { return 1; }
    int64_t samplesPerFrame() const override {
        return static_cast<int64_t>(film_.x1 - film_.x0) * (film_.y1 - film_.y0);
    }
    void generateBlock(int, int, SampleBlock& block) const override {
        block.x0 = film_.x0;
        block.y0 = film_.y0;
        block.x1 = film_.x1;
        block.y1 = film_.y1;
        block.samples.clear();
        for (int y = film_.y0; y < film_.y1; ++y)
            for (int x = film_.x0; x < film_.x1; ++x) {
                CameraSample s;
                s.imageX = x + 0.5f;
                s.imageY = y + 0.5f;
                block.samples.push_back(s);
            }
    }

  private:
    ImageGeometry film_;
};

}  // namespace pbrt

PBRT_REGISTER_PLUGIN(pbrt::SpecialSampler)
