// Film "hemicube_vismap": run-length encoded visibility per hemicube face, one vismap file per
// frame (docs/formats.md). A local camera gives a local map (five faces, below-horizon texels 0),
// a global camera all six faces. Each texel is 1 when the mean of its samples is >= 1/2; with an
// integrator whose values are visible fractions (exact_visibility) the file is a coverage map.
// Implementation shared with the "vismap" film: core/vismap/vismap_film.h. Parameters: see info()
// below (the table is the only source).
#include "core/hemicube/hemicube.h"
#include "core/plugin/plugin.h"
#include "core/runtime/memory.h"
#include "core/vismap/vismap_film.h"

namespace pbrt {

class HemicubeVismapFilm final : public VismapFilm {
  public:
    static const PluginInfo& info() {
        static const PluginInfo kInfo{
            PluginCategory::Film,
            "hemicube_vismap",
            "Run-length encoded visibility for each hemicube face; one file a frame, binary, or "
            "coverage with exact_visibility.",
            {{"string", "filename", "hemicube.vismap",
              "output path; a sequence writes base.<frame>.ext, or, for a name ending in "
              ".vismaps, a bundle: a directory of chunk files of up to 1024 frames each "
              "(docs/formats.md)"},
             {"integer", "xresolution", "32", "texels per face side (even)"},
             {"integer", "yresolution", "32", "must equal xresolution"}},
            {Capability::CubeFaces, Capability::VismapOutput, Capability::BeamSamples},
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
        Settings s;
        s.filename = params.getVismapOutputPath("filename");
        const bool global =
            context.partnerProvides(PluginCategory::Camera, Capability::HemicubeGlobal);
        s.type = global ? VismapFrameType::Global : VismapFrameType::Local;
        s.width = s.height = static_cast<uint32_t>(nx);
        if (context.partnerProvides(PluginCategory::Integrator, Capability::CoverageValues))
            s.encoding = VismapTexelEncoding::CoverageFloat;
        // Refused before anything is allocated when one frame would not fit in memory.
        const uint64_t faces = vismapFaceCount(s.type);
        problem = memoryProblem("a frame of " + std::to_string(faces) + " faces of " +
                                    std::to_string(nx) + " x " + std::to_string(nx) +
                                    " texels (13 bytes a texel)",
                                frameBytes(s.type, s.width, s.height));
        if (!problem.empty()) params.fail("xresolution", "hemicube_vismap: " + problem);
        return std::make_unique<HemicubeVismapFilm>(std::move(s));
    }

    using VismapFilm::VismapFilm;
};

}  // namespace pbrt

PBRT_REGISTER_PLUGIN(pbrt::HemicubeVismapFilm)
