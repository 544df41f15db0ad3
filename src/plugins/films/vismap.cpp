// Film "vismap": a run-length encoded visibility image (seed B.4), for image cameras such as
// the hemisphere camera; one vismap file per frame (docs/formats.md). Each pixel is 1 when the
// mean of its samples is >= 1/2.
// Parameters: see info() below (the table is the only source).
#include "core/image_io.h"
#include "core/memory.h"
#include "core/plugin.h"
#include "core/vismap_accumulator.h"

namespace pbrt {

class VismapFilm final : public Film {
  public:
    static const PluginInfo& info() {
        static const PluginInfo kInfo{
            PluginCategory::Film,
            "vismap",
            "A run-length encoded visibility image (seed B.4); one file a frame.",
            {{"string", "filename", "image.vismap",
              "output path; a sequence writes base.<frame>.ext"},
             {"integer", "xresolution", "64", "image width"},
             {"integer", "yresolution", "32", "image height"}},
            {Capability::ImageOutput, Capability::VismapOutput},
            {{PluginCategory::Camera, Capability::ImageRays,
              "use an image camera such as Camera \"hemisphere_camera\" (for hemicube cameras "
              "use Film \"hemicube_vismap\")"}}};
        return kInfo;
    }

    static std::unique_ptr<VismapFilm> create(const PluginParams& params, const CreateContext&) {
        int w = params.getInt("xresolution"), h = params.getInt("yresolution");
        for (const char* name : {"xresolution", "yresolution"}) {
            int v = params.getInt(name);
            if (v < 1 || v > 16384)
                params.fail(name, std::string("'integer ") + name +
                                      "' must be between 1 and 16384, got " + std::to_string(v));
        }
        std::string filename = params.getVismapOutputPath("filename");
        // 8 bytes a pixel to accumulate, 1 in the map: refused before allocating if a frame
        // would not fit in memory.
        std::string problem =
            memoryProblem("a frame of " + std::to_string(w) + " x " + std::to_string(h) +
                              " pixels (9 bytes a pixel)",
                          static_cast<uint64_t>(w) * static_cast<uint64_t>(h) * 9);
        if (!problem.empty()) params.fail("xresolution", "vismap: " + problem);
        return std::make_unique<VismapFilm>(w, h, filename);
    }

    VismapFilm(int width, int height, std::string filename)
        : width_(width), height_(height), filename_(std::move(filename)) {}

    ImageGeometry geometry() const override { return {width_, height_, 0, 0, width_, height_}; }

    std::unique_ptr<FilmFrame> beginFrame(const FrameContext& frame) const override {
        return std::make_unique<VismapFilmFrame>(VismapFrameType::Image, width_, height_,
                                                 insertFileSuffix(filename_, frame.fileSuffix),
                                                 frame);
    }

    std::vector<std::string> frameFiles(const FrameContext& frame) const override {
        return {insertFileSuffix(filename_, frame.fileSuffix)};
    }
    bool frameFileComplete(const std::string& path, const FrameContext& frame) const override {
        return vismapFileHoldsFrame(path, VismapFrameType::Image, width_, height_, frame.index,
                                    frame.cameraToWorld);
    }

  private:
    int width_, height_;
    std::string filename_;
};

}  // namespace pbrt

PBRT_REGISTER_PLUGIN(pbrt::VismapFilm)
