// Test camera that requires a sampler providing "test-special" (compatibility-check tests).
#include "core/plugin/plugin.h"

namespace pbrt {

class NeedsSpecialCamera final : public Camera {
  public:
    static const PluginInfo& info() {
        static const PluginInfo kInfo{
            PluginCategory::Camera,
            "test_needs_special",
            "Test camera that needs a sampler providing 'test-special'.",
            {},
            {},
            {{PluginCategory::Sampler, Capability::TestSpecial, "use Sampler \"test_special\""}}};
        return kInfo;
    }
    static std::unique_ptr<NeedsSpecialCamera> create(const PluginParams&, const CreateContext&) {
        return std::make_unique<NeedsSpecialCamera>();
    }
    void generateRays(const FrameContext&, const SampleBlock& block, RayBlock& out) const override {
        out.rays.assign(block.samples.size(), Ray{});
        out.weights.assign(block.samples.size(), 1.0f);
    }
};

}  // namespace pbrt

PBRT_REGISTER_PLUGIN(pbrt::NeedsSpecialCamera)
