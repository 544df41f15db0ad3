// Surface integrator "exact_visibility": beam-traced hemicubes (Heckbert and Hanrahan 1984). For
// each texel of each frame's hemicube (or cube map) it computes the exact visible fraction of the
// texel's solid angle: the union of every occluder's projection, integrated in closed form over
// the texel (src/beam/beam_tracer.h). Each face goes to the film whole, as one beam sample of
// fractions, with the frame's exact solid-angle and cosine-weighted visible fractions: the
// hemicube_vismap film writes them as coverage maps (docs/formats.md). Parameters: see info()
// below (the table is the only source).
#include <algorithm>
#include <memory>
#include <mutex>

#include "beam/beam_tracer.h"
#include "core/hemicube/hemicube.h"
#include "core/plugin/plugin.h"
#include "core/plugin/scene.h"
#include "core/runtime/memory.h"
#include "core/runtime/parallel.h"
#include "core/runtime/stats.h"

namespace pbrt {

class ExactVisibility final : public SurfaceIntegrator {
  public:
    static const PluginInfo& info() {
        static const PluginInfo kInfo{
            PluginCategory::Integrator,
            "exact_visibility",
            "Beam-traced hemicubes: the exact visible fraction of every texel (the union of "
            "the occluders, integrated over each texel in closed form), written as coverage "
            "vismaps with the frame's exact visible fractions.",
            {{"string", "filename", "exact.vismap",
              "with Film \"film_noop\": the vismap written per frame (base.<frame>.ext in a "
              "sequence); with any other film, the film's filename is used"},
             {"integer", "xresolution", "32",
              "with Film \"film_noop\": texels per face side (even)"},
             {"integer", "yresolution", "32", "must equal xresolution"},
             {"bool", "cull", "true",
              "leave out of the union every occluder that nearer ones provably cover, and "
              "decide the texels they cover wholly without a union (the same covered set: "
              "the fractions agree to rounding; false computes the union of every occluder)"},
             {"integer", "quadricsegments", "4096",
              "sides of the polygon that stands in for the outline of a sphere or disk (kept "
              "at the true solid angle or area; the rest is of order segments^-4)"}},
            {Capability::Visibility, Capability::Exact, Capability::WholeFaces,
             Capability::CoverageValues, Capability::OutputSettings},
            {{PluginCategory::Camera, Capability::HemicubeRays,
              "use Camera \"hemicube_camera\" (or \"hemicube_camera_global\" for cube maps)"},
             {PluginCategory::Film, Capability::BeamSamples,
              "use Film \"hemicube_vismap\", or \"film_noop\" to write the vismaps this "
              "integrator's filename and resolution name"}},
            "Use it with Film \"hemicube_vismap\" (which then writes coverage maps at its "
            "resolution), or, as the fast OpenGL integrators, with Film \"film_noop\" and this "
            "integrator's own filename and resolution. No sampler is used. The frame is the "
            "camera's (hemicube_camera: the view is the normal, five faces; "
            "hemicube_camera_global: a cube map in world axes). Triangles seen edge-on cover "
            "nothing and are skipped (the ring around a vertex, when the eye is the vertex "
            "itself)."};
        return kInfo;
    }

    struct Settings {
        int resolution = 32;
        bool global = false;
        beam::BeamOptions beam;
        SourceLocation location;
    };

    static std::unique_ptr<ExactVisibility> create(const PluginParams& params,
                                                   const CreateContext& context) {
        Settings s;
        s.location = params.directiveLocation();
        // The film's faces (with film_noop, the loader made the film from this integrator's own
        // filename and resolution).
        const int nx = context.film.xResolution;
        std::string problem = validateHemicubeResolution(nx);
        if (!problem.empty())
            throwSceneError(s.location, "exact_visibility: the film's faces: " + problem);
        s.resolution = nx;
        s.global = context.partnerProvides(PluginCategory::Camera, Capability::HemicubeGlobal);
        // Per frame in flight: each face's visible fractions and covered solid angles (doubles),
        // the coverage map (floats) and its binary view; and the shared weight table.
        const int inFlight = std::max(1, threadCount());
        const uint64_t perFrame = (s.global ? 6u : 5u) * uint64_t(nx) * uint64_t(nx) *
                                  (2 * sizeof(double) + sizeof(float) + 1);
        const std::string memory = memoryProblem(
            "exact_visibility at " + std::to_string(nx) + " texels per face side with " +
                std::to_string(inFlight) + " frame(s) in flight",
            hemicubeWeightsBytes(nx) + perFrame * static_cast<uint64_t>(inFlight));
        if (!memory.empty()) throwSceneError(s.location, memory);
        const int segments = params.getInt("quadricsegments");
        if (segments < 8 || segments > (1 << 20))
            params.fail("quadricsegments",
                        "'integer quadricsegments' must be between 8 and 1048576");
        s.beam.quadricSegments = segments;
        s.beam.occlusionCulling = params.getBool("cull");
        return std::make_unique<ExactVisibility>(s, context.diagnostics);
    }

    ExactVisibility(const Settings& settings, Diagnostics& diagnostics)
        : settings_(settings), diagnostics_(diagnostics) {}

    bool needsRayQueries() const override { return false; }

    void renderFrames(const FrameWork& work, const std::vector<FrameContext>& frames,
                      const std::vector<FilmFrame*>& films) override {
        for (size_t k = 0; k < frames.size(); ++k) renderFrame(work.scene, frames[k], *films[k]);
    }

  private:
    void renderFrame(const Scene& scene, const FrameContext& frame, FilmFrame& film) {
        std::call_once(built_, [&] {
            // Held for the run: the shared table is kept only while someone holds it.
            weights_ = sharedHemicubeWeights(settings_.resolution);
            tracer_ = std::make_unique<beam::BeamTracer>(scene.geometry(), settings_.beam);
            for (const std::string& line : tracer_->approximations())
                diagnostics_.warning(settings_.location, line);
        });
        const Mat4& c = frame.cameraToWorld;
        HemicubeFrame hemicube;
        hemicube.origin = Vec3(c[3]);
        hemicube.local = !settings_.global;
        if (hemicube.local) {
            hemicube.x = Vec3(c[0]);
            hemicube.y = Vec3(c[1]);
            hemicube.z = Vec3(c[2]);
        }
        const int R = settings_.resolution;
        beam::ExactHemicube exact;
        {
            StageTimer timer(Stats::Visibility);
            exact = tracer_->trace(hemicube, R, Vec3(c[2]));
        }
        {
            StageTimer timer(Stats::Film);
            BeamSample beam;
            beam.x1 = beam.y1 = R;
            for (size_t f = 0; f < exact.visible.size(); ++f) {
                beam.face = static_cast<int>(f);
                beam.values.assign(exact.visible[f].begin(), exact.visible[f].end());
                film.addBeam(beam);
            }
            film.setIntegrals({exact.visibleFraction, exact.cosineWeightedVisible});
        }
        Stats& stats = Stats::instance();
        stats.texelsComputed += settings_.global ? globalTexelCount(R) : localTexelCount(R);
        stats.facesRendered += static_cast<int64_t>(exact.visible.size());
        // Running totals, added and published under one lock so the last write is the largest.
        std::lock_guard<std::mutex> lock(statsMutex_);
        candidates_ += exact.candidates;
        culled_ += exact.culled;
        unionVertices_ += exact.unionVertices;
        partialTexels_ += exact.partialTexels;
        stats.setValue("exact_candidate_triangles", std::to_string(candidates_));
        stats.setValue("exact_culled_triangles", std::to_string(culled_));
        stats.setValue("exact_union_vertices", std::to_string(unionVertices_));
        stats.setValue("exact_partial_texels", std::to_string(partialTexels_));
    }

    Settings settings_;
    Diagnostics& diagnostics_;
    std::once_flag built_;
    std::shared_ptr<const HemicubeWeights> weights_;
    std::unique_ptr<beam::BeamTracer> tracer_;
    std::mutex statsMutex_;
    int64_t candidates_ = 0, culled_ = 0, unionVertices_ = 0, partialTexels_ = 0;
};

}  // namespace pbrt

PBRT_REGISTER_PLUGIN(pbrt::ExactVisibility)
