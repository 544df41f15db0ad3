#include "gl/gl_hemicube_integrator.h"

#include <cmath>

#include "core/hemicube.h"
#include "core/image_io.h"
#include "core/scene.h"
#include "core/stats.h"
#include "core/vismap.h"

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
                          "vismap written per frame (base.<frame>.ext in a sequence)"});
        params.push_back({"integer", "xresolution", "32", "texels per face side (even)"});
        params.push_back({"integer", "yresolution", "32", "must equal xresolution"});
    }
    return params;
}

GlHemicubeIntegrator::Settings GlHemicubeIntegrator::readSettings(const PluginParams& params,
                                                                  const CreateContext& context,
                                                                  bool nameSaysGlobal, bool fast) {
    Settings s;
    // The frame follows the camera, whichever of the seed's names was given; a name that says
    // otherwise is told so rather than silently obeyed or refused.
    s.global = context.partnerProvides(PluginCategory::Camera, Capability::HemicubeGlobal);
    s.fast = fast;
    s.location = params.directiveLocation();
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
    if (fast) {
        int nx = params.getInt("xresolution"), ny = params.getInt("yresolution");
        if (nx != ny)
            params.fail("yresolution",
                        "hemicube faces are square: 'integer xresolution' and "
                        "'integer yresolution' must be equal");
        s.resolution = nx;
        s.filename = params.getVismapOutputPath("filename");
    } else {
        s.resolution = context.film.xResolution;
        if (s.resolution <= 0)
            throwSceneError(s.location,
                            "the per-texel OpenGL integrator answers the film's texels, but the "
                            "film has none; use opengl_hemicube_visibility_fast with film_noop");
    }
    std::string problem = validateHemicubeResolution(s.resolution);
    if (!problem.empty())
        params.fail(fast ? "xresolution" : kGlBackendParam, "OpenGL hemicube: " + problem);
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

void GlHemicubeIntegrator::preprocessBatch(const Scene& scene,
                                           const std::vector<FrameContext>& frames) {
    ensureRenderer(scene);
    std::vector<Mat4> placements;
    std::vector<const FrameContext*> todo;
    for (const FrameContext& f : frames)
        if (!cached_.count(f.index)) {
            placements.push_back(f.cameraToWorld);
            todo.push_back(&f);
        }
    if (todo.empty()) return;
    std::vector<std::vector<uint8_t>> faces = renderer_->render(placements);
    // The renderer's running total (setValue replaces the entry).
    Stats::instance().setValue("gl_triangles_drawn", std::to_string(renderer_->trianglesDrawn()));
    const int R = settings_.resolution, F = renderer_->faceCount();
    for (size_t k = 0; k < todo.size(); ++k) {
        if (!settings_.fast) {
            cached_[todo[k]->index] = std::move(faces[k]);
            continue;
        }
        // The fast path: the frame's vismap, straight from the readback.
        Vismap map = makeVismap(settings_.global ? VismapFrameType::Global : VismapFrameType::Local,
                                static_cast<uint32_t>(R), static_cast<uint32_t>(R), 0);
        setVismapFrame(map.header, todo[k]->cameraToWorld, todo[k]->index);
        for (int f = 0; f < F; ++f)
            for (size_t t = 0; t < static_cast<size_t>(R) * R; ++t)
                map.faces[f][t] = faces[k][f * static_cast<size_t>(R) * R + t] ? 0 : 1;
        vismapClearBelowHorizon(map);
        std::string path = insertFileSuffix(settings_.filename, todo[k]->fileSuffix);
        writeVismapFile(path, map);
        Stats::instance().addFileWritten(path);
        Stats::instance().texelsComputed +=
            settings_.global ? globalTexelCount(R) : localTexelCount(R);
        cached_[todo[k]->index];  // marks it done
    }
}

std::vector<std::string> GlHemicubeIntegrator::frameFiles(const FrameContext& frame) const {
    if (!settings_.fast) return {};  // the film writes the frame
    return {insertFileSuffix(settings_.filename, frame.fileSuffix)};
}

bool GlHemicubeIntegrator::frameFileComplete(const std::string& path,
                                             const FrameContext& frame) const {
    const uint32_t R = static_cast<uint32_t>(settings_.resolution);
    return vismapFileHoldsFrame(path,
                                settings_.global ? VismapFrameType::Global : VismapFrameType::Local,
                                R, R, frame.index, frame.cameraToWorld);
}

void GlHemicubeIntegrator::preprocess(const Scene& scene, const FrameContext& frame) {
    // Frames come in order: what lies behind is no longer needed.
    cached_.erase(cached_.begin(), cached_.lower_bound(frame.index));
    if (!cached_.count(frame.index)) preprocessBatch(scene, {frame});
}

void GlHemicubeIntegrator::evaluate(const Scene&, const FrameContext& frame,
                                    const SampleBlock& block, const RayBlock&,
                                    ValueBlock& out) const {
    out.values.assign(block.samples.size(), glm::vec3(1.0f));
    if (settings_.fast) return;  // the frame was written in preprocess; film_noop ignores these
    auto it = cached_.find(frame.index);
    const int R = settings_.resolution;
    if (it == cached_.end() || block.face < 0 || block.face >= renderer_->faceCount() ||
        block.faceResolution <= 0)
        return;
    const std::vector<uint8_t>& faces = it->second;
    const double scale = static_cast<double>(R) / block.faceResolution;
    for (size_t k = 0; k < block.samples.size(); ++k) {
        int i = std::min(R - 1, static_cast<int>(block.samples[k].imageX * scale));
        int j = std::min(R - 1, static_cast<int>(block.samples[k].imageY * scale));
        bool blocked = faces[(static_cast<size_t>(block.face) * R + j) * R + i] != 0;
        out.values[k] = glm::vec3(blocked ? 0.0f : 1.0f);
    }
}

}  // namespace pbrt
