// Film "vismap": a run-length encoded visibility image, for image cameras such as the hemisphere
// camera; one vismap file per frame (docs/formats.md). Each pixel is 1 when the mean of its
// samples is >= 1/2. Implementation shared with "hemicube_vismap": core/vismap/vismap_film.h.
// Parameters: see info() below (the table is the only source).
#include "core/plugin/plugin.h"
#include "core/runtime/memory.h"
#include "core/vismap/vismap_film.h"

namespace pbrt {

class ImageVismapFilm final : public VismapFilm {
  public:
    static const PluginInfo& info() {
        static const PluginInfo kInfo{
            PluginCategory::Film,
            "vismap",
            "A run-length encoded visibility image; one file a frame.",
            {{"string", "filename", "image.vismap",
              "output path; a sequence writes base.<frame>.ext, or, for a name ending in "
              ".vismaps, a bundle: a directory of chunk files of up to 1024 frames each "
              "(docs/formats.md)"},
             {"integer", "xresolution", "64", "image width"},
             {"integer", "yresolution", "32", "image height"}},
            {Capability::ImageOutput, Capability::VismapOutput},
            {{PluginCategory::Camera, Capability::ImageRays,
              "use an image camera such as Camera \"hemisphere_camera\" (for hemicube cameras "
              "use Film \"hemicube_vismap\")"}}};
        return kInfo;
    }

    static std::unique_ptr<ImageVismapFilm> create(const PluginParams& params,
                                                   const CreateContext&) {
        int w = params.getInt("xresolution"), h = params.getInt("yresolution");
        for (const char* name : {"xresolution", "yresolution"}) {
            int v = params.getInt(name);
            if (v < 1 || v > 16384)
                params.fail(name, std::string("'integer ") + name +
                                      "' must be between 1 and 16384, got " + std::to_string(v));
        }
        Settings s;
        s.type = VismapFrameType::Image;
        s.width = static_cast<uint32_t>(w);
        s.height = static_cast<uint32_t>(h);
        s.filename = params.getVismapOutputPath("filename");
        // Refused before allocating if a frame would not fit in memory.
        std::string problem = memoryProblem("a frame of " + std::to_string(w) + " x " +
                                                std::to_string(h) + " pixels (13 bytes a pixel)",
                                            frameBytes(s.type, s.width, s.height));
        if (!problem.empty()) params.fail("xresolution", "vismap: " + problem);
        return std::make_unique<ImageVismapFilm>(std::move(s));
    }

    using VismapFilm::VismapFilm;
};

}  // namespace pbrt

PBRT_REGISTER_PLUGIN(pbrt::ImageVismapFilm)
