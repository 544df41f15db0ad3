#include "gl/gl_hemicube_integrator.h"

#include <cmath>

#include "core/hemicube/hemicube.h"
#include "core/plugin/scene.h"
#include "core/runtime/stats.h"

namespace pbrt {

std::vector<ParamSpec> GlHemicubeIntegrator::commonParams(bool fast) {
    std::vector<ParamSpec> params = {
        {"string", kGlBackendParam, kGlBackendDefault, kGlBackendParamDescription},
        {"float", "near", "0",
         "near plane distance in scene units; 0 = none: every triangle in front of the eye is "
         "drawn (see docs/hardware.md for the bias of a near plane)"},
        {"integer", "batch", "64", "frames rendered into one target and read back at once"},
        {"bool", "cull", "true",
         "draw for each face only the meshlets inside its frustum (and above the horizon of a "
         "local frame); false draws every triangle for every face (the same maps, slower)"}};
    if (fast) {
        params.push_back({"string", "filename", "hemicube_fast.vismap",
                          "with Film \"film_noop\": the vismap written per frame (base.<frame>.ext "
                          "in a sequence); with any other film, the film's filename is used"});
        params.push_back({"integer", "xresolution", "32",
                          "with Film \"film_noop\": texels per face side (even)"});
        params.push_back({"integer", "yresolution", "32", "must equal xresolution"});
    }
    return params;
}

PluginInfo GlHemicubeIntegrator::pluginInfo(const char* name, bool fast, bool nameSaysGlobal) {
    std::string summary;
    if (nameSaysGlobal)
        summary = std::string("The same as ") +
                  (fast ? "opengl_hemicube_visibility_fast" : "opengl_hemicube_visibility") +
                  " (the name for a cube map in world axes with hemicube_camera_global); the "
                  "frame follows the camera.";
    else if (fast)
        summary =
            "Renders hemicube faces with OpenGL; with film_noop its own filename and resolution "
            "name the vismaps. The frame follows the camera (a local hemicube, or a cube map "
            "with hemicube_camera_global).";
    else
        summary =
            "Renders hemicube faces with OpenGL, whole faces into the film; the frame follows "
            "the camera (a local hemicube, or a cube map with hemicube_camera_global).";
    std::vector<Capability> provides = {Capability::Visibility, Capability::Gl,
                                        Capability::WholeFaces};
    if (fast) provides.push_back(Capability::OutputSettings);
    return PluginInfo{
        PluginCategory::Integrator,
        name,
        summary,
        commonParams(fast),
        provides,
        {{PluginCategory::Camera, Capability::HemicubeRays,
          "use Camera \"hemicube_camera\" (a local hemicube) or \"hemicube_camera_global\" (a "
          "cube map): the frame follows the camera"},
         {PluginCategory::Film, Capability::BeamSamples,
          fast ? "use Film \"hemicube_vismap\", or \"film_noop\" to write the vismaps this "
                 "integrator's filename and resolution name"
               : "use Film \"hemicube_vismap\" (or opengl_hemicube_visibility_fast with "
                 "\"film_noop\", whose own filename and resolution then name the vismaps)"}},
        "Each face is rendered whole and handed to the film as one beam sample: the sampler is "
        "not used (the 1x1 hemicube_sampler of the pbrt extensions' example scenes is accepted "
        "as written)."};
}

GlHemicubeIntegrator::Settings GlHemicubeIntegrator::readSettings(const PluginParams& params,
                                                                  const CreateContext& context,
                                                                  bool nameSaysGlobal) {
    Settings s;
    // The frame follows the camera, whichever of the seed's names was given; a name that says
    // otherwise is told so rather than silently obeyed or refused.
    s.global = context.partnerProvides(PluginCategory::Camera, Capability::HemicubeGlobal);
    s.location = params.directiveLocation();
    const bool fast = params.info().findParam("filename") != nullptr;
    if (s.global != nameSaysGlobal)
        context.diagnostics.warning(
            s.location,
            "surface integrator '" + params.info().name + "' with a " +
                (s.global ? "global camera renders cube maps in world axes"
                          : "local camera renders local hemicubes") +
                ": the frame follows the camera (name '" +
                (fast ? "opengl_hemicube_visibility_fast" : "opengl_hemicube_visibility") +
                (s.global ? "_global" : "") + "' to say so)");
    std::string backend = params.getString(kGlBackendParam);
    std::optional<GlBackend> parsed = parseGlBackend(backend);
    if (!parsed)
        params.fail(kGlBackendParam,
                    "'string glbackend' must be \"egl\", \"osmesa\" or \"auto\", "
                    "not \"" +
                        backend + "\"");
    s.backend = *parsed;
    s.nearPlane = params.getFloat("near");
    if (!(s.nearPlane >= 0) || !std::isfinite(s.nearPlane))
        params.fail("near", "'float near' must be finite and >= 0");
    if (s.nearPlane > 0)
        context.diagnostics.warning(
            params.locationOf("near"),
            "'float near' " + std::to_string(s.nearPlane) +
                ": occluders nearer than that along a face's axis (up to sqrt(3) times as far at "
                "the face corners) are not drawn and count as visible; 0 (the default) draws "
                "everything in front of the eye");
    s.batch = params.getInt("batch");
    if (s.batch < 1 || s.batch > 4096)
        params.fail("batch", "'integer batch' must be between 1 and 4096");
    s.cull = params.getBool("cull");
    // The film's faces (with film_noop, the loader made the film from this integrator's own
    // filename and resolution).
    s.resolution = context.film.xResolution;
    std::string problem = validateHemicubeResolution(s.resolution);
    if (!problem.empty())
        throwSceneError(s.location, "OpenGL hemicube: the film's faces: " + problem);
    return s;
}

GlHemicubeIntegrator::~GlHemicubeIntegrator() {
    // GL objects die before their context, on the context's thread (the one that rendered).
    renderer_.reset();
    context_.reset();
}

void GlHemicubeIntegrator::ensureRenderer(const Scene& scene) {
    if (renderer_) return;
    std::string report;
    context_ = GlContext::create(settings_.backend, &report);
    if (!context_)
        throwSceneError(settings_.location, "no OpenGL back end could start:\n" + report);
    GlHemicubeRenderer::Options options;
    options.resolution = settings_.resolution;
    options.global = settings_.global;
    options.nearPlane = settings_.nearPlane;
    options.maxBatch = settings_.batch;
    options.cull = settings_.cull;
    renderer_ = std::make_unique<GlHemicubeRenderer>(*context_, scene.geometry(), options);
    Stats::instance().setValue("gl_renderer", jsonQuote(context_->summary()));
}

void GlHemicubeIntegrator::renderFrames(const FrameWork& work,
                                        const std::vector<FrameContext>& frames,
                                        const std::vector<FilmFrame*>& films) {
    if (frames.empty()) return;
    ensureRenderer(work.scene);
    std::vector<Mat4> placements;
    placements.reserve(frames.size());
    for (const FrameContext& f : frames) placements.push_back(f.cameraToWorld);
    std::vector<std::vector<uint8_t>> faces;
    {
        StageTimer timer(Stats::Visibility);
        faces = renderer_->render(placements);
    }
    // The renderer's running total (setValue replaces the entry).
    Stats::instance().setValue("gl_triangles_drawn", std::to_string(renderer_->trianglesDrawn()));
    const int R = settings_.resolution, F = renderer_->faceCount();
    const size_t perFace = static_cast<size_t>(R) * R;
    StageTimer timer(Stats::Film);
    BeamSample beam;
    beam.x1 = beam.y1 = R;
    beam.values.resize(perFace);
    for (size_t k = 0; k < frames.size(); ++k) {
        for (int f = 0; f < F; ++f) {
            beam.face = f;
            const uint8_t* blocked = &faces[k][f * perFace];
            for (size_t t = 0; t < perFace; ++t) beam.values[t] = blocked[t] ? 0.0f : 1.0f;
            films[k]->addBeam(beam);
        }
        std::vector<uint8_t>().swap(faces[k]);
        Stats::instance().texelsComputed +=
            settings_.global ? globalTexelCount(R) : localTexelCount(R);
        Stats::instance().facesRendered += F;
    }
}

}  // namespace pbrt
