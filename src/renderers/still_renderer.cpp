// Renderer "still_renderer": one frame from the scene's own camera (pbrt's default renderer).
// Parameters: see info() below (the table is the only source).
#include <cmath>
#include <optional>

#include <glm/geometric.hpp>

#include "core/geometry/surface_offset.h"
#include "core/pipeline/render_job.h"
#include "core/plugin/camera_util.h"
#include "core/plugin/plugin.h"
#include "core/runtime/progress.h"
#include "core/runtime/stats.h"

namespace pbrt {

class StillRenderer final : public Renderer {
  public:
    static const PluginInfo& info() {
        static const PluginInfo kInfo{
            PluginCategory::Renderer,
            "still_renderer",
            "Renders one frame from the scene's camera (the default).",
            {{"float", "normaloffset", "9.5367431640625e-07",
              "with a visibility camera (hemicube, hemisphere): an eye that lies within this "
              "distance of a surface is moved this far off it along the camera's axis (the "
              "view; the up of hemisphere_camera), in units of the largest absolute coordinate "
              "of the scene's surfaces, as sequence_renderer moves its frames (default 2^-20; "
              "0 leaves the eye where it is)"}},
            {Capability::Still},
            {}};
        return kInfo;
    }

    static std::unique_ptr<StillRenderer> create(const PluginParams& params,
                                                 const CreateContext& context) {
        auto r = std::make_unique<StillRenderer>();
        r->normalOffset_ = params.getFloat("normaloffset");
        if (!(r->normalOffset_ >= 0) || !std::isfinite(r->normalOffset_))
            params.fail("normaloffset", "'float normaloffset' must be finite and >= 0");
        r->offsetAxis_ = surfaceOffsetAxis(context);
        // Where the camera was placed, for the warning about it (a scene names no Renderer).
        r->location_ = params.directiveLocation().valid() ? params.directiveLocation()
                                                          : context.scene.camera.location;
        return r;
    }

    void render(RenderJob& job) override {
        FrameContext frame;
        frame.cameraToWorld = job.cameraToWorld;
        if (offsetAxis_ != 0 && normalOffset_ > 0) {
            // A LookAt eye on a surface (a box's corner, a groove's crease) gets the limit from
            // just above it, as every frame does (core/geometry/surface_offset.h).
            const SurfaceProximity surfaces(job.scene.geometry());
            const double distance = surfaceOffsetDistance(job.scene.geometry(), normalOffset_);
            const Vec3 axis = glm::normalize(Vec3(frame.cameraToWorld[offsetAxis_]));
            const std::optional<Vec3> eye =
                offsetFromSurface(surfaces, Vec3(frame.cameraToWorld[3]), axis, distance);
            Stats::instance().setValue("frames_moved_off_surfaces", eye ? "1" : "0");
            if (eye) {
                frame.cameraToWorld[3] = glm::dvec4(*eye, 1.0);
                if (stillOnSurface(surfaces, *eye, distance))
                    job.diagnostics.warning(
                        location_,
                        "still_renderer: the camera lies on a surface that its axis runs along "
                        "(a view tangent to the surface): moved along the axis, the eye stays on "
                        "the surface, and rays from it are decided by each back end's own rule; "
                        "point the view away from the surface");
            }
        }
        ProgressReporter progress(
            job.sampler.samplesPerFrame(), "Rendering",
            job.options.progress && !job.options.quiet && ProgressReporter::terminalAttached());
        job.filesWritten = renderFrame(job, frame, &progress);
        progress.finish();
    }

  private:
    double normalOffset_ = kDefaultNormalOffset;
    int offsetAxis_ = 0;  // surfaceOffsetAxis of the camera
    SourceLocation location_;
};

}  // namespace pbrt

PBRT_REGISTER_PLUGIN(pbrt::StillRenderer)
