// pbrt: renders pbrt scene files with dynamically loaded plugins.
//
// Exit status: 0 success, 1 scene (or output) error, 2 usage error.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <initializer_list>
#include <iostream>
#include <string>
#include <vector>

#include "core/pipeline/render_job.h"
#include "core/pipeline/shard.h"
#include "core/plugin/loader.h"
#include "core/plugin/plugin_registry.h"
#include "core/runtime/error.h"
#include "core/runtime/interrupt.h"
#include "core/runtime/parallel.h"
#include "core/runtime/stats.h"
#include "core/runtime/suggest.h"
#include "core/scene/parser.h"
#include "plugin_docs.h"

namespace {

constexpr const char* kUsage = R"(usage: pbrt [options] scene.pbrt...

Renders pbrt scene files (pbrt-v1/v2 fully, the geometry of v3/v4) with plugins loaded at run
time. Several files are read in order as one scene.

options:
  --help              show this help and exit
  --version           print the version, plugin ABI and plugin directories
  --check             parse, load and validate everything, but do not render
  --list-plugins      list the plugins found on the plugin path
  --describe NAME     print a plugin's parameters and requirements
  --plugin-reference  print the plugin reference (docs/plugins.md) in Markdown
  --threads N         worker threads (default: all cores)
  --quiet             no progress bar and no informational messages (warnings still shown)
  --stats FILE        write what the run did as JSON (plugins, rays, texels, files, ...)
  --frames A:B        render only frames A <= i < B of a sequence (A: or :B leave one open)
  --resume            skip the frames whose files an earlier run left complete and valid
  --shard I/N         render shard I (0-based) of N of a sequence's frames (after --frames):
                      N contiguous ranges; all N shards write exactly a single run's files
  --manifest FILE     write the sequence's manifest (frames, files, hashes, timings) to FILE;
                      pbrt-vismap verify checks a set of them (docs/cluster.md)
  --spp N             samples per pixel, replacing the scene's (pixelsamples; stratified:
                      xsamples = ysamples = sqrt(N) rounded)
  --resolution WxH    image size, replacing the film's xresolution and yresolution (with
                      film_noop: the surface integrator's, which writes the files itself)
  --outfile FILE      the film's output file, replacing its filename (.exr or .png for an
                      image; with film_noop: the surface integrator's)
  --cropwindow X0 X1 Y0 Y1
                      render only this part of the image (fractions), replacing the film's
  --sampler NAME      the sampler, replacing the scene's (and its parameters: use --spp)
  --integrator NAME   the surface integrator, replacing the scene's (and its parameters)
  --seed N            the sampler's seed (low-discrepancy samplers): another set of samples

Ctrl-C (SIGINT) or SIGTERM stops a sequence after the frames in flight (exit status 130);
rerun with --resume to render the rest. A still image, or a scene still loading, stops at
once (also 130). A second Ctrl-C stops at once.

plugins are found in the core's plugin directory and in PBRT_PLUGIN_PATH (colon-separated).
exit status: 0 success, 1 scene error, 2 usage error, 130 stopped by a signal.
)";

struct Options {
    std::vector<std::string> scenes;
    bool check = false, listPlugins = false, quiet = false, reference = false, resume = false;
    std::string describe, statsFile;
    int threads = 0;
    int64_t frameBegin = -1, frameEnd = -1;
    int spp = 0, xResolution = 0, yResolution = 0, seed = -1;
    std::string outfile, sampler, integrator;
    std::vector<double> cropWindow;
    pbrt::ShardSpec shard;
    std::string manifest;
    // Where --outfile and --resolution were given (argv indices, 0 = not given), and argv as one
    // line, so that errors about their values point at them (exit status 2).
    int outfileArg = 0, resolutionArg = 0;
    std::string commandLine;
    std::vector<int> argColumns;  // 1-based column of each argv entry in commandLine
};

int wholeNumber(const std::string& text, const char* flag, long low, long high) {
    char* end = nullptr;
    long n = std::strtol(text.c_str(), &end, 10);
    if (text.empty() || *end != 0 || n < low || n > high)
        throw pbrt::UsageError(std::string(flag) + " needs a whole number from " +
                               std::to_string(low) + " to " + std::to_string(high) + ", not '" +
                               text + "'");
    return static_cast<int>(n);
}

pbrt::Param integerParam(const std::string& name, int value) {
    pbrt::Param p;
    p.type = pbrt::ParamType::Integer;
    p.typeName = "integer";
    p.name = name;
    p.numbers = {static_cast<double>(value)};
    return p;
}

// The table of the plugin named, or null where no module has that name (the loader then says
// so, at the directive).
const pbrt::PluginInfo* tableOf(pbrt::PluginRegistry& registry, pbrt::PluginCategory category,
                                const std::string& name) {
    try {
        if (registry.findModule(category, name).empty()) return nullptr;
        return registry.load(category, name).info;
    } catch (const pbrt::PluginError&) {
        return nullptr;
    }
}

// What --outfile and --resolution set: the film's parameters, or, where the film writes nothing
// of its own ("no-output": film_noop), those of the surface integrator whose settings then name
// the files ("output-settings": the seed's fast integrators). Given to a film that writes
// nothing they would be silently ignored, so where no integrator takes them either, the run
// stops.
pbrt::PluginSpec& outputSpec(const char* flag, std::initializer_list<const char*> names,
                             pbrt::SceneDescription& d, pbrt::PluginRegistry& registry) {
    const pbrt::PluginInfo* film = tableOf(registry, pbrt::PluginCategory::Film, d.film.name);
    if (!film || !film->providesCapability(pbrt::Capability::NoOutput)) return d.film;
    const std::string name = d.surfaceIntegrator.given()
                                 ? d.surfaceIntegrator.name
                                 : pbrt::defaultPluginName(pbrt::PluginCategory::Integrator);
    const pbrt::PluginInfo* integrator = tableOf(registry, pbrt::PluginCategory::Integrator, name);
    if (!integrator) return d.film;  // an unknown integrator: the loader reports it
    bool takes = integrator->providesCapability(pbrt::Capability::OutputSettings);
    for (const char* n : names) takes = takes && integrator->findParam(n);
    if (takes && d.surfaceIntegrator.given()) return d.surfaceIntegrator;
    throw pbrt::UsageError(std::string(flag) + " would be ignored: film '" + film->name +
                           "' writes no file, and surface integrator '" + name +
                           "' names none itself; name a film that writes files (Film "
                           "\"hemicube_vismap\", \"vismap\" or \"image\")");
}

// The command line's --spp, --resolution and --outfile, written over the scene's parameters.
void applyOverrides(const Options& o, pbrt::SceneDescription& d, pbrt::PluginRegistry& registry,
                    const pbrt::SourceFile* commandLine) {
    auto at = [&](int arg) { return pbrt::SourceLocation{commandLine, 1, o.argColumns[arg]}; };
    // A scene that names no film or sampler gets the defaults, which the options then change.
    auto name = [](pbrt::PluginSpec& spec, pbrt::PluginCategory category) {
        if (spec.given()) return;
        spec.name = pbrt::defaultPluginName(category);
        spec.directive = pbrt::categoryDirective(category);
    };
    if (!o.integrator.empty()) {
        d.surfaceIntegrator.name = o.integrator;
        d.surfaceIntegrator.directive = "SurfaceIntegrator";
        d.surfaceIntegrator.params = pbrt::ParamSet{};
    }
    if (!o.sampler.empty()) {
        d.sampler.name = o.sampler;
        d.sampler.directive = "Sampler";
        d.sampler.params = pbrt::ParamSet{};
    }
    if (o.spp > 0) name(d.sampler, pbrt::PluginCategory::Sampler);
    if (o.xResolution > 0 || !o.outfile.empty() || !o.cropWindow.empty())
        name(d.film, pbrt::PluginCategory::Film);
    if (!o.cropWindow.empty()) {
        pbrt::Param p;
        p.type = pbrt::ParamType::Float;
        p.typeName = "float";
        p.name = "cropwindow";
        p.numbers = o.cropWindow;
        d.film.params.add(p);
    }
    if (o.spp > 0) {
        const bool stratified = !d.sampler.given() || d.sampler.name == "stratified";
        if (stratified) {
            const int side = std::max(1, static_cast<int>(std::lround(std::sqrt(o.spp))));
            d.sampler.params.add(integerParam("xsamples", side));
            d.sampler.params.add(integerParam("ysamples", side));
        } else {
            d.sampler.params.add(integerParam("pixelsamples", o.spp));
        }
    }
    if (o.seed >= 0) {
        name(d.sampler, pbrt::PluginCategory::Sampler);
        d.sampler.params.add(integerParam("seed", o.seed));
    }
    if (o.xResolution > 0) {
        pbrt::PluginSpec& target =
            outputSpec("--resolution", {"xresolution", "yresolution"}, d, registry);
        for (pbrt::Param p : {integerParam("xresolution", o.xResolution),
                              integerParam("yresolution", o.yResolution)}) {
            p.location = at(o.resolutionArg);
            target.params.add(p);
        }
    }
    if (!o.outfile.empty()) {
        pbrt::Param p;
        p.type = pbrt::ParamType::String;
        p.typeName = "string";
        p.name = "filename";
        p.strings = {o.outfile};
        p.location = at(o.outfileArg);
        outputSpec("--outfile", {"filename"}, d, registry).params.add(p);
    }
}

// "A:B", "A:" or ":B" (half-open, 0-based).
void parseFrameRange(const std::string& text, Options& o) {
    size_t colon = text.find(':');
    auto number = [&](const std::string& part, int64_t fallback) -> int64_t {
        if (part.empty()) return fallback;
        char* end = nullptr;
        long long v = std::strtoll(part.c_str(), &end, 10);
        if (*end != 0 || v < 0)
            throw pbrt::UsageError("--frames needs A:B with whole numbers 0 <= A <= B, not '" +
                                   text + "'");
        return v;
    };
    if (colon == std::string::npos)
        throw pbrt::UsageError("--frames needs A:B (for example 0:100), not '" + text + "'");
    o.frameBegin = number(text.substr(0, colon), 0);
    o.frameEnd = number(text.substr(colon + 1), INT64_MAX);
    if (o.frameEnd < o.frameBegin)
        throw pbrt::UsageError("--frames A:B needs A <= B, not '" + text + "'");
}

Options parseArguments(int argc, char** argv) {
    Options o;
    auto value = [&](int& i, const char* flag) -> std::string {
        if (i + 1 >= argc) throw pbrt::UsageError(std::string(flag) + " needs a value");
        return argv[++i];
    };
    for (int i = 0; i < argc; ++i) {
        o.commandLine += i ? " " : "";
        o.argColumns.push_back(static_cast<int>(o.commandLine.size()) + 1);
        o.commandLine += argv[i];
    }
    for (int i = 1; i < argc; ++i) {
        std::string a = argv[i];
        if (a == "--help" || a == "-h") {
            std::cout << kUsage;
            std::exit(0);
        } else if (a == "--version") {
            std::cout << "pbrt " << PBRT_VERSION_STRING << " (plugin ABI " << PBRT_PLUGIN_ABI
                      << ")\nplugin directories:\n";
            for (const std::string& dir : pbrt::PluginRegistry::defaultDirectories())
                std::cout << "  " << dir << "\n";
            std::exit(0);
        } else if (a == "--check") {
            o.check = true;
        } else if (a == "--list-plugins") {
            o.listPlugins = true;
        } else if (a == "--plugin-reference") {
            o.reference = true;
        } else if (a == "--describe") {
            o.describe = value(i, "--describe");
        } else if (a == "--quiet") {
            o.quiet = true;
        } else if (a == "--resume") {
            o.resume = true;
        } else if (a == "--frames") {
            parseFrameRange(value(i, "--frames"), o);
        } else if (a == "--spp") {
            o.spp = wholeNumber(value(i, "--spp"), "--spp", 1, 1 << 20);
        } else if (a == "--resolution") {
            o.resolutionArg = i;
            const std::string v = value(i, "--resolution");
            const size_t x = v.find('x');
            if (x == std::string::npos)
                throw pbrt::UsageError("--resolution needs WxH (for example 320x240), not '" + v +
                                       "'");
            o.xResolution = wholeNumber(v.substr(0, x), "--resolution", 1, 65536);
            o.yResolution = wholeNumber(v.substr(x + 1), "--resolution", 1, 65536);
        } else if (a == "--shard") {
            std::string why;
            std::optional<pbrt::ShardSpec> shard = pbrt::parseShard(value(i, "--shard"), &why);
            if (!shard) throw pbrt::UsageError("--shard " + why);
            o.shard = *shard;
        } else if (a == "--manifest") {
            o.manifest = value(i, "--manifest");
        } else if (a == "--cropwindow") {
            o.cropWindow.clear();
            for (int k = 0; k < 4; ++k) {
                const std::string v = value(i, "--cropwindow");
                char* end = nullptr;
                const double x = std::strtod(v.c_str(), &end);
                if (v.empty() || *end != 0 || !(x >= 0 && x <= 1))
                    throw pbrt::UsageError(
                        "--cropwindow needs four fractions X0 X1 Y0 Y1 in [0, 1], not '" + v + "'");
                o.cropWindow.push_back(x);
            }
        } else if (a == "--seed") {
            o.seed = wholeNumber(value(i, "--seed"), "--seed", 0, 2147483647);
        } else if (a == "--integrator") {
            o.integrator = value(i, "--integrator");
        } else if (a == "--sampler") {
            o.sampler = value(i, "--sampler");
        } else if (a == "--outfile") {
            o.outfileArg = i;
            o.outfile = value(i, "--outfile");
        } else if (a == "--stats") {
            o.statsFile = value(i, "--stats");
        } else if (a == "--threads" || a == "--nthreads") {
            std::string v = value(i, "--threads");
            char* end = nullptr;
            long n = std::strtol(v.c_str(), &end, 10);
            if (v.empty() || *end != 0 || n < 1 || n > 4096)
                throw pbrt::UsageError("--threads needs a whole number from 1 to 4096, not '" + v +
                                       "'");
            o.threads = static_cast<int>(n);
        } else if (a.size() > 1 && a[0] == '-') {
            throw pbrt::UsageError("unknown option '" + a + "'");
        } else {
            o.scenes.push_back(a);
        }
    }
    if (o.scenes.empty() && !o.listPlugins && o.describe.empty() && !o.reference)
        throw pbrt::UsageError("no scene file given");
    return o;
}

// "--resolution 7x7: MESSAGE" for a message located at an option of the command line (the
// option and its value, as typed), unless the message names the option already.
std::string withCommandLineOption(const std::string& commandLine, const pbrt::SourceLocation& at,
                                  const std::string& message) {
    if (at.column < 1 || static_cast<size_t>(at.column) > commandLine.size()) return message;
    const size_t start = static_cast<size_t>(at.column) - 1;
    size_t end = commandLine.find(' ', start);
    const std::string option = commandLine.substr(start, end - start);
    if (option.rfind("--", 0) != 0 || message.find(option) != std::string::npos) return message;
    std::string value;
    if (end != std::string::npos) {
        const size_t next = commandLine.find(' ', end + 1);
        value = " " + commandLine.substr(
                          end + 1, next == std::string::npos ? std::string::npos : next - end - 1);
    }
    return option + value + ": " + message;
}

int describe(pbrt::PluginRegistry& registry, const std::string& name) {
    std::vector<std::string> problems;
    std::vector<const pbrt::PluginInfo*> all = pbrt::loadAllPlugins(registry, &problems);
    const std::string text = pbrt::describeAnything(all, name);
    if (!text.empty()) {
        std::cout << text;
        return 0;
    }
    std::vector<std::string> close = pbrt::closestNames(name, pbrt::describableNames(all));
    std::cerr << "pbrt: error: no plugin, filter, light, material, texture or shape named '" << name
              << "'";
    if (!close.empty()) std::cerr << "; did you mean " << pbrt::quotedList(close) << "?";
    std::cerr << " (pbrt --list-plugins lists them)\n";
    return 2;
}

void writeStats(const std::string& path, double seconds) {
    std::ofstream out(path);
    out << pbrt::Stats::instance().toJson(seconds);
    if (!out) throw std::runtime_error("cannot write stats file '" + path + "'");
}

}  // namespace

int main(int argc, char** argv) {
    auto start = std::chrono::steady_clock::now();
    Options options;
    try {
        options = parseArguments(argc, argv);
    } catch (const pbrt::UsageError& e) {
        std::cerr << "pbrt: error: " << e.what() << "\n(pbrt --help shows the options)\n";
        return 2;
    }
    auto seconds = [&] {
        return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    };

    pbrt::PluginRegistry registry;
    if (options.listPlugins || options.reference) {
        std::vector<std::string> problems;
        auto all = pbrt::loadAllPlugins(registry, &problems);
        for (const std::string& p : problems) std::cerr << "pbrt: warning: " << p << "\n";
        std::cout << (options.reference ? pbrt::pluginReferenceMarkdown(all)
                                        : pbrt::listPlugins(all));
        if (options.scenes.empty() && options.describe.empty()) return 0;
    }
    if (!options.describe.empty()) {
        int status = describe(registry, options.describe);
        if (status != 0 || options.scenes.empty()) return status;
    }

    pbrt::setThreadCount(options.threads);
    pbrt::installInterruptHandler();
    // Past a file-size limit (ulimit -f) a write fails with EFBIG and is reported like a full
    // disk, naming the file, instead of the signal ending the process.
    std::signal(SIGXFSZ, SIG_IGN);
    pbrt::Diagnostics diagnostics;
    const pbrt::SourceFile* commandLine =
        pbrt::SourceRegistry::instance().add("command line", options.commandLine);
    int status = 0;
    try {
        pbrt::SceneDescription description = pbrt::parseSceneFiles(options.scenes, diagnostics);
        for (const std::string& f : description.filesRead) pbrt::Stats::instance().addFileRead(f);
        applyOverrides(options, description, registry, commandLine);
        pbrt::LoadedScene loaded = pbrt::loadScene(description, registry, diagnostics);
        if (options.check) {
            if (!options.quiet) {
                const pbrt::Geometry& g = loaded.scene->geometry();
                std::cout
                    << "pbrt: " << options.scenes.back() << ": OK ("
                    << pbrt::counted(static_cast<long long>(g.meshes.size()), "mesh", "meshes")
                    << ", " << pbrt::counted(static_cast<long long>(g.triangleCount()), "triangle")
                    << ", "
                    << pbrt::counted(static_cast<long long>(g.quadrics.size()), "exact quadric")
                    << ", "
                    << pbrt::counted(static_cast<long long>(diagnostics.warningCount()), "warning")
                    << ")\n";
            }
        } else {
            pbrt::RenderJob job{*loaded.scene,         *loaded.sampler, *loaded.camera,
                                *loaded.integrator,    *loaded.film,    loaded.cameraToWorld,
                                pbrt::RenderOptions{}, diagnostics,     {}};
            job.options.quiet = options.quiet;
            job.options.frameBegin = options.frameBegin;
            job.options.frameEnd = options.frameEnd;
            job.options.resume = options.resume;
            job.options.shardIndex = options.shard.index;
            job.options.shardCount = options.shard.count;
            job.options.manifestPath = options.manifest;
            job.options.sceneFiles = options.scenes;
            job.options.commandLine.assign(argv, argv + argc);
            const pbrt::ResolvedPlugin* renderer = loaded.find(pbrt::PluginCategory::Renderer);
            if ((options.shard.count > 1 || !options.manifest.empty()) && renderer &&
                !renderer->module->info->providesCapability(pbrt::Capability::Sequence))
                throw pbrt::UsageError(
                    "--shard and --manifest split a sequence: name Renderer "
                    "\"sequence_renderer\" (renderer '" +
                    renderer->name + "' renders one frame)");
            loaded.renderer->render(job);
            pbrt::Stats& stats = pbrt::Stats::instance();
            if (job.framesResumed > 0 || options.resume)
                stats.setValue("frames_resumed", std::to_string(job.framesResumed));
            // Films' files in frame order, then any an integrator wrote itself (the fast GL
            // integrators sidestep the film).
            std::vector<std::string> others = pbrt::Stats::instance().filesWritten();
            if (job.filesWritten.empty()) job.filesWritten = others;
            if (!options.quiet) {
                // A long sequence writes thousands of files: name a few and count the rest.
                constexpr size_t kListed = 20;
                for (size_t k = 0; k < job.filesWritten.size() && k < kListed; ++k)
                    std::cout << "pbrt: wrote " << job.filesWritten[k] << "\n";
                if (job.filesWritten.size() > kListed)
                    std::cout << "pbrt: ... and " << job.filesWritten.size() - kListed
                              << " more files (" << job.filesWritten.size() << " in all)\n";
            }
            if (!job.failedFrames.empty()) {
                std::string list;
                for (const auto& f : job.failedFrames)
                    list += (list.empty() ? "" : ", ") + std::to_string(f.first);
                pbrt::Stats::instance().setValue("frames_failed", "[" + list + "]");
                std::cerr << "pbrt: error: "
                          << pbrt::counted(static_cast<long long>(job.failedFrames.size()), "frame")
                          << " could not be rendered: " << list << "\n";
                status = 1;
            }
            if (job.framesInterrupted > 0 || pbrt::interruptRequested()) {
                stats.setValue("frames_interrupted", std::to_string(job.framesInterrupted));
                std::cerr << "pbrt: stopped: " << pbrt::countedWas(job.framesInterrupted, "frame")
                          << " not rendered; the files written are complete. "
                             "Run the same command with --resume to render the rest.\n";
                status = 130;
            } else if (options.resume && !options.quiet) {
                std::cout << "pbrt: resumed: " << pbrt::countedWas(job.framesResumed, "frame")
                          << " already complete\n";
            }
        }
    } catch (const pbrt::SceneError& e) {
        // A value given on the command line (--outfile k.jpg) is a usage error, and the
        // message names the option it came from (the plugin's check knows only its parameter).
        if (e.location().file == commandLine) {
            std::cerr << pbrt::formatDiagnostic(
                             pbrt::Severity::Error, e.location(),
                             withCommandLineOption(options.commandLine, e.location(), e.message()))
                      << "\n";
            status = 2;
        } else {
            std::cerr << e.what() << "\n";
            status = 1;
        }
    } catch (const pbrt::UsageError& e) {
        std::cerr << "pbrt: error: " << e.what() << "\n";
        status = 2;
    } catch (const std::exception& e) {
        std::cerr << "pbrt: error: " << e.what() << "\n";
        status = 1;
    }
    if (!options.statsFile.empty()) {
        try {
            writeStats(options.statsFile, seconds());
        } catch (const std::exception& e) {
            std::cerr << "pbrt: error: " << e.what() << "\n";
            status = 1;
        }
    }
    return status;
}
