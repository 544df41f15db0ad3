// Sampler "hemicube_sampler": samples the faces of a hemicube, one block per face, so that an
// integrator can treat a whole face at once. As in the seed, each sample's face is in `time`
// and its texel position in imageX/imageY (raster units of the film's face grid). A local
// camera gets the five faces above the horizon (the top face and the upper halves of the
// sides), a global one all six. xresolution = yresolution = 1 gives one sample per face, for an
// integrator that renders whole faces itself.
// Parameters: see info() below (the table is the only source).
#include <algorithm>

#include "core/hemicube/hemicube.h"
#include "core/plugin/plugin.h"

namespace pbrt {

class HemicubeSampler final : public Sampler {
  public:
    static const PluginInfo& info() {
        static const PluginInfo kInfo{
            PluginCategory::Sampler,
            "hemicube_sampler",
            "One block per hemicube face; face in time, texel in imageX/imageY.",
            {{"integer", "xresolution", "0",
              "samples per face side (0 = the film's face resolution; 1 = one sample per face)"},
             {"integer", "yresolution", "0", "must equal xresolution (faces are square)"}},
            {Capability::HemicubeFaces},
            {{PluginCategory::Camera, Capability::HemicubeRays,
              "use Camera \"hemicube_camera\" or \"hemicube_camera_global\""},
             {PluginCategory::Film, Capability::CubeFaces, "use Film \"hemicube_vismap\""}},
            "A whole-face integrator (the OpenGL and exact ones) asks it for no block: it is "
            "then accepted with any settings and unused (as the 1x1 hemicube_sampler of the "
            "pbrt extensions' example scenes)."};
        return kInfo;
    }

    static std::unique_ptr<HemicubeSampler> create(const PluginParams& params,
                                                   const CreateContext& context) {
        int nx = params.getInt("xresolution"), ny = params.getInt("yresolution");
        if (nx != ny)
            params.fail("yresolution", "hemicube faces are square: 'integer xresolution' (" +
                                           std::to_string(nx) + ") and 'integer yresolution' (" +
                                           std::to_string(ny) + ") must be equal");
        // A whole-face integrator asks for no block: the sampler is made empty (one sample a
        // face, whatever its settings; the loader warns about settings other than the seed's 1).
        const bool unused =
            context.partnerProvides(PluginCategory::Integrator, Capability::WholeFaces);
        const int filmResolution = unused ? 0 : context.film.xResolution;
        int n = unused ? 1 : nx;
        if (n == 0) n = filmResolution > 0 ? filmResolution : 1;
        if (n != 1) {
            std::string problem = validateHemicubeResolution(n);
            if (!problem.empty()) params.fail("xresolution", "hemicube_sampler: " + problem);
        }
        if (filmResolution > 0 && n < filmResolution)
            params.fail("xresolution", "hemicube_sampler: " + std::to_string(n) +
                                           " samples per face side cannot fill a film of " +
                                           std::to_string(filmResolution) +
                                           " texels per side; use at least " +
                                           std::to_string(filmResolution));
        bool local = !context.partnerProvides(PluginCategory::Camera, Capability::HemicubeGlobal);
        return std::make_unique<HemicubeSampler>(n, local);
    }

    HemicubeSampler(int samplesPerSide, bool local)
        : samplesPerSide_(samplesPerSide), local_(local) {}

    void configure(const ImageGeometry& film) override {
        gridResolution_ = film.xResolution > 0 ? film.xResolution : samplesPerSide_;
        faces_.clear();
        for (CubeFace face : kAllCubeFaces) {
            if (local_ && !isLocalFace(face)) continue;
            // One sample per face: the whole face, whatever the horizon.
            TexelRange r = (local_ && samplesPerSide_ > 1) ? localTexelRange(face, samplesPerSide_)
                                                           : fullTexelRange(samplesPerSide_);
            faces_.push_back({face, r, {}});
        }
        // The samples of a face are the same in every frame: made once, copied per block.
        const double scale = static_cast<double>(gridResolution_) / samplesPerSide_;
        for (FaceRange& f : faces_) {
            f.samples.reserve(static_cast<size_t>(f.range.count()));
            for (int j = f.range.j0; j < f.range.j1; ++j)
                for (int i = f.range.i0; i < f.range.i1; ++i) {
                    CameraSample s;
                    s.imageX = static_cast<float>((i + 0.5) * scale);
                    s.imageY = static_cast<float>((j + 0.5) * scale);
                    s.time = static_cast<float>(cubeFaceIndex(f.face));
                    f.samples.push_back(s);
                }
        }
    }

    int blockCount() const override { return static_cast<int>(faces_.size()); }

    int64_t samplesPerFrame() const override {
        int64_t total = 0;
        for (const FaceRange& f : faces_) total += f.range.count();
        return total;
    }

    void generateBlock(int, int index, SampleBlock& block) const override {
        const FaceRange& f = faces_[index];
        const double scale = static_cast<double>(gridResolution_) / samplesPerSide_;
        block.index = index;
        block.face = cubeFaceIndex(f.face);
        block.faceResolution = gridResolution_;
        block.x0 = static_cast<int>(f.range.i0 * scale);
        block.x1 = std::max(block.x0 + 1, static_cast<int>(f.range.i1 * scale));
        block.y0 = static_cast<int>(f.range.j0 * scale);
        block.y1 = std::max(block.y0 + 1, static_cast<int>(f.range.j1 * scale));
        block.samples.assign(f.samples.begin(), f.samples.end());
    }

  private:
    struct FaceRange {
        CubeFace face;
        TexelRange range;
        std::vector<CameraSample> samples;
    };
    int samplesPerSide_;
    bool local_;
    int gridResolution_ = 0;
    std::vector<FaceRange> faces_;
};

}  // namespace pbrt

PBRT_REGISTER_PLUGIN(pbrt::HemicubeSampler)
