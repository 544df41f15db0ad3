// Film "film_noop": writes nothing. With an integrator that carries the seed's own output
// settings (opengl_hemicube_visibility_fast, exact_visibility: Capability::OutputSettings), the
// loader writes the frames through a hemicube_vismap film made from the integrator's filename
// and resolution, as the seed's fastHemicube.pbrt expects; with any other integrator the run
// keeps nothing (a warning says so). An output parameter given to it would be ignored, so each
// is an error naming the integrator's.
// Parameters: see info() below (the table is the only source).
#include "core/plugin/plugin.h"

namespace pbrt {

class NoopFilm final : public Film {
  public:
    static const PluginInfo& info() {
        static const PluginInfo kInfo{
            PluginCategory::Film,
            "film_noop",
            "Writes nothing of its own: with the fast OpenGL and exact integrators, their own "
            "filename and resolution name the vismaps.",
            // Every row is refused (create): they are listed so that the error can say where
            // each belongs.
            {{"string", "filename", "",
              "refused (this film writes no file of its own): give it to the surface integrator "
              "whose settings name the files, as opengl_hemicube_visibility_fast and "
              "exact_visibility have"},
             {"integer", "xresolution", "",
              "refused, like filename: the integrator's sets the face resolution"},
             {"integer", "yresolution", "", "refused, like filename"}},
            {Capability::NoOutput, Capability::CubeFaces},
            {},
            "With the integrators that carry their own output settings "
            "(opengl_hemicube_visibility_fast, opengl_hemicube_visibility_fast_global, "
            "exact_visibility), each frame's vismap is written by a hemicube_vismap film made "
            "from the integrator's \"string filename\", \"integer xresolution\" and "
            "\"integer yresolution\"; the same parameters given to this film would be ignored, "
            "so they are an error that names the integrator's; pbrt --outfile and --resolution "
            "set the integrator's. With any other integrator (visibility), the run keeps "
            "nothing, and a warning says so."};
        return kInfo;
    }

    static std::unique_ptr<NoopFilm> create(const PluginParams& params,
                                            const CreateContext& context) {
        // An output setting here would be silently ignored: refused, naming where it belongs.
        const PluginInfo* integrator = context.chosenIn(PluginCategory::Integrator);
        for (const ParamSpec& spec : params.info().params) {
            if (!params.has(spec.name)) continue;
            const std::string declaration = spec.type + " " + spec.name;
            std::string message =
                "film 'film_noop' writes nothing, so its '" + declaration + "' would be ignored; ";
            if (integrator && integrator->findParam(spec.name))
                message += "surface integrator '" + integrator->name +
                           "' names the files: give it \"" + declaration + "\"";
            else
                message +=
                    "name a film that writes files (Film \"hemicube_vismap\", \"vismap\" "
                    "or \"image\")";
            params.fail(spec.name, message);
        }
        // With an integrator that writes nothing itself either, the run computes every frame
        // and keeps nothing: allowed (the benchmarks time the pipeline so), never silent.
        if (integrator && !integrator->providesCapability(Capability::OutputSettings))
            context.diagnostics.warning(
                params.directiveLocation(),
                "film 'film_noop' writes nothing, and surface integrator '" + integrator->name +
                    "' names no file itself: this run computes its frames and keeps none of "
                    "them; name a film that writes files (Film \"hemicube_vismap\", \"vismap\" "
                    "or \"image\") to keep the results");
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
