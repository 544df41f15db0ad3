// Film "hemicube_vismap": run-length encoded visibility per hemicube face, one vismap file per
// frame (docs/formats.md). A local camera gives a local map (five faces, below-horizon texels 0),
// a global camera all six faces. Each texel is 1 when the mean of its samples is >= 1/2.
// Parameters: see info() below (the table is the only source).
#include "core/hemicube.h"
#include "core/image_io.h"
#include "core/memory.h"
#include "core/plugin.h"
#include "core/stats.h"
#include "core/vismap_accumulator.h"

namespace pbrt {

class HemicubeVismapFilm final : public Film {
  public:
    static const PluginInfo& info() {
        static const PluginInfo kInfo{
            PluginCategory::Film,
            "hemicube_vismap",
            "Run-length encoded visibility for each hemicube face (seed B.4); one file a frame.",
            {{"string", "filename", "hemicube.vismap",
              "output path; a sequence writes base.<frame>.ext"},
             {"integer", "xresolution", "32", "texels per face side (even)"},
             {"integer", "yresolution", "32", "must equal xresolution"}},
            {Capability::CubeFaces, Capability::VismapOutput},
            {{PluginCategory::Camera, Capability::HemicubeRays,
              "use Camera \"hemicube_camera\" or \"hemicube_camera_global\""}}};
        return kInfo;
    }

    static std::unique_ptr<HemicubeVismapFilm> create(const PluginParams& params,
                                                      const CreateContext& context) {
        int nx = params.getInt("xresolution"), ny = params.getInt("yresolution");
        if (nx != ny)
            params.fail("yresolution", "hemicube faces are square: 'integer xresolution' (" +
                                           std::to_string(nx) + ") and 'integer yresolution' (" +
                                           std::to_string(ny) + ") must be equal");
        std::string problem = validateHemicubeResolution(nx);
        if (!problem.empty()) params.fail("xresolution", "hemicube_vismap: " + problem);
        std::string filename = params.getVismapOutputPath("filename");
        bool global = context.partnerProvides(PluginCategory::Camera, Capability::HemicubeGlobal);
        const VismapFrameType type = global ? VismapFrameType::Global : VismapFrameType::Local;
        // Refused before anything is allocated when one frame would not fit in memory: each
        // texel of each face takes 8 bytes to accumulate (VismapAccumulator) and 1 in the map.
        const uint64_t faces = vismapFaceCount(type);
        problem = memoryProblem("a frame of " + std::to_string(faces) + " faces of " +
                                    std::to_string(nx) + " x " + std::to_string(nx) +
                                    " texels (9 bytes a texel)",
                                faces * static_cast<uint64_t>(nx) * nx * 9);
        if (!problem.empty()) params.fail("xresolution", "hemicube_vismap: " + problem);
        return std::make_unique<HemicubeVismapFilm>(nx, filename, type);
    }

    HemicubeVismapFilm(int resolution, std::string filename, VismapFrameType type)
        : resolution_(resolution), filename_(std::move(filename)), type_(type) {}

    ImageGeometry geometry() const override {
        return {resolution_, resolution_, 0, 0, resolution_, resolution_};
    }

    std::unique_ptr<FilmFrame> beginFrame(const FrameContext& frame) const override {
        return std::make_unique<VismapFilmFrame>(
            type_, resolution_, resolution_, insertFileSuffix(filename_, frame.fileSuffix), frame);
    }

    std::vector<std::string> frameFiles(const FrameContext& frame) const override {
        return {insertFileSuffix(filename_, frame.fileSuffix)};
    }
    bool frameFileComplete(const std::string& path, const FrameContext& frame) const override {
        return vismapFileHoldsFrame(path, type_, resolution_, resolution_, frame.index,
                                    frame.cameraToWorld);
    }

  private:
    int resolution_;
    std::string filename_;
    VismapFrameType type_;
};

}  // namespace pbrt

PBRT_REGISTER_PLUGIN(pbrt::HemicubeVismapFilm)
