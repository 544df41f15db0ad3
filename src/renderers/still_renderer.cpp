// Renderer "still_renderer": one frame from the scene's own camera (pbrt's default renderer).
// Parameters: see info() below (the table is the only source).
#include "core/plugin.h"
#include "core/progress.h"
#include "core/render_job.h"

namespace pbrt {

class StillRenderer final : public Renderer {
  public:
    static const PluginInfo& info() {
        static const PluginInfo kInfo{PluginCategory::Renderer,
                                      "still_renderer",
                                      "Renders one frame from the scene's camera (the default).",
                                      {},
                                      {"still"},
                                      {}};
        return kInfo;
    }

    static std::unique_ptr<StillRenderer> create(const PluginParams&, const CreateContext&) {
        return std::make_unique<StillRenderer>();
    }

    void render(RenderJob& job) override {
        FrameContext frame;
        frame.cameraToWorld = job.cameraToWorld;
        ProgressReporter progress(
            job.sampler.samplesPerFrame(), "Rendering",
            job.options.progress && !job.options.quiet && ProgressReporter::terminalAttached());
        job.filesWritten = renderFrame(job, frame, &progress);
        progress.finish();
    }
};

}  // namespace pbrt

PBRT_REGISTER_PLUGIN(pbrt::StillRenderer)
