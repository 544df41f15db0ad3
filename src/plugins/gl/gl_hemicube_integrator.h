// The OpenGL hemicube visibility integrators (seed B.3), shared by the four plugins
// opengl_hemicube_visibility[_global] and opengl_hemicube_visibility_fast[_global].
//
// GL runs on the thread that renders frames in order (the integrators do not allow parallel
// frames): preprocessBatch renders the faces of up to `batch` upcoming frames into one target
// and reads them back once; evaluate, called from any thread, answers each sample from the
// cached faces (the beam path: a whole face block at once). The fast variants sidestep the
// film: with a 1x1 hemicube sampler and film_noop they write each frame's vismap themselves.
#pragma once

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "core/plugin.h"
#include "gl/gl_context.h"
#include "gl/gl_hemicube.h"

namespace pbrt {

class GlHemicubeIntegrator : public SurfaceIntegrator {
  public:
    struct Settings {
        GlBackend backend = GlBackend::Auto;
        bool global = false;
        bool fast = false;     // writes vismaps itself
        int resolution = 0;    // texels per face side (the film's, or the fast variant's)
        double nearPlane = 0;  // scene units
        int batch = 64;
        bool cull = true;         // per-face meshlet culling (the same maps, faster)
        std::string filename;     // fast variants
        SourceLocation location;  // of the directive, for errors
    };

    // The parameter table rows shared by the four plugins.
    static std::vector<ParamSpec> commonParams(bool fast);
    // Reads the common parameters; `context.film` gives the face resolution of the non-fast
    // variants. Local or global follows the camera; `nameSaysGlobal` (the _global names) only
    // decides whether a warning says that the camera, not the name, chose.
    static Settings readSettings(const PluginParams& params, const CreateContext& context,
                                 bool nameSaysGlobal, bool fast);

    explicit GlHemicubeIntegrator(Settings settings) : settings_(std::move(settings)) {}
    ~GlHemicubeIntegrator() override;

    bool needsRayQueries() const override { return false; }
    bool providesParallelFrames() const override { return false; }
    int preferredBatchSize() const override { return settings_.batch; }
    bool countsOwnTexels() const override { return settings_.fast; }
    std::vector<std::string> frameFiles(const FrameContext& frame) const override;
    bool frameFileComplete(const std::string& path, const FrameContext& frame) const override;

    void preprocessBatch(const Scene& scene, const std::vector<FrameContext>& frames) override;
    void preprocess(const Scene& scene, const FrameContext& frame) override;
    void evaluate(const Scene& scene, const FrameContext& frame, const SampleBlock& block,
                  const RayBlock& rays, ValueBlock& out) const override;

  private:
    void ensureRenderer(const Scene& scene);
    Settings settings_;
    std::unique_ptr<GlContext> context_;
    std::unique_ptr<GlHemicubeRenderer> renderer_;
    std::map<int, std::vector<uint8_t>> cached_;  // frame index -> faces (1 = blocked)
};

}  // namespace pbrt
