// pbrt-bake: per-vertex ambient occlusion, bent normals and transfer vectors, baked into a copy
// of a mesh file in one command.
//
//   pbrt-bake [options] MODEL -o OUT
//
// The mesh's vertices become the frames of a sequence rendered by `pbrt` (the same plugins and
// back ends: Embree, OpenGL or the exact beam tracer) into a bundle of local vismaps; each
// vertex's values come from its map (src/bake/bake_values.h) and are written into a copy of the
// file (src/bake/mesh_document.h), everything else of the file kept.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <mutex>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "bake/bake_values.h"
#include "bake/json.h"
#include "bake/mesh_document.h"
#include "cmd/cli_numbers.h"
#include "core/image/image_io.h"
#include "core/runtime/error.h"
#include "core/runtime/parallel.h"
#include "core/runtime/stats.h"
#include "core/vismap/vismap_source.h"

namespace {

namespace fs = std::filesystem;
using Usage = pbrt::CliUsageError;

constexpr const char* kUsage = R"(usage: pbrt-bake [options] MODEL -o OUT

Bakes per-vertex ambient occlusion and bent normals (and optionally the spherical-harmonics
transfer vector) into a copy of a mesh file. Every mesh of the file occludes every other; each
vertex's hemicube is rendered by pbrt's plugins about the vertex normal (the file's, or the
area-weighted one where the file has none).

MODEL and OUT: .ply, .obj, .gltf or .glb, OUT of MODEL's format. Written, in the mesh's own space:
  PLY   float ao, float bent_nx bent_ny bent_nz, float sh_0 ..., uchar red green blue (grey AO)
  glTF  COLOR_0 (grey AO), _AO, _BENT_NORMAL, _SH_0 ... on every triangle primitive
  OBJ   the grey AO as vertex colours (v x y z r g b); OBJ has no place for the rest
Everything else of the file is kept (faces, normals, UVs, colours, materials, node names).

options:
  -o OUT              the output file
  --method M          embree (ray traced, the default), gl (OpenGL hemicubes) or exact (the
                      exact visible fraction of every texel, beam traced)
  --resolution R      texels per hemicube face side (even, 2 to 1024, default 32)
  --distance D        occluders farther than D do not count (embree only; default none)
  --ao cosine|uniform ambient occlusion as the cosine-weighted unoccluded fraction (the
                      default: a uniform sky's irradiance over pi) or the solid-angle fraction
  --sh ORDER          also the SH transfer vector of that order (ORDER^2 values a vertex)
  --keep-maps DIR     keep the vismaps, as the bundle DIR (pbrt-vismap reads it); if DIR
                      exists (a bake stopped by Ctrl-C), the bake resumes: only the frames
                      missing from it are rendered
  --threads N         worker threads (default: all cores)
  --stats FILE        write what the run did as JSON: "bake" (vertices, those without a frame,
                      this command's peak memory and time) and "pbrt" (pbrt's --stats)
  --quiet             no progress bar

Vertices that get no frame (no normal: unused by any face, or on degenerate faces only) get
ao 1 and the bent normal (0, 0, 0); one warning names them.
exit status: 0 success, 1 error, 2 usage error, 130 stopped by a signal.
)";

struct Options {
    std::string input, output, method = "embree", keepMaps, statsFile;
    int resolution = 32, shOrder = 0, threads = 0;
    double distance = 0;  // 0: none
    bool quiet = false;
    pbrt::bake::AoWeighting weighting = pbrt::bake::AoWeighting::Cosine;
};

Options parse(const std::vector<std::string>& args) {
    Options o;
    for (size_t i = 0; i < args.size(); ++i) {
        const std::string& a = args[i];
        auto value = [&]() -> const std::string& {
            if (i + 1 >= args.size()) throw Usage(a + " needs a value");
            return args[++i];
        };
        if (a == "-o") {
            o.output = value();
        } else if (a == "--method") {
            o.method = value();
            if (o.method != "embree" && o.method != "gl" && o.method != "exact")
                throw Usage("--method is embree, gl or exact, not '" + o.method + "'");
        } else if (a == "--resolution") {
            o.resolution = static_cast<int>(
                pbrt::parseCliInteger(value(), a, 2, pbrt::bake::kMaxBakeResolution));
            if (o.resolution % 2) throw Usage("--resolution must be even");
        } else if (a == "--distance") {
            o.distance =
                pbrt::parseCliNumber(value(), a, 0, std::numeric_limits<double>::max(), true);
        } else if (a == "--ao") {
            const std::string& w = value();
            if (w == "cosine")
                o.weighting = pbrt::bake::AoWeighting::Cosine;
            else if (w == "uniform")
                o.weighting = pbrt::bake::AoWeighting::Uniform;
            else
                throw Usage("--ao is cosine or uniform, not '" + w + "'");
        } else if (a == "--sh") {
            o.shOrder = static_cast<int>(pbrt::parseCliInteger(value(), a, 1, 8));
        } else if (a == "--keep-maps") {
            o.keepMaps = value();
        } else if (a == "--threads") {
            o.threads = static_cast<int>(pbrt::parseCliInteger(value(), a, 1, 4096));
        } else if (a == "--stats") {
            o.statsFile = value();
        } else if (a == "--quiet") {
            o.quiet = true;
        } else if (a == "--help" || a == "-h") {
            std::cout << kUsage;
            std::exit(0);
        } else if (!a.empty() && a[0] == '-') {
            throw Usage("unknown option '" + a + "'");
        } else if (o.input.empty()) {
            o.input = a;
        } else {
            throw Usage("one MODEL only ('" + o.input + "' and '" + a + "')");
        }
    }
    if (o.input.empty()) throw Usage("no MODEL given");
    if (o.output.empty()) throw Usage("no output given (-o OUT)");
    if (o.distance > 0 && o.method != "embree")
        throw Usage("--distance needs --method embree: the " + o.method +
                    " method has no distance limit");
    return o;
}

// A binary little-endian PLY of positions (and normals) and triangles, for Shape "plymesh".
void writeGeometryPly(const std::string& path, const std::vector<glm::dvec3>& positions,
                      const std::vector<glm::dvec3>& normals,
                      const std::vector<uint32_t>& triangles) {
    std::ostringstream s;
    s << "ply\nformat binary_little_endian 1.0\nelement vertex " << positions.size()
      << "\nproperty float x\nproperty float y\nproperty float z\n";
    if (!normals.empty()) s << "property float nx\nproperty float ny\nproperty float nz\n";
    s << "element face " << triangles.size() / 3
      << "\nproperty list uchar int vertex_indices\nend_header\n";
    auto put = [&](const void* p, size_t n) { s.write(static_cast<const char*>(p), long(n)); };
    for (size_t v = 0; v < positions.size(); ++v) {
        const glm::vec3 p(positions[v]);
        put(&p, 12);
        if (!normals.empty()) {
            const glm::vec3 n(normals[v]);
            put(&n, 12);
        }
    }
    for (size_t t = 0; t + 2 < triangles.size(); t += 3) {
        const uint8_t three = 3;
        put(&three, 1);
        const int32_t idx[3] = {int32_t(triangles[t]), int32_t(triangles[t + 1]),
                                int32_t(triangles[t + 2])};
        put(idx, 12);
    }
    pbrt::writeFileAtomically(path, s.str());
}

std::string sceneText(const Options& o, const std::string& bundle, bool occluders) {
    const std::string R = std::to_string(o.resolution);
    std::ostringstream s;
    s << "# pbrt-bake's scene: one local hemicube per vertex of bake.ply\n"
      << "Film \"hemicube_vismap\" \"string filename\" \"" << bundle
      << "\" \"integer xresolution\" " << R << " \"integer yresolution\" " << R << "\n";
    if (o.method == "embree")
        s << "Sampler \"hemicube_sampler\" \"integer xresolution\" " << R
          << " \"integer yresolution\" " << R << "\n";
    s << "Camera \"hemicube_camera\"\n";
    if (o.method == "embree") {
        s << "SurfaceIntegrator \"visibility\"";
        if (o.distance > 0) {
            char buf[64];
            std::snprintf(buf, sizeof buf, "%.17g", o.distance);
            s << " \"float maxdistance\" " << buf;
        }
        s << "\nAccelerator \"embree\"\n";
    } else if (o.method == "gl") {
        s << "SurfaceIntegrator \"opengl_hemicube_visibility_fast\"\n";
    } else {
        s << "SurfaceIntegrator \"exact_visibility\"\n";
    }
    s << "Renderer \"sequence_renderer\" \"integer meshshape\" 0\nWorldBegin\n"
      << "Shape \"plymesh\" \"string filename\" \"bake.ply\"\n";
    if (occluders) s << "Shape \"plymesh\" \"string filename\" \"occluders.ply\"\n";
    s << "WorldEnd\n";
    return s.str();
}

volatile sig_atomic_t childPid = 0;

void forwardSignal(int signal) {
    if (childPid > 0) kill(static_cast<pid_t>(childPid), signal);
}

// Runs the pbrt beside this executable; returns its exit status. Ctrl-C reaches pbrt from the
// terminal (it is in this process group) and stops it after the frames in flight, so this
// process ignores SIGINT meanwhile; SIGTERM (a batch scheduler's) is passed on to pbrt.
int runPbrt(const std::vector<std::string>& args, const std::string& cwd) {
    const fs::path self = fs::read_symlink("/proc/self/exe");
    const std::string pbrt = (self.parent_path() / "pbrt").string();
    const pid_t pid = fork();
    if (pid < 0)
        throw std::runtime_error(std::string("cannot start pbrt: ") + std::strerror(errno));
    if (pid == 0) {
        std::signal(SIGINT, SIG_DFL);
        std::signal(SIGTERM, SIG_DFL);
        if (chdir(cwd.c_str()) != 0) _exit(127);
        std::vector<char*> argv;
        argv.push_back(const_cast<char*>(pbrt.c_str()));
        for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
        argv.push_back(nullptr);
        execv(pbrt.c_str(), argv.data());
        std::fprintf(stderr, "pbrt-bake: cannot run %s: %s\n", pbrt.c_str(), std::strerror(errno));
        _exit(127);
    }
    childPid = pid;
    struct sigaction ignore = {}, forward = {}, oldInt = {}, oldTerm = {};
    ignore.sa_handler = SIG_IGN;
    forward.sa_handler = forwardSignal;
    sigaction(SIGINT, &ignore, &oldInt);
    sigaction(SIGTERM, &forward, &oldTerm);
    int status = 0;
    while (waitpid(pid, &status, 0) < 0)
        if (errno != EINTR) throw std::runtime_error("waiting for pbrt failed");
    sigaction(SIGINT, &oldInt, nullptr);
    sigaction(SIGTERM, &oldTerm, nullptr);
    childPid = 0;
    if (WIFSIGNALED(status)) return 128 + WTERMSIG(status);
    return WEXITSTATUS(status);
}

int run(const Options& o) {
    const auto start = std::chrono::steady_clock::now();
    std::unique_ptr<pbrt::bake::MeshDocument> doc = pbrt::bake::openMeshDocument(o.input);
    const std::vector<std::string> writable = doc->writableExtensions();
    std::string outExt = fs::path(o.output).extension().string();
    std::transform(outExt.begin(), outExt.end(), outExt.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    if (std::find(writable.begin(), writable.end(), outExt) == writable.end())
        throw Usage("'" + o.output + "': " + o.input + " is written as " + writable[0] +
                    " (pbrt-bake writes the values into a copy of the input's format)");
    for (const std::string& note : doc->readNotes())
        std::cerr << "pbrt-bake: note: " << o.input << ": " << note << "\n";
    const pbrt::bake::BakeMesh& mesh = doc->mesh();
    if (mesh.triangles.empty()) throw std::runtime_error(o.input + ": no faces to bake");

    // The work directory: the geometry, the scene and (unless kept) the bundle.
    std::string work = (fs::temp_directory_path() / "pbrt-bake-XXXXXX").string();
    if (!mkdtemp(work.data())) throw std::runtime_error("cannot make a temporary directory");
    struct Cleanup {
        std::string dir;
        ~Cleanup() {
            std::error_code ec;
            fs::remove_all(dir, ec);
        }
    } cleanup{work};
    const bool occluders = !mesh.occluderTriangles.empty();
    writeGeometryPly(work + "/bake.ply", mesh.positions, mesh.normals, mesh.triangles);
    if (occluders)
        writeGeometryPly(work + "/occluders.ply", mesh.occluderPositions, {},
                         mesh.occluderTriangles);
    const std::string bundle =
        o.keepMaps.empty() ? work + "/maps.vismaps" : fs::absolute(o.keepMaps).string();
    // A kept bundle that exists is an earlier, interrupted bake of this file: resumed (pbrt
    // checks every frame it finds against the vertex it belongs to and renders the rest).
    std::error_code ec;
    const bool resume = !o.keepMaps.empty() && fs::exists(bundle, ec);
    if (resume && !fs::is_directory(bundle, ec))
        throw Usage("--keep-maps: '" + o.keepMaps + "' exists and is not a bundle directory");
    {
        std::ofstream scene(work + "/bake.pbrt");
        scene << sceneText(o, bundle, occluders);
        if (!scene) throw std::runtime_error("cannot write the bake's scene in " + work);
    }
    std::vector<std::string> args;
    if (o.quiet) args.push_back("--quiet");
    if (resume) args.push_back("--resume");
    if (o.threads > 0) args.insert(args.end(), {"--threads", std::to_string(o.threads)});
    const std::string pbrtStats = work + "/pbrt-stats.json";
    if (!o.statsFile.empty()) args.insert(args.end(), {"--stats", pbrtStats});
    args.push_back("bake.pbrt");
    const int status = runPbrt(args, work);
    if (status != 0) {
        std::cerr << "pbrt-bake: error: pbrt stopped with status " << status
                  << (status == 130 ? " (a signal)" : "") << "; nothing is written"
                  << (o.keepMaps.empty() ? ""
                                         : " (the same command resumes from " + o.keepMaps + ")")
                  << "\n";
        return status == 130 ? 130 : 1;
    }

    // Each vertex's values from its frame.
    const size_t n = mesh.positions.size();
    pbrt::VismapSequence sequence(bundle);
    std::vector<pbrt::bake::VertexBake> values(n);
    std::vector<char> missing(n, 0);
    std::string firstError;
    std::mutex errorMutex;
    pbrt::parallelFor(static_cast<int64_t>(n), [&](int64_t v) {
        try {
            std::optional<pbrt::VismapRef> ref = sequence.frame(v);
            if (!ref) {
                missing[size_t(v)] = 1;
                return;
            }
            values[size_t(v)] =
                pbrt::bake::bakeVertexFile(ref->bytes(), ref->name, o.weighting, o.shOrder);
        } catch (const std::exception& e) {
            std::lock_guard<std::mutex> lock(errorMutex);
            if (firstError.empty()) firstError = e.what();
        }
    });
    if (!firstError.empty()) throw std::runtime_error(firstError);
    std::vector<size_t> unframed;
    for (size_t v = 0; v < n; ++v)
        if (missing[v]) unframed.push_back(v);
    if (!unframed.empty()) {
        std::ostringstream w;
        w << "pbrt-bake: warning: " << unframed.size() << " of " << n
          << " vertices got no frame (no normal: unused by any face, or on degenerate faces only)"
             " and get ao 1 and the bent normal (0, 0, 0): vert"
          << (unframed.size() > 1 ? "ices" : "ex");
        for (size_t k = 0; k < unframed.size() && k < 20; ++k) w << (k ? ", " : " ") << unframed[k];
        if (unframed.size() > 20) w << ", ...";
        std::cerr << w.str() << "\n";
        for (size_t v : unframed) values[v].transfer.assign(size_t(o.shOrder) * o.shOrder, 0.0);
    }
    pbrt::bake::BakeOutputs outputs;
    outputs.shOrder = o.shOrder;
    outputs.weighting = o.weighting == pbrt::bake::AoWeighting::Cosine ? "cosine" : "uniform";
    std::vector<std::string> notes;
    doc->write(o.output, values, outputs, notes);
    for (const std::string& note : notes) std::cerr << "pbrt-bake: note: " << note << "\n";
    if (!o.statsFile.empty()) {
        using pbrt::bake::Json;
        Json stats = Json::object();
        Json bakeStats = Json::object();
        bakeStats["input"] = Json::string(o.input);
        bakeStats["output"] = Json::string(o.output);
        bakeStats["method"] = Json::string(o.method);
        bakeStats["resolution"] = Json::number(int64_t(o.resolution));
        bakeStats["ao_weighting"] = Json::string(outputs.weighting);
        bakeStats["vertices"] = Json::number(int64_t(n));
        bakeStats["vertices_without_frame"] = Json::number(int64_t(unframed.size()));
        bakeStats["peak_rss_bytes"] = Json::number(int64_t(pbrt::peakResidentBytes()));
        bakeStats["seconds"] = Json::number(
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
        stats["bake"] = bakeStats;
        stats["pbrt"] = pbrt::bake::parseJson(pbrt::bake::readWholeFile(pbrtStats));
        pbrt::writeFileAtomically(o.statsFile, pbrt::bake::writeJson(stats) + "\n");
    }
    if (!o.quiet) {
        double sum = 0;
        for (const auto& v : values) sum += v.ao;
        std::cout << "wrote " << o.output << " (" << n << " vertices, mean ao " << sum / double(n)
                  << ", " << outputs.weighting << "-weighted)\n";
    }
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    pbrt::setDiagnosticProgramName("pbrt-bake");
    std::vector<std::string> args(argv + 1, argv + argc);
    try {
        return run(parse(args));
    } catch (const Usage& e) {
        std::cerr << "pbrt-bake: error: " << e.what() << "\n" << kUsage;
        return 2;
    } catch (const std::exception& e) {
        std::cerr << "pbrt-bake: error: " << e.what() << "\n";
        return 1;
    }
}
