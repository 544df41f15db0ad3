// pbrt-bench gl GEOMETRY.pbrt [--resolution R] [--global] [--frames N] [--repeat K]
//                             [--skip-plain]
// The OpenGL hemicube renderer (src/plugins/gl) on the frames of the sequence renderer, in
// three ways, all on one context: the optimized integrator's (culling, one target and one
// readback per batch of frames), the same without culling, and a plain per-face render and
// readback (one draw of every triangle and one glReadPixels per face, the seed's
// "six readbacks per hemicube"). The culled and unculled maps must be identical byte for
// byte (exit status 3 otherwise); the texels where the per-face maps differ are counted. The Embree
// rate on the same frames (the pipeline's accelerator, occlusion streams) is measured too, so
// that the report can say where rasterization would overtake ray tracing.
#include <embree3/rtcore.h>

#include <algorithm>
#include <iostream>
#include <stdexcept>

#include "bench_common.h"
#include "core/hemicube/hemicube.h"
#include "core/plugin/loader.h"
#include "core/scene/parser.h"
#include "gl/gl_context.h"
#include "gl/gl_hemicube.h"

namespace pbrt::bench {

namespace {

struct GlTiming {
    double seconds = 1e300;
    int64_t trianglesDrawn = 0;
    std::vector<std::vector<uint8_t>> maps;
};

GlTiming timeRenderer(const GlContext& context, const Geometry& geometry,
                      GlHemicubeRenderer::Options options, const std::vector<Mat4>& frames,
                      int repeat) {
    GlTiming t;
    GlHemicubeRenderer renderer(context, geometry, options);
    renderer.render({frames.front()});  // warm up: shaders compiled, buffers resident
    for (int r = 0; r < repeat; ++r) {
        const int64_t before = renderer.trianglesDrawn();
        Timer timer;
        std::vector<std::vector<uint8_t>> maps = renderer.render(frames);
        const double s = timer.seconds();
        if (s < t.seconds) t.seconds = s;
        t.trianglesDrawn = renderer.trianglesDrawn() - before;
        t.maps = std::move(maps);
    }
    return t;
}

}  // namespace

int gl(const Args& args) {
    const std::string geometryFile = args.positional(0);
    const int resolution = static_cast<int>(args.integer("--resolution", 32));
    const bool global = args.flag("--global");
    const int64_t frameCount = args.integer("--frames", 256);
    const int repeat = static_cast<int>(args.integer("--repeat", 3));
    const bool skipPlain = args.flag("--skip-plain");

    Diagnostics diagnostics;
    diagnostics.setQuiet(true);
    PluginRegistry registry;
    SceneDescription description = parseSceneString(
        "Film \"film_noop\" Sampler \"hemicube_sampler\" Camera \"hemicube_camera\"\n"
        "SurfaceIntegrator \"visibility\"\n"
        "Renderer \"sequence_renderer\" \"integer meshshape\" 0\nWorldBegin\nInclude \"" +
            geometryFile + "\"\nWorldEnd\n",
        "bench-gl.pbrt", diagnostics);
    LoadedScene loaded = loadScene(description, registry, diagnostics);
    const Geometry& geometry = loaded.scene->geometry();
    const std::vector<Mat4> frames = vertexFrames(geometry, frameCount);
    if (frames.empty()) throw std::runtime_error("gl: no frames");

    std::string report;
    std::unique_ptr<GlContext> context = GlContext::create(GlBackend::Auto, &report);
    if (!context) throw std::runtime_error("gl: no OpenGL back end: " + report);

    GlHemicubeRenderer::Options options;
    options.resolution = resolution;
    options.global = global;
    GlTiming optimized = timeRenderer(*context, geometry, options, frames, repeat);
    options.cull = false;
    GlTiming unculled = timeRenderer(*context, geometry, options, frames, repeat);
    GlTiming plain;
    if (!skipPlain) {
        options.perFaceReadback = true;
        plain = timeRenderer(*context, geometry, options, frames, repeat);
    }
    // Where two ways disagree, the first texel that differs, on stderr.
    auto same = [&](const GlTiming& a, const GlTiming& b, const char* what) {
        for (size_t k = 0; k < a.maps.size(); ++k)
            for (size_t t = 0; t < a.maps[k].size(); ++t)
                if (a.maps[k][t] != b.maps[k][t]) {
                    const size_t perFace = static_cast<size_t>(resolution) * resolution;
                    std::cerr << "pbrt-bench gl: " << what << " differ: frame " << k << ", face "
                              << t / perFace << ", texel (" << t % perFace % resolution << ", "
                              << t % perFace / resolution << "): " << int(a.maps[k][t])
                              << " against " << int(b.maps[k][t]) << "\n";
                    return false;
                }
        return true;
    };
    const bool identical = same(optimized, unculled, "culled and unculled maps");
    // Per face the viewport sits at the origin, in the batch at an offset of up to thousands of
    // pixels; the rasterizer snaps vertices to its sub-pixel grid after adding that offset in
    // float, so an edge within 1/256 pixel of a texel centre may land on either side. Those
    // texels are counted, not required to match.
    int64_t plainDiffer = 0, texels = 0;
    if (!skipPlain)
        for (size_t k = 0; k < plain.maps.size(); ++k)
            for (size_t t = 0; t < plain.maps[k].size(); ++t) {
                plainDiffer += plain.maps[k][t] != unculled.maps[k][t];
                ++texels;
            }

    // Embree on the same frames, through the pipeline's own accelerator and camera arithmetic:
    // the occlusion streams of the visibility integrator, one face per call.
    const Accelerator& accelerator = loaded.scene->accelerator();
    double embreeSeconds = 1e300;
    int64_t rays = 0;
    for (int r = 0; r < repeat; ++r) {
        std::vector<Ray> batch;
        std::vector<uint8_t> blocked;
        rays = 0;
        Timer timer;
        for (const Mat4& frame : frames) {
            HemicubeFrame f;
            f.origin = glm::dvec3(frame[3]);
            f.x = glm::dvec3(frame[0]);
            f.y = glm::dvec3(frame[1]);
            f.z = glm::dvec3(frame[2]);
            for (CubeFace face : kAllCubeFaces) {
                if (!global && !isLocalFace(face)) continue;
                TexelRange range =
                    global ? fullTexelRange(resolution) : localTexelRange(face, resolution);
                batch.clear();
                for (int j = range.j0; j < range.j1; ++j)
                    for (int i = range.i0; i < range.i1; ++i) {
                        Ray ray;
                        ray.origin = glm::vec3(f.origin);
                        ray.direction = glm::vec3(f.texelDirection(face, i, j, resolution));
                        batch.push_back(ray);
                    }
                blocked.resize(batch.size());
                accelerator.occluded(batch.data(), batch.size(), blocked.data());
                rays += static_cast<int64_t>(batch.size());
            }
        }
        embreeSeconds = std::min(embreeSeconds, timer.seconds());
    }

    const double n = static_cast<double>(frames.size());
    Json result;
    result.add("benchmark", "gl");
    result.add("geometry", geometryFile);
    result.add("triangles", static_cast<int64_t>(geometry.triangleCount()));
    result.add("resolution", resolution);
    result.add("frame_type", global ? "global" : "local");
    result.add("frames", static_cast<int64_t>(frames.size()));
    result.add("gl_renderer", context->summary());
    result.add("optimized_ms_per_hemicube", optimized.seconds / n * 1e3);
    result.add("unculled_ms_per_hemicube", unculled.seconds / n * 1e3);
    if (!skipPlain) result.add("plain_ms_per_hemicube", plain.seconds / n * 1e3);
    result.add("optimized_triangles_per_hemicube", optimized.trianglesDrawn / n);
    result.add("unculled_triangles_per_hemicube", unculled.trianglesDrawn / n);
    result.add("embree_ms_per_hemicube", embreeSeconds / n * 1e3);
    result.add("embree_threads", 1);
    result.add("embree_rays", rays);
    result.add("maps_identical", identical ? "true" : "false");
    if (!skipPlain) {
        result.add("plain_texels_differing", plainDiffer);
        result.add("texels_compared", texels);
    }
    std::cout << result.str() << "\n";
    return identical ? 0 : 3;
}

}  // namespace pbrt::bench
