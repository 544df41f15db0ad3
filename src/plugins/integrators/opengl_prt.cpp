// Surface integrator "opengl_prt": the renderer on hardware that the seed document found
// missing. The per-vertex radiance of diffuse precomputed radiance transfer (the same transfer
// and lighting as diffuseprt, src/prt/vertex_radiance.h) is rasterized by OpenGL, headless on
// EGL or OSMesa, through the scene's perspective camera: one draw and one readback per frame.
// Pixels no surface covers see the environment, as in diffuseprt. The two images of one scene
// differ only where rasterization and ray casting see different surfaces (edges).
// Parameters: see info() below (the table is the only source).
#include <chrono>
#include <cmath>
#include <mutex>

#include "core/runtime/stats.h"
#include "gl/gl_context.h"
#include "gl/gl_mesh_image.h"
#include "prt/vertex_radiance.h"
#include "shading/shading_integrator.h"

namespace pbrt {

class OpenGlPrtIntegrator final : public ShadingIntegrator {
  public:
    static const PluginInfo& info() {
        static const PluginInfo kInfo = [] {
            std::vector<ParamSpec> params = prt::relightParamSpecs();
            params.push_back({"string", kGlBackendParam, "auto", kGlBackendParamDescription});
            params.push_back({"integer", "supersample", "4",
                              "the image is drawn at this many times the film's resolution in x "
                              "and y, and each sample reads the texel under it, so that edges "
                              "are antialiased by the film as the ray tracer's are (1 to 8)"});
            return PluginInfo{PluginCategory::Integrator,
                              "opengl_prt",
                              "Diffuse precomputed radiance transfer per vertex, relit by the "
                              "scene's environment and rasterized by OpenGL (EGL or OSMesa).",
                              params,
                              {Capability::Shading, Capability::Prt, Capability::Opengl},
                              {shadingRayQueries()}};
        }();
        return kInfo;
    }

    static std::unique_ptr<OpenGlPrtIntegrator> create(const PluginParams& params,
                                                       const CreateContext& context) {
        const std::string backend = params.getString(kGlBackendParam);
        std::optional<GlBackend> parsed = parseGlBackend(backend);
        if (!parsed)
            params.fail(kGlBackendParam,
                        "'string glbackend' must be \"egl\", \"osmesa\" or "
                        "\"auto\", not \"" +
                            backend + "\"");
        const PluginInfo* camera = context.chosenIn(PluginCategory::Camera);
        if (camera && camera->name != "perspective")
            throwSceneError(params.directiveLocation(),
                            "opengl_prt rasterizes through a perspective camera, not '" +
                                camera->name +
                                "': use Camera \"perspective\" (or diffuseprt, "
                                "which traces any camera's rays)");
        const int supersample = params.getInt("supersample");
        if (supersample < 1 || supersample > 8)
            params.fail("supersample", "'integer supersample' must be between 1 and 8, got " +
                                           std::to_string(supersample));
        ImageGeometry fine = context.film;
        fine.xResolution *= supersample;
        fine.yResolution *= supersample;
        PerspectiveView view = perspectiveViewFromCamera(context.scene.camera, fine);
        return std::make_unique<OpenGlPrtIntegrator>(context, prt::relightOptions(params), *parsed,
                                                     view, supersample, params.directiveLocation());
    }

    OpenGlPrtIntegrator(const CreateContext& context, prt::RelightOptions options,
                        GlBackend backend, PerspectiveView view, int supersample,
                        SourceLocation location)
        : ShadingIntegrator(context),
          options_(options),
          backend_(backend),
          view_(view),
          supersample_(supersample),
          location_(std::move(location)),
          diagnostics_(context.diagnostics) {}

    ~OpenGlPrtIntegrator() override {
        // GL objects die before their context, on the thread that rendered.
        renderer_.reset();
        context_.reset();
    }

    // GL keeps to the thread that created the context.
    FrameScheduling scheduling() const override { return {false, 1}; }

    void preprocess(const Scene& scene, const FrameContext& frame) override {
        ShadingIntegrator::preprocess(scene, frame);
        std::call_once(relit_, [&] {
            prt::RelitScene relit = prt::relightScene(scene, shading(), options_, "opengl_prt",
                                                      location_, diagnostics_);
            environment_ = relit.rotated;
            relit_result_ = std::move(relit.relit);
            std::string report;
            context_ = GlContext::create(backend_, &report);
            if (!context_)
                throwSceneError(location_, "no OpenGL back end could start:\n" + report +
                                               "\n(diffuseprt renders the same image by ray "
                                               "tracing, without GL)");
            renderer_ = std::make_unique<GlMeshImageRenderer>(*context_);
            renderer_->upload(scene.geometry());
            Stats& stats = Stats::instance();
            stats.setValue("gl_renderer", jsonQuote(context_->summary()));
        });
        // A relit frame: one dot product per vertex against the lighting (projected once, in
        // relightScene), one draw and one readback.
        using Clock = std::chrono::steady_clock;
        const Clock::time_point start = Clock::now();
        // (The environment and its rotation are fixed for the run: its coefficients are
        // projected once, when the transfer is computed; each frame sums them per vertex.)
        prt::applyLighting(relit_result_, relit_result_.lighting);
        const Clock::time_point lit = Clock::now();
        PerspectiveView view = view_;
        view.cameraToWorld = frame.cameraToWorld;
        image_ = renderer_->render(relit_result_.radiance, view);
        const Clock::time_point drawn = Clock::now();
        setSeconds("prt_relight_seconds", std::chrono::duration<double>(lit - start).count());
        setSeconds("gl_render_seconds", std::chrono::duration<double>(drawn - lit).count());
        char ms[32];
        std::snprintf(ms, sizeof ms, "%.3f",
                      1e3 * std::chrono::duration<double>(drawn - start).count());
        Stats::instance().setValue("prt_relight_frame_ms", ms);
    }

    void evaluate(const Scene&, const FrameContext&, const SampleBlock& block, const RayBlock& rays,
                  ValueBlock& out) const override {
        const size_t n = block.samples.size();
        out.values.assign(n, glm::vec3(0.0f));
        for (size_t i = 0; i < n; ++i) {
            if (rays.weights[i] == 0.0f) continue;
            const int x = static_cast<int>(std::floor(block.samples[i].imageX * supersample_));
            const int y = static_cast<int>(std::floor(block.samples[i].imageY * supersample_));
            if (x < 0 || y < 0) continue;
            // imageX = x + u can round up to the next pixel's edge: the last texel, not none.
            const int xc = std::min(x, view_.width - 1), yc = std::min(y, view_.height - 1);
            if (xc != x && x > view_.width) continue;
            if (yc != y && y > view_.height) continue;
            const glm::vec4& p = image_[static_cast<size_t>(yc) * view_.width + xc];
            glm::vec3 v =
                p.a > 0 ? glm::vec3(p)
                        : glm::vec3(prt::environmentRadiance(
                              environment_, glm::normalize(glm::dvec3(rays.rays[i].direction))));
            if (!std::isfinite(v.r) || !std::isfinite(v.g) || !std::isfinite(v.b))
                v = glm::vec3(0.0f);
            out.values[i] = v * rays.weights[i];
        }
    }

  protected:
    RGB Li(const Scene&, const Ray&, SampleStream&, int64_t*) const override { return RGB(0.0f); }

  private:
    static void setSeconds(const char* key, double seconds) {
        char text[32];
        std::snprintf(text, sizeof text, "%.6f", seconds);
        Stats::instance().setValue(key, text);
    }

    prt::RelightOptions options_;
    GlBackend backend_;
    PerspectiveView view_;  // at supersample_ times the film's resolution
    int supersample_;
    SourceLocation location_;
    Diagnostics& diagnostics_;
    std::once_flag relit_;
    prt::Environment environment_;  // rotated: what escaping rays see
    prt::RelightResult relit_result_;
    std::unique_ptr<GlContext> context_;
    std::unique_ptr<GlMeshImageRenderer> renderer_;
    std::vector<glm::vec4> image_;
};

}  // namespace pbrt

PBRT_REGISTER_PLUGIN(pbrt::OpenGlPrtIntegrator)
