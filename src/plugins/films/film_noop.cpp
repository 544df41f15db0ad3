// Film "film_noop": accepts every block and writes nothing. For integrators that write their own
// files (the seed's opengl_hemicube_visibility_fast), so nothing is written twice.
// Parameters: see info() below (the table is the only source).
#include "core/plugin.h"

namespace pbrt {

class NoopFilm final : public Film {
  public:
    static const PluginInfo& info() {
        static const PluginInfo kInfo{PluginCategory::Film,
                                      "film_noop",
                                      "Writes nothing: for integrators that write their own files.",
                                      {{"string", "filename", "", "accepted and ignored"},
                                       {"integer", "xresolution", "", "accepted and ignored"},
                                       {"integer", "yresolution", "", "accepted and ignored"}},
                                      {"no-output", "cube-faces"},
                                      {}};
        return kInfo;
    }

    static std::unique_ptr<NoopFilm> create(const PluginParams& params, const CreateContext&) {
        params.raw().markAllUsed();
        return std::make_unique<NoopFilm>();
    }

    ImageGeometry geometry() const override { return {}; }

    std::unique_ptr<FilmFrame> beginFrame(const FrameContext&) const override {
        struct Frame final : FilmFrame {
            void addBlock(const SampleBlock&, const ValueBlock&) override {}
            std::vector<std::string> write() override { return {}; }
        };
        return std::make_unique<Frame>();
    }
};

}  // namespace pbrt

PBRT_REGISTER_PLUGIN(pbrt::NoopFilm)
