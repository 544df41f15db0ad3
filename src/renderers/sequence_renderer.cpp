// Renderer "sequence_renderer": loads the scene once and renders one frame per camera placement
// (the seed's sequence renderer). Placements come from the positions/views/ups lists, or from
// every vertex of a mesh of the scene (its position, offset along its normal, and the normal as
// the view), checks the frame range and moves frames off surfaces; the core's frame scheduler
// (core/pipeline/frame_scheduler.h) runs them (shards, resume, parallel frames or GL batches,
// progress, stops, manifests). A film writing base.ext writes base.<frame>.ext. Parameters: see
// info() below (the table is the only source).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <optional>

#include <glm/geometric.hpp>

#include "core/geometry/surface_offset.h"
#include "core/geometry/vertex_frames.h"
#include "core/hemicube/hemicube.h"
#include "core/pipeline/frame_scheduler.h"
#include "core/pipeline/render_job.h"
#include "core/plugin/camera_util.h"
#include "core/plugin/plugin.h"
#include "core/plugin/scene.h"
#include "core/runtime/stats.h"
#include "core/runtime/suggest.h"

namespace pbrt {

class SequenceRenderer final : public Renderer {
  public:
    static const PluginInfo& info() {
        static const PluginInfo kInfo{
            PluginCategory::Renderer,
            "sequence_renderer",
            "Loads the scene once and renders one frame per camera placement (per vertex).",
            {{"point3", "positions", "", "camera positions, one per frame"},
             {"vector3", "views", "",
              "viewing directions, one per frame (for a local "
              "hemicube: the vertex normal)"},
             {"vector3", "ups", "", "up vectors, one per frame"},
             {"integer", "meshshape", "-1",
              "index (0-based, in file order of the Shape directives) of a shape whose "
              "vertices become the frames: frame i is vertex i; -1 = use positions/views/ups"},
             {"float", "normaloffset", "9.5367431640625e-07",
              "how far a frame on a surface is moved off it along its axis (the view of a "
              "hemicube camera, the up of hemisphere_camera), in units of the largest absolute "
              "coordinate of the scene's surfaces: every meshshape frame (along its normal), "
              "and every frame from positions whose eye lies within that distance of a surface "
              "(default 2^-20, a power of two so that scaling the scene by a power of two "
              "scales every ray exactly; 0 leaves every eye where it is)"},
             {"string", "orientation", "auto",
              "with meshshape, which way the normals point: \"auto\" keeps normals the file "
              "gives and otherwise orients the area-weighted ones outwards (flipped when the "
              "mesh clearly encloses a negative volume; open surfaces keep their winding), "
              "\"file\" keeps the winding's, \"flip\" reverses them"},
             {"integer", "frames", "",
              "A B: render only frames A <= i < B (--frames A:B on "
              "the command line overrides it)"},
             {"bool", "resume", "false",
              "skip the frames whose files an earlier run left complete and valid (as "
              "--resume on the command line)"}},
            {Capability::Sequence},
            {}};
        return kInfo;
    }

    static std::unique_ptr<SequenceRenderer> create(const PluginParams& params,
                                                    const CreateContext& context) {
        auto r = std::make_unique<SequenceRenderer>();
        r->location_ = params.directiveLocation();
        r->meshShape_ = params.getInt("meshshape");
        r->frameOptions_.normalOffset = params.getFloat("normaloffset");
        const std::string orientation = params.getString("orientation");
        if (!parseNormalOrientation(orientation, &r->frameOptions_.orientation))
            params.fail("orientation",
                        "'string orientation' must be \"auto\", \"file\" or "
                        "\"flip\", not \"" +
                            orientation + "\"");
        // The hemisphere cameras look around their +y (up) axis, the hemicube cameras around
        // +z (view): a mesh frame points whichever the camera uses at the normal, and a frame
        // on a surface is moved along the same axis.
        r->offsetAxis_ = surfaceOffsetAxis(context);
        r->frameOptions_.normalIsUp = r->offsetAxis_ == 1;
        if (!(r->frameOptions_.normalOffset >= 0) || !std::isfinite(r->frameOptions_.normalOffset))
            params.fail("normaloffset", "'float normaloffset' must be finite and >= 0");
        std::vector<glm::dvec3> positions = params.getPoint3s("positions");
        std::vector<glm::dvec3> views = params.getVector3s("views");
        std::vector<glm::dvec3> ups = params.getVector3s("ups");
        if (r->meshShape_ >= 0) {
            if (!positions.empty() || !views.empty() || !ups.empty())
                params.fail("meshshape",
                            "give either 'integer meshshape' or "
                            "positions/views/ups, not both");
            if (r->meshShape_ >= static_cast<int>(context.scene.shapes.size()))
                params.fail(
                    "meshshape",
                    "'integer meshshape' is " + std::to_string(r->meshShape_) +
                        ", but the scene has only " +
                        counted(static_cast<long long>(context.scene.shapes.size()), "shape"));
        } else if (r->meshShape_ != -1) {
            params.fail("meshshape", "'integer meshshape' must be -1 or a shape index");
        } else {
            if (positions.empty())
                params.fail("positions",
                            "sequence_renderer needs 'point3 positions' (or "
                            "'integer meshshape')");
            if (views.size() != positions.size())
                params.fail("views", "'vector3 views' has " + std::to_string(views.size()) +
                                         " vectors for " + std::to_string(positions.size()) +
                                         " positions");
            if (ups.size() != positions.size())
                params.fail("ups", "'vector3 ups' has " + std::to_string(ups.size()) +
                                       " vectors for " + std::to_string(positions.size()) +
                                       " positions");
            for (size_t i = 0; i < positions.size(); ++i)
                r->placements_.push_back({positions[i], views[i], ups[i], false});
        }
        r->resume_ = params.getBool("resume");
        if (params.has("frames")) {
            std::vector<int> f = params.getInts("frames");
            if (f.size() != 2 || f[0] < 0 || f[1] < f[0])
                params.fail("frames", "'integer frames' needs two values A B with 0 <= A <= B");
            r->frameBegin_ = f[0];
            r->frameEnd_ = f[1];
        }
        return r;
    }

    void render(RenderJob& job) override {
        std::optional<StageTimer> placementTimer(std::in_place, Stats::Placement);
        if (meshShape_ >= 0)
            placements_ =
                vertexPlacements(job.scene.geometry(), meshShape_, frameOptions_, location_);
        const int64_t count = static_cast<int64_t>(placements_.size());
        int64_t begin = 0, end = count;
        if (job.options.frameBegin >= 0) {
            begin = job.options.frameBegin, end = job.options.frameEnd;
            checkFrameRange(job, begin, end, count, /*commandLine=*/true);
        } else if (frameBegin_ >= 0) {
            begin = frameBegin_, end = frameEnd_;
            checkFrameRange(job, begin, end, count, /*commandLine=*/false);
        }
        begin = std::min(begin, count);
        end = std::min(end, count);
        // The run's frames [begin, end), of which this shard renders its part
        // (core/pipeline/shard.h).
        FrameSchedule schedule = scheduleFrames(job, begin, end);
        const int64_t runBegin = schedule.runBegin, runEnd = schedule.runEnd;
        begin = schedule.shardBegin;
        end = schedule.shardEnd;
        std::vector<int64_t> skippedFrames;

        // Explicit frames on a surface are moved off it as meshshape frames are
        // (core/geometry/surface_offset.h); meshshape frames already were, by vertexPlacements.
        std::optional<SurfaceProximity> surfaces;
        double offsetDistance = 0;
        if (meshShape_ < 0 && offsetAxis_ != 0 && frameOptions_.normalOffset > 0) {
            surfaces.emplace(job.scene.geometry());
            offsetDistance =
                surfaceOffsetDistance(job.scene.geometry(), frameOptions_.normalOffset);
        }
        int64_t moved = 0, alongSurface = 0;
        std::string alongList;

        std::vector<FrameContext> frames;
        frames.reserve(static_cast<size_t>(std::max<int64_t>(end - begin, 0)));
        int64_t skipped = 0;
        std::string skippedList;
        for (int64_t i = begin; i < end; ++i) {
            const VertexPlacement& p = placements_[i];
            if (p.skip) {
                // A mesh vertex without a normal: nothing to orient a hemicube by; not an error.
                skippedFrames.push_back(i);
                if (++skipped <= 10)
                    skippedList += (skippedList.empty() ? "" : ", ") + std::to_string(i);
                continue;
            }
            std::string why;
            FrameContext frame;
            if (!frameContext(i, count, &frame, &why)) {
                job.diagnostics.warning(location_, "sequence_renderer: frame " + std::to_string(i) +
                                                       " is not rendered: " + why);
                job.failedFrames.emplace_back(i, why);
                continue;
            }
            if (surfaces) {
                const Vec3 axis(frame.cameraToWorld[offsetAxis_]);
                const std::optional<Vec3> eye = offsetFromSurface(
                    *surfaces, Vec3(frame.cameraToWorld[3]), axis, offsetDistance);
                if (eye) {
                    frame.cameraToWorld[3] = glm::dvec4(*eye, 1.0);
                    ++moved;
                    if (stillOnSurface(*surfaces, *eye, offsetDistance) && ++alongSurface <= 10)
                        alongList += (alongList.empty() ? "" : ", ") + std::to_string(i);
                }
            }
            frames.push_back(frame);
        }
        if (meshShape_ < 0)
            Stats::instance().setValue("frames_moved_off_surfaces", std::to_string(moved));
        if (alongSurface > 0)
            job.diagnostics.warning(
                location_, "sequence_renderer: " + std::to_string(alongSurface) +
                               " frames lie on a surface that their axis runs along (a view "
                               "tangent to the surface): moved along the axis, the eye stays on "
                               "the surface, and rays from it are decided by each back end's "
                               "own rule; point the view away from the surface: frames " +
                               alongList + (alongSurface > 10 ? ", ..." : ""));
        if (skipped > 0)
            job.diagnostics.warning(location_, "sequence_renderer: " + std::to_string(skipped) +
                                                   " vertices have no normal (no triangle uses "
                                                   "them, or their triangles have no area or "
                                                   "their normals cancel) and get no frame: " +
                                                   skippedList + (skipped > 10 ? ", ..." : ""));

        // Frames were asked for, and not one of them can be rendered: nothing to write, and
        // that is no success. (A shard whose part of the range is empty is not this.)
        if (begin < end && frames.empty() && job.failedFrames.empty() &&
            renderableIn(runBegin, runEnd) == 0)
            throwSceneError(location_,
                            "sequence_renderer: none of the " + std::to_string(runEnd - runBegin) +
                                " frames " + std::to_string(runBegin) + ":" +
                                std::to_string(runEnd) +
                                " can be rendered: their vertices have no normal (no triangle "
                                "uses them, or their triangles have no area or their normals "
                                "cancel)");
        placementTimer.reset();
        // The frames hold the placements now: a million of them are 80 MB not needed while
        // rendering.
        std::vector<VertexPlacement>().swap(placements_);
        schedule.frames = std::move(frames);
        schedule.skippedFrames = std::move(skippedFrames);
        schedule.resume = resume_ || job.options.resume;
        runFrames(job, schedule);
    }

  private:
    // A range that selects no frame of the sequence is an error (a usage error for --frames,
    // a scene error for the "frames" parameter) that gives the sequence's range; one that
    // reaches past the end gets a warning that says which frames do not exist.
    void checkFrameRange(RenderJob& job, int64_t begin, int64_t end, int64_t count,
                         bool commandLine) const {
        const std::string asked =
            commandLine
                ? "--frames " + std::to_string(begin) + ":" +
                      (end == INT64_MAX ? std::string() : std::to_string(end))
                : "'integer frames' [ " + std::to_string(begin) + " " + std::to_string(end) + " ]";
        const std::string has = "the sequence has " + std::to_string(count) + " frame" +
                                (count == 1 ? "" : "s") +
                                (count > 0 ? " (0:" + std::to_string(count) + ")" : "");
        if (begin >= end || begin >= count) {
            const std::string message = asked + " selects no frame: " + has;
            if (commandLine) throw UsageError(message);
            throwSceneError(location_, "sequence_renderer: " + message);
        }
        if (end > count && end != INT64_MAX)
            job.diagnostics.warning(location_, "sequence_renderer: " + asked +
                                                   " reaches past the "
                                                   "end: " +
                                                   has + ", so frames " + std::to_string(count) +
                                                   ":" + std::to_string(end) +
                                                   " do not exist and only " +
                                                   std::to_string(begin) + ":" +
                                                   std::to_string(count) + " are rendered");
    }

    // How many placements in [begin, end) have a normal to orient a frame by.
    int64_t renderableIn(int64_t begin, int64_t end) const {
        int64_t n = 0;
        for (int64_t i = begin; i < end; ++i) n += !placements_[i].skip;
        return n;
    }

    // False (with the reason) for a placement that cannot be oriented. The camera-to-world
    // matrix is built directly from position, view and up (no look point, no inverse), so the
    // frame stored in each vismap is exactly the placement given.
    bool frameContext(int64_t i, int64_t count, FrameContext* frame, std::string* why) const {
        const VertexPlacement& p = placements_[i];
        std::optional<HemicubeFrame> f = HemicubeFrame::fromView(p.position, p.view, p.up, why);
        if (!f) return false;
        frame->index = static_cast<int>(i);
        frame->count = static_cast<int>(count);
        frame->cameraToWorld = f->frameToWorld();
        frame->fileSuffix = "." + std::to_string(i);
        return true;
    }

    SourceLocation location_;
    std::vector<VertexPlacement> placements_;
    int meshShape_ = -1;
    VertexFrameOptions frameOptions_;
    int offsetAxis_ = 0;  // surfaceOffsetAxis of the camera
    int64_t frameBegin_ = -1, frameEnd_ = -1;
    bool resume_ = false;
};

}  // namespace pbrt

PBRT_REGISTER_PLUGIN(pbrt::SequenceRenderer)
