// pbrt-bench: the performance benchmarks of docs/performance.md, each a ratio of rates measured
// in one process, so that the noise of a shared machine cancels. bench/performance.py runs
// them and writes the report; each subcommand prints one JSON object on stdout.
//
//   pbrt-bench software GEOMETRY.pbrt [--resolution R] [--global] [--frames N]
//                       [--threads 1,2] [--repeat K] [--out DIR]
//       The per-vertex pipeline (pbrt's sequence renderer, sampler, camera, visibility
//       integrator, Embree accelerator; with the vismap film writing a file a frame, into a
//       bundle, and with film_noop)
//       against a bare loop that sends the same rays straight to Embree (occlusion streams,
//       one face at a time) and against the way ambient-occlusion bakers commonly do it (one
//       closest-hit query per ray, one vertex per task).
//   pbrt-bench load SCENE.pbrt
//       Parse, geometry and BVH build times of a scene; the parser's rate in MB/s.
//   pbrt-bench decode FILE.vismap... | DIRECTORY...
//       Bytes per map against one bit per texel, and the decoding rate (files read first).
//
// The GL benchmarks (the optimized integrator against a plain per-face render and readback)
// are in pbrt_bench_gl.cpp, the subcommand `gl`.
#include <embree3/rtcore.h>
#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <glm/geometric.hpp>

#include "bench_common.h"
#include "core/geometry/vertex_frames.h"
#include "core/hemicube/hemicube.h"
#include "core/pipeline/render_job.h"
#include "core/plugin/loader.h"
#include "core/runtime/parallel.h"
#include "core/runtime/stats.h"
#include "core/scene/parser.h"
#include "core/vismap/vismap.h"

namespace pbrt::bench {

namespace {

// ---- The scene, as the pipeline sees it ------------------------------------------------------

std::string pipelineScene(const std::string& geometry, int resolution, bool global, bool noop,
                          const std::string& mapBase, int frames) {
    std::ostringstream s;
    if (noop)
        s << "Film \"film_noop\"\n";
    else
        s << "Film \"hemicube_vismap\" \"string filename\" \"" << mapBase
          << "\" \"integer xresolution\" " << resolution << " \"integer yresolution\" "
          << resolution << "\n";
    s << "Sampler \"hemicube_sampler\" \"integer xresolution\" " << resolution
      << " \"integer yresolution\" " << resolution << "\n";
    s << "Camera \"" << (global ? "hemicube_camera_global" : "hemicube_camera") << "\"\n";
    s << "SurfaceIntegrator \"visibility\"\n";
    s << "Renderer \"sequence_renderer\" \"integer meshshape\" 0 \"integer frames\" [0 " << frames
      << "]\n";
    s << "WorldBegin\nInclude \"" << geometry << "\"\nWorldEnd\n";
    return s.str();
}

struct PipelineResult {
    double seconds = 0;
    int64_t rays = 0, blocked = 0, frames = 0;
    std::string stages;  // JSON object
};

PipelineResult runPipeline(const std::string& sceneFile) {
    Diagnostics diagnostics;
    diagnostics.setQuiet(true);
    PluginRegistry registry;
    SceneDescription description = parseSceneFile(sceneFile, diagnostics);
    LoadedScene loaded = loadScene(description, registry, diagnostics);
    loaded.scene->accelerator();  // the BVH is built before the clock starts
    Stats::instance().reset();
    RenderJob job{*loaded.scene,      *loaded.sampler, *loaded.camera,
                  *loaded.integrator, *loaded.film,    loaded.cameraToWorld,
                  RenderOptions{},    diagnostics,     {}};
    job.options.quiet = true;
    job.options.progress = false;
    Timer timer;
    loaded.renderer->render(job);
    PipelineResult r;
    r.seconds = timer.seconds();
    const Stats& stats = Stats::instance();
    r.rays = stats.raysTraced;
    r.blocked = stats.raysBlocked;
    r.frames = stats.frames;
    std::ostringstream stages;
    stages << "{";
    for (int k = 0; k < Stats::kStageCount; ++k)
        stages << (k ? ", " : "") << '"' << Stats::stageName(static_cast<Stats::Stage>(k))
               << "\": " << stats.stageSeconds(static_cast<Stats::Stage>(k));
    stages << "}";
    r.stages = stages.str();
    if (!job.failedFrames.empty()) throw std::runtime_error("frames failed in the pipeline run");
    return r;
}

// ---- The same rays, straight to Embree --------------------------------------------------------

class BareEmbree {
  public:
    explicit BareEmbree(const Geometry& geometry) : scale_(normalizingScale(geometry)) {
        if (!geometry.quadrics.empty())
            throw std::runtime_error("the bare loop takes triangle meshes only");
        device_ = rtcNewDevice(nullptr);
        scene_ = rtcNewScene(device_);
        // As the embree plugin's defaults: robust traversal, medium build quality.
        rtcSetSceneFlags(scene_, RTC_SCENE_FLAG_ROBUST);
        rtcSetSceneBuildQuality(scene_, RTC_BUILD_QUALITY_MEDIUM);
        for (const TriangleMesh& mesh : geometry.meshes) {
            if (mesh.indices.empty()) continue;
            RTCGeometry g = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_TRIANGLE);
            auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(
                g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 12, mesh.positions.size()));
            auto* i = static_cast<unsigned*>(rtcSetNewGeometryBuffer(
                g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 12, mesh.triangleCount()));
            for (size_t k = 0; k < mesh.positions.size(); ++k)
                for (int c = 0; c < 3; ++c)
                    v[3 * k + c] = static_cast<float>(mesh.positions[k][c] * scale_);
            std::copy(mesh.indices.begin(), mesh.indices.end(), i);
            rtcCommitGeometry(g);
            rtcAttachGeometry(scene_, g);
            rtcReleaseGeometry(g);
        }
        rtcCommitScene(scene_);
    }
    ~BareEmbree() {
        rtcReleaseScene(scene_);
        rtcReleaseDevice(device_);
    }
    BareEmbree(const BareEmbree&) = delete;
    BareEmbree& operator=(const BareEmbree&) = delete;

    RTCScene scene() const { return scene_; }
    double scale() const { return scale_; }

  private:
    double scale_;
    RTCDevice device_ = nullptr;
    RTCScene scene_ = nullptr;
};

// The rays of one hemicube, face by face, by the camera's arithmetic (so the same rays).
struct FaceDirections {
    CubeFace face;
    std::vector<glm::dvec3> local;
};

std::vector<FaceDirections> hemicubeDirections(int resolution, bool global) {
    std::vector<FaceDirections> faces;
    for (CubeFace face : kAllCubeFaces) {
        if (!global && !isLocalFace(face)) continue;
        TexelRange r = global ? fullTexelRange(resolution) : localTexelRange(face, resolution);
        FaceDirections f{face, {}};
        for (int j = r.j0; j < r.j1; ++j)
            for (int i = r.i0; i < r.i1; ++i)
                f.local.push_back(cubeFaceDirection(
                    face, static_cast<float>(i + 0.5) / static_cast<double>(resolution),
                    static_cast<float>(j + 0.5) / static_cast<double>(resolution)));
        faces.push_back(std::move(f));
    }
    return faces;
}

void fillRay(const Mat4& frame, bool global, const glm::dvec3& local, double scale, RTCRay& e) {
    glm::dvec3 d = global ? local : glm::dvec3(frame * glm::dvec4(local, 0.0));
    const glm::vec3 dir(glm::normalize(d));
    const glm::vec3 org{glm::dvec3(frame[3])};
    e.org_x = static_cast<float>(org.x * scale);
    e.org_y = static_cast<float>(org.y * scale);
    e.org_z = static_cast<float>(org.z * scale);
    e.tnear = 0;
    e.dir_x = dir.x;
    e.dir_y = dir.y;
    e.dir_z = dir.z;
    e.time = 0;
    e.tfar = std::numeric_limits<float>::infinity();
    e.mask = 0xFFFFFFFFu;
    e.id = 0;
    e.flags = 0;
}

// Occlusion streams, one face per call, frames spread over the threads like the pipeline's.
int64_t bareLoop(const BareEmbree& embree, const std::vector<Mat4>& frames,
                 const std::vector<FaceDirections>& faces, bool global, bool coherent) {
    std::atomic<int64_t> blocked{0};
    tbb::enumerable_thread_specific<std::vector<RTCRay>> buffers;
    tbb::parallel_for(
        tbb::blocked_range<size_t>(0, frames.size()), [&](const tbb::blocked_range<size_t>& range) {
            std::vector<RTCRay>& rays = buffers.local();
            int64_t count = 0;
            for (size_t k = range.begin(); k != range.end(); ++k)
                for (const FaceDirections& f : faces) {
                    rays.resize(f.local.size());
                    for (size_t r = 0; r < f.local.size(); ++r)
                        fillRay(frames[k], global, f.local[r], embree.scale(), rays[r]);
                    RTCIntersectContext context;
                    rtcInitIntersectContext(&context);
                    context.flags = coherent ? RTC_INTERSECT_CONTEXT_FLAG_COHERENT
                                             : RTC_INTERSECT_CONTEXT_FLAG_INCOHERENT;
                    rtcOccluded1M(embree.scene(), &context, rays.data(),
                                  static_cast<unsigned>(rays.size()), sizeof(RTCRay));
                    for (const RTCRay& ray : rays)
                        count += ray.tfar == -std::numeric_limits<float>::infinity();
                }
            blocked += count;
        });
    return blocked;
}

// Packets of 16 consecutive rays of a face (a row segment), SOA, rtcOccluded16.
int64_t packetLoop(const BareEmbree& embree, const std::vector<Mat4>& frames,
                   const std::vector<FaceDirections>& faces, bool global) {
    std::atomic<int64_t> blocked{0};
    tbb::parallel_for(
        tbb::blocked_range<size_t>(0, frames.size()), [&](const tbb::blocked_range<size_t>& range) {
            int64_t count = 0;
            alignas(64) RTCRay16 packet;
            alignas(64) int valid[16];
            for (size_t k = range.begin(); k != range.end(); ++k)
                for (const FaceDirections& f : faces)
                    for (size_t start = 0; start < f.local.size(); start += 16) {
                        const size_t n = std::min<size_t>(16, f.local.size() - start);
                        for (size_t r = 0; r < 16; ++r) {
                            valid[r] = r < n ? -1 : 0;
                            if (r >= n) continue;
                            RTCRay e;
                            fillRay(frames[k], global, f.local[start + r], embree.scale(), e);
                            packet.org_x[r] = e.org_x;
                            packet.org_y[r] = e.org_y;
                            packet.org_z[r] = e.org_z;
                            packet.tnear[r] = e.tnear;
                            packet.dir_x[r] = e.dir_x;
                            packet.dir_y[r] = e.dir_y;
                            packet.dir_z[r] = e.dir_z;
                            packet.time[r] = 0;
                            packet.tfar[r] = e.tfar;
                            packet.mask[r] = e.mask;
                            packet.id[r] = 0;
                            packet.flags[r] = 0;
                        }
                        RTCIntersectContext context;
                        rtcInitIntersectContext(&context);
                        rtcOccluded16(valid, embree.scene(), &context, &packet);
                        for (size_t r = 0; r < n; ++r)
                            count += packet.tfar[r] == -std::numeric_limits<float>::infinity();
                    }
            blocked += count;
        });
    return blocked;
}

// The usual ambient-occlusion baker: one task per vertex, one closest-hit query per ray.
int64_t closestHitLoop(const BareEmbree& embree, const std::vector<Mat4>& frames,
                       const std::vector<FaceDirections>& faces, bool global) {
    std::atomic<int64_t> blocked{0};
    tbb::parallel_for(tbb::blocked_range<size_t>(0, frames.size(), 1),
                      [&](const tbb::blocked_range<size_t>& range) {
                          int64_t count = 0;
                          for (size_t k = range.begin(); k != range.end(); ++k)
                              for (const FaceDirections& f : faces)
                                  for (const glm::dvec3& local : f.local) {
                                      RTCRayHit rh;
                                      fillRay(frames[k], global, local, embree.scale(), rh.ray);
                                      rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
                                      rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
                                      RTCIntersectContext context;
                                      rtcInitIntersectContext(&context);
                                      rtcIntersect1(embree.scene(), &context, &rh);
                                      count += rh.hit.geomID != RTC_INVALID_GEOMETRY_ID;
                                  }
                          blocked += count;
                      });
    return blocked;
}

int software(const Args& args) {
    const std::string geometryFile = std::filesystem::absolute(args.positional(0)).string();
    const int resolution = static_cast<int>(args.integer("--resolution", 32));
    const bool global = args.flag("--global");
    const int64_t frameCount = args.integer("--frames", 4000);
    const int repeat = static_cast<int>(args.integer("--repeat", 3));
    const std::vector<int64_t> threadCounts = args.integers("--threads", {0});
    const std::filesystem::path out = args.text("--out", "bench-software-out");
    std::filesystem::create_directories(out / "maps");

    const std::string fullScene = (out / "full.pbrt").string();
    const std::string noopScene = (out / "noop.pbrt").string();
    const std::string bundleScene = (out / "bundle.pbrt").string();
    std::ofstream(fullScene) << pipelineScene(geometryFile, resolution, global, false,
                                              (out / "maps" / "v.vismap").string(),
                                              static_cast<int>(frameCount));
    std::ofstream(noopScene) << pipelineScene(geometryFile, resolution, global, true, "",
                                              static_cast<int>(frameCount));
    // The same maps into a bundle (a few chunk files) instead of a file a frame.
    std::ofstream(bundleScene) << pipelineScene(geometryFile, resolution, global, false,
                                                (out / "maps" / "v.vismaps").string(),
                                                static_cast<int>(frameCount));

    // The geometry and frames, as the pipeline builds them.
    Diagnostics diagnostics;
    diagnostics.setQuiet(true);
    PluginRegistry registry;
    LoadedScene loaded = loadScene(parseSceneFile(noopScene, diagnostics), registry, diagnostics);
    const Geometry& geometry = loaded.scene->geometry();
    const std::vector<Mat4> frames = vertexFrames(geometry, frameCount);
    const std::vector<FaceDirections> faces = hemicubeDirections(resolution, global);
    BareEmbree embree(geometry);

    Json result;
    result.add("benchmark", "software");
    result.add("geometry", geometryFile);
    result.add("triangles", static_cast<int64_t>(geometry.triangleCount()));
    result.add("resolution", resolution);
    result.add("frame_type", global ? "global" : "local");
    result.add("frames", static_cast<int64_t>(frames.size()));
    result.add("repeat", repeat);
    std::vector<std::string> runs;
    for (int64_t threads : threadCounts) {
        setThreadCount(static_cast<int>(threads));
        double full = 1e300, noop = 1e300, bundle = 1e300, bare = 1e300, bareIncoherent = 1e300,
               ao = 1e300, packets = 1e300;
        int64_t packetBlocked = 0;
        PipelineResult fullRun, noopRun;
        int64_t bareBlocked = 0, aoBlocked = 0;
        for (int r = 0; r < repeat; ++r) {
            // Fresh output each time: the file system's cost of a first run, not of overwriting.
            std::filesystem::remove_all(out / "maps");
            std::filesystem::create_directories(out / "maps");
            PipelineResult p = runPipeline(fullScene);
            if (p.seconds < full) full = p.seconds, fullRun = p;
            p = runPipeline(noopScene);
            if (p.seconds < noop) noop = p.seconds, noopRun = p;
            std::filesystem::remove_all(out / "maps");
            std::filesystem::create_directories(out / "maps");
            bundle = std::min(bundle, runPipeline(bundleScene).seconds);
            Timer t;
            bareBlocked = bareLoop(embree, frames, faces, global, true);
            bare = std::min(bare, t.seconds());
            t = Timer();
            bareLoop(embree, frames, faces, global, false);
            bareIncoherent = std::min(bareIncoherent, t.seconds());
            t = Timer();
            packetBlocked = packetLoop(embree, frames, faces, global);
            packets = std::min(packets, t.seconds());
            t = Timer();
            aoBlocked = closestHitLoop(embree, frames, faces, global);
            ao = std::min(ao, t.seconds());
        }
        const double rays = static_cast<double>(noopRun.rays);
        Json run;
        run.add("threads", static_cast<int64_t>(threads ? threads : threadCount()));
        run.add("rays", noopRun.rays);
        run.add("pipeline_seconds", full);
        run.add("pipeline_noop_seconds", noop);
        run.add("pipeline_bundle_seconds", bundle);
        run.add("bare_seconds", bare);
        run.add("bare_incoherent_seconds", bareIncoherent);
        run.add("closest_hit_seconds", ao);
        run.add("packet16_seconds", packets);
        run.add("blocked_packet16", packetBlocked);
        run.add("pipeline_mrays_per_s", rays / full * 1e-6);
        run.add("pipeline_noop_mrays_per_s", rays / noop * 1e-6);
        run.add("bare_mrays_per_s", rays / bare * 1e-6);
        run.add("closest_hit_mrays_per_s", rays / ao * 1e-6);
        run.add("blocked_pipeline", noopRun.blocked);
        run.add("blocked_bare", bareBlocked);
        run.add("blocked_closest_hit", aoBlocked);
        run.addRaw("pipeline_stage_seconds", fullRun.stages);
        run.add("pipeline_frames", fullRun.frames);
        runs.push_back(run.str());
    }
    setThreadCount(0);
    std::string list = "[";
    for (size_t k = 0; k < runs.size(); ++k) list += (k ? ", " : "") + runs[k];
    result.addRaw("runs", list + "]");
    std::cout << result.str() << "\n";
    std::filesystem::remove_all(out / "maps");
    return 0;
}

// ---- Scene loading ----------------------------------------------------------------------------

int load(const Args& args) {
    const std::string scene = args.positional(0);
    const int repeat = static_cast<int>(args.integer("--repeat", 3));
    double parse = 1e300, build = 1e300, bvh = 1e300;
    uint64_t bytes = 0;
    int64_t triangles = 0;
    for (int r = 0; r < repeat; ++r) {
        Diagnostics diagnostics;
        diagnostics.setQuiet(true);
        PluginRegistry registry;
        Timer t;
        SceneDescription description = parseSceneFile(scene, diagnostics);
        parse = std::min(parse, t.seconds());
        bytes = 0;
        for (const std::string& f : description.filesRead) bytes += std::filesystem::file_size(f);
        t = Timer();
        LoadedScene loaded = loadScene(description, registry, diagnostics);
        build = std::min(build, t.seconds());
        triangles = static_cast<int64_t>(loaded.scene->geometry().triangleCount());
        t = Timer();
        loaded.scene->accelerator();
        bvh = std::min(bvh, t.seconds());
    }
    Json result;
    result.add("benchmark", "load");
    result.add("scene", scene);
    result.add("bytes", static_cast<int64_t>(bytes));
    result.add("triangles", triangles);
    result.add("parse_seconds", parse);
    result.add("parse_mb_per_s", static_cast<double>(bytes) / parse * 1e-6);
    result.add("load_seconds", build);
    result.add("bvh_seconds", bvh);
    std::cout << result.str() << "\n";
    return 0;
}

// ---- Vismap sizes and decoding ----------------------------------------------------------------

int decode(const Args& args) {
    std::vector<std::string> contents;
    uint64_t bytes = 0, texels = 0, payload = 0;
    std::vector<std::string> paths;
    for (const std::string& arg : args.positionals()) {
        if (!std::filesystem::is_directory(arg)) {
            paths.push_back(arg);
            continue;
        }
        for (const auto& entry : std::filesystem::directory_iterator(arg))
            if (entry.path().extension() == ".vismap") paths.push_back(entry.path().string());
    }
    std::sort(paths.begin(), paths.end());
    for (const std::string& path : paths) {
        std::ifstream in(path, std::ios::binary);
        contents.emplace_back(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
        bytes += contents.back().size();
    }
    if (contents.empty()) throw std::runtime_error("decode: no files given");
    const int repeat = static_cast<int>(args.integer("--repeat", 3));
    double best = 1e300;
    for (int r = 0; r < repeat; ++r) {
        texels = 0;
        Timer t;
        for (size_t k = 0; k < contents.size(); ++k) {
            Vismap map = decodeVismap(contents[k], "map");
            texels +=
                static_cast<uint64_t>(map.header.faceCount) * map.header.width * map.header.height;
        }
        best = std::min(best, t.seconds());
    }
    for (const std::string& c : contents) {
        VismapFileInfo info = inspectVismap(c, "map");
        for (uint32_t b : info.faceBytes) payload += b;
    }
    // Texels a map stores: above the horizon for local frames.
    Vismap first = decodeVismap(contents.front(), "map");
    const int R = static_cast<int>(first.header.width);
    const int64_t meaningful = first.header.frameType == VismapFrameType::Local
                                   ? localTexelCount(R)
                                   : static_cast<int64_t>(first.header.faceCount) * R * R;
    Json result;
    result.add("benchmark", "decode");
    result.add("maps", static_cast<int64_t>(contents.size()));
    result.add("resolution", R);
    result.add("frame_type", first.header.frameType == VismapFrameType::Local ? "local" : "global");
    result.add("bytes_per_map", static_cast<double>(bytes) / contents.size());
    result.add("payload_bytes_per_map", static_cast<double>(payload) / contents.size());
    result.add("one_bit_per_texel_bytes", static_cast<double>(meaningful) / 8);
    result.add("decode_seconds", best);
    result.add("decode_maps_per_s", contents.size() / best);
    result.add("decode_mb_per_s", static_cast<double>(bytes) / best * 1e-6);
    result.add("decode_mtexels_per_s", static_cast<double>(texels) / best * 1e-6);
    std::cout << result.str() << "\n";
    return 0;
}

}  // namespace

// The sequence renderer's frames for the first `count` usable vertices of shape 0.
std::vector<Mat4> vertexFrames(const Geometry& geometry, int64_t count) {
    std::vector<VertexPlacement> placements =
        vertexPlacements(geometry, 0, VertexFrameOptions{}, SourceLocation{});
    std::vector<Mat4> frames;
    for (int64_t i = 0; i < count && i < static_cast<int64_t>(placements.size()); ++i) {
        const VertexPlacement& p = placements[i];
        if (p.skip) continue;
        std::optional<HemicubeFrame> f = HemicubeFrame::fromView(p.position, p.view, p.up);
        if (f) frames.push_back(f->frameToWorld());
    }
    return frames;
}

int gl(const Args& args);  // pbrt_bench_gl.cpp

}  // namespace pbrt::bench

int main(int argc, char** argv) {
    using namespace pbrt::bench;
    const std::string usage =
        "usage: pbrt-bench software|gl|load|decode ... (see bench/perf/pbrt_bench.cpp)\n";
    if (argc < 2) {
        std::cerr << usage;
        return 2;
    }
    const std::string command = argv[1];
    try {
        Args args(argc - 2, argv + 2);
        if (command == "software") return software(args);
        if (command == "gl") return gl(args);
        if (command == "load") return load(args);
        if (command == "decode") return decode(args);
    } catch (const pbrt::SceneError& e) {
        std::cerr << e.what() << "\n";
        return 1;
    } catch (const std::exception& e) {
        std::cerr << "pbrt-bench: error: " << e.what() << "\n";
        return 1;
    }
    std::cerr << usage;
    return 2;
}
