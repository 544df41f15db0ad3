// Surface integrator "exact_visibility": beam-traced hemicubes (Heckbert and Hanrahan 1984, as
// the seed cites). For each texel of each frame's hemicube (or cube map) it computes the exact
// visible fraction of the texel's solid angle: the union of every occluder's projection,
// integrated in closed form over the texel (src/beam/beam_tracer.h). Like the fast GL
// integrators it writes each frame's vismap itself (a coverage map, docs/formats.md), with
// the frame's exact solid-angle and cosine-weighted visible fractions in its header; use it
// with a 1x1 hemicube_sampler and film_noop. Parameters: see info() below (the table is the
// only source).
#include <algorithm>
#include <memory>
#include <mutex>

#include "beam/beam_tracer.h"
#include "core/hemicube.h"
#include "core/image_io.h"
#include "core/memory.h"
#include "core/parallel.h"
#include "core/plugin.h"
#include "core/scene.h"
#include "core/stats.h"
#include "core/vismap.h"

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
              "vismap written per frame (base.<frame>.ext in a sequence)"},
             {"integer", "xresolution", "32", "texels per face side (even)"},
             {"integer", "yresolution", "32", "must equal xresolution"},
             {"integer", "quadricsegments", "4096",
              "sides of the polygon that stands in for the outline of a sphere or disk (kept "
              "at the true solid angle or area; the rest is of order segments^-4)"}},
            {Capability::Visibility, Capability::Exact},
            {{PluginCategory::Camera, Capability::HemicubeRays,
              "use Camera \"hemicube_camera\" (or \"hemicube_camera_global\" for cube maps)"},
             {PluginCategory::Film, Capability::NoOutput,
              "use Film \"film_noop\": this integrator writes the vismaps itself"}},
            "Use it as the fast OpenGL integrators: Sampler \"hemicube_sampler\" \"integer "
            "xresolution\" 1 \"integer yresolution\" 1, Film \"film_noop\". The frame is the "
            "camera's (hemicube_camera: the view is the normal, five faces; "
            "hemicube_camera_global: a cube map in world axes). Triangles seen edge-on cover "
            "nothing and are skipped (the ring around a vertex, when the eye is the vertex "
            "itself)."};
        return kInfo;
    }

    struct Settings {
        std::string filename;
        int resolution = 32;
        bool global = false;
        beam::BeamOptions beam;
        SourceLocation location;
    };

    static std::unique_ptr<ExactVisibility> create(const PluginParams& params,
                                                   const CreateContext& context) {
        Settings s;
        s.location = params.directiveLocation();
        const int nx = params.getInt("xresolution"), ny = params.getInt("yresolution");
        if (nx != ny)
            params.fail("yresolution",
                        "hemicube faces are square: 'integer xresolution' and "
                        "'integer yresolution' must be equal");
        std::string problem = validateHemicubeResolution(nx);
        if (!problem.empty()) params.fail("xresolution", "exact_visibility: " + problem);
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
        if (!memory.empty()) params.fail("xresolution", memory);
        s.filename = params.getVismapOutputPath("filename");
        const int segments = params.getInt("quadricsegments");
        if (segments < 8 || segments > (1 << 20))
            params.fail("quadricsegments",
                        "'integer quadricsegments' must be between 8 and 1048576");
        s.beam.quadricSegments = segments;
        return std::make_unique<ExactVisibility>(std::move(s), context.diagnostics);
    }

    ExactVisibility(Settings settings, Diagnostics& diagnostics)
        : settings_(std::move(settings)), diagnostics_(diagnostics) {}

    bool needsRayQueries() const override { return false; }
    bool countsOwnTexels() const override { return true; }

    std::vector<std::string> frameFiles(const FrameContext& frame) const override {
        return {insertFileSuffix(settings_.filename, frame.fileSuffix)};
    }
    bool frameFileComplete(const std::string& path, const FrameContext& frame) const override {
        const uint32_t R = static_cast<uint32_t>(settings_.resolution);
        return vismapFileHoldsFrame(path, frameType(), R, R, frame.index, frame.cameraToWorld,
                                    VismapTexelEncoding::CoverageFloat);
    }

    void preprocess(const Scene& scene, const FrameContext& frame) override {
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
        beam::ExactHemicube exact = tracer_->trace(hemicube, R, Vec3(c[2]));

        Vismap map = makeCoverageVismap(frameType(), static_cast<uint32_t>(R),
                                        static_cast<uint32_t>(R), 0.0f);
        setVismapFrame(map.header, c, frame.index);
        map.header.exactVisible = exact.visibleFraction;
        map.header.exactCosineWeighted = exact.cosineWeightedVisible;
        for (size_t f = 0; f < exact.visible.size(); ++f)
            for (size_t t = 0; t < exact.visible[f].size(); ++t)
                map.coverage[f][t] = static_cast<float>(exact.visible[f][t]);
        // Below-horizon texels are 0 from the tracer, and the writer forces them so; it reads
        // only the coverage, so the binary view need not be filled.
        const std::string path = insertFileSuffix(settings_.filename, frame.fileSuffix);
        writeVismapFile(path, map);

        Stats& stats = Stats::instance();
        stats.addFileWritten(path);
        stats.texelsComputed += settings_.global ? globalTexelCount(R) : localTexelCount(R);
        stats.facesRendered += static_cast<int64_t>(exact.visible.size());
        // Running totals, added and published under one lock so the last write is the largest.
        std::lock_guard<std::mutex> lock(statsMutex_);
        candidates_ += exact.candidates;
        unionVertices_ += exact.unionVertices;
        partialTexels_ += exact.partialTexels;
        stats.setValue("exact_candidate_triangles", std::to_string(candidates_));
        stats.setValue("exact_union_vertices", std::to_string(unionVertices_));
        stats.setValue("exact_partial_texels", std::to_string(partialTexels_));
    }

    void evaluate(const Scene&, const FrameContext&, const SampleBlock& block, const RayBlock&,
                  ValueBlock& out) const override {
        // The frame was written in preprocess; film_noop ignores these.
        out.values.assign(block.samples.size(), glm::vec3(1.0f));
    }

  private:
    VismapFrameType frameType() const {
        return settings_.global ? VismapFrameType::Global : VismapFrameType::Local;
    }

    Settings settings_;
    Diagnostics& diagnostics_;
    std::once_flag built_;
    std::shared_ptr<const HemicubeWeights> weights_;
    std::unique_ptr<beam::BeamTracer> tracer_;
    std::mutex statsMutex_;
    int64_t candidates_ = 0, unionVertices_ = 0, partialTexels_ = 0;
};

}  // namespace pbrt

PBRT_REGISTER_PLUGIN(pbrt::ExactVisibility)
