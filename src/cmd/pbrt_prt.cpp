// pbrt-prt: precomputed radiance transfer from vismaps, and relighting with it.
//
//   pbrt-prt transfer (--sh ORDER | --haar [--keep N]) -o OUT.prt MAP.vismap...
//   pbrt-prt info FILE.prt
//   pbrt-prt relight FILE.prt ENV [--scale S] [--rotate DEG AX AY AZ] [--wavelets N]
//                    [--albedo R G B]
//
// Exit status: 0 success, 1 a bad file (named), 2 usage error.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include <glm/geometric.hpp>

#include "cmd/cli_numbers.h"
#include "cmd/cli_usage.h"
#include "core/hemicube/hemicube.h"
#include "core/image/image_io.h"
#include "core/runtime/error.h"
#include "core/vismap/vismap.h"
#include "core/vismap/vismap_source.h"
#include "prt/haar.h"
#include "prt/lighting.h"
#include "prt/prt_file.h"
#include "prt/sh.h"
#include "prt/transfer.h"

namespace {

using pbrt::prt::PrtTransfer;

constexpr const char* kUsage = R"(usage: pbrt-prt COMMAND ...

  transfer (--sh ORDER | --haar [--keep N]) -o OUT.prt MAP.vismap...
                 diffuse shadowed transfer of each vertex's vismap (its frame_index is the
                 vertex index). --sh ORDER (1..12 bands) needs local maps (hemicubes);
                 --haar needs global maps (world-axis cube maps, R a power of two), whose
                 header view is the vertex normal (as the sequence renderer writes it); the
                 nonzero wavelet coefficients are stored, or only the N largest with --keep N
  info FILE.prt  basis, order or resolution, vertices, sizes
  relight FILE.prt ENV [--scale S] [--rotate DEG AX AY AZ] [--wavelets N] [--albedo R G B]
                 prints {"vertex": i, "rgb": [r, g, b]} per vertex: albedo * sum_k L_k t_k,
                 the diffuse radiance under the latitude-longitude environment ENV (an EXR,
                 or "constant" for radiance 1 everywhere) scaled by S and rotated DEG degrees
                 about the axis (AX, AY, AZ); --wavelets N keeps the N largest lighting
                 coefficients (Haar files only; default all)
)";

using Usage = pbrt::CliUsageError;

std::string number(double v) {
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%.9g", v);
    return buffer;
}

size_t storedBytes(const PrtTransfer& t) {
    size_t bytes = 0;
    for (size_t v = 0; v < t.vertices.size(); ++v)
        bytes += 8 + (t.basis == PrtTransfer::Basis::Sh ? 4 * t.dense[v].size()
                                                        : 8 * t.sparse[v].size());
    return bytes;
}

std::string describeBasis(const PrtTransfer& t) {
    if (t.basis == PrtTransfer::Basis::Sh)
        return "sh order " + std::to_string(t.order) + " (" + std::to_string(t.order * t.order) +
               " coefficients)";
    return "haar resolution " + std::to_string(t.resolution) + " (" +
           std::to_string(6 * t.resolution * t.resolution) + " coefficients)";
}

int transfer(const std::vector<std::string>& args) {
    int order = 0;
    bool haar = false;
    long long keep = -1;
    std::string output;
    std::vector<std::string> maps;
    for (size_t i = 0; i < args.size(); ++i) {
        const std::string& a = args[i];
        if (a == "--sh") {
            if (i + 1 >= args.size()) throw Usage("transfer: --sh needs an ORDER");
            order = static_cast<int>(
                pbrt::parseCliInteger(args[++i], "transfer: --sh", 1, pbrt::prt::kMaxShOrder));
        } else if (a == "--haar") {
            haar = true;
        } else if (a == "--keep") {
            if (i + 1 >= args.size()) throw Usage("transfer: --keep needs N");
            keep = pbrt::parseCliInteger(args[++i], "transfer: --keep", 1, 1LL << 32);
        } else if (a == "-o") {
            if (i + 1 >= args.size()) throw Usage("transfer: -o needs a file name");
            output = args[++i];
        } else if (a.size() > 1 && a[0] == '-') {
            throw Usage("transfer: unknown option '" + a + "'");
        } else {
            maps.push_back(a);
        }
    }
    if ((order > 0) == haar) throw Usage("transfer needs exactly one of --sh ORDER and --haar");
    if (keep >= 0 && !haar) throw Usage("transfer: --keep applies to --haar only");
    if (output.empty()) throw Usage("transfer needs -o OUT.prt");
    if (maps.empty()) throw Usage("transfer needs at least one vismap");

    PrtTransfer out;
    out.basis = haar ? PrtTransfer::Basis::Haar : PrtTransfer::Basis::Sh;
    out.order = order;
    // Ordered by vertex index; a vertex given twice is an error.
    std::map<uint32_t, size_t> byVertex;
    std::vector<std::vector<float>> dense;
    std::vector<std::vector<std::pair<uint32_t, float>>> sparse;
    std::map<uint32_t, std::string> fileOf;
    std::vector<pbrt::VismapRef> refs;  // bundles expanded into their frames
    for (const std::string& path : maps)
        for (pbrt::VismapRef& r : pbrt::vismapRefs(path)) refs.push_back(std::move(r));
    std::map<uint32_t, std::shared_ptr<const pbrt::HemicubeWeights>> heldWeights;
    for (const pbrt::VismapRef& ref : refs) {
        const std::string& path = ref.name;
        const pbrt::Vismap map = ref.read();
        // Held for the command: the table of a resolution is then built once, not per map.
        if (map.header.frameType != pbrt::VismapFrameType::Image &&
            !heldWeights.count(map.header.width))
            heldWeights[map.header.width] =
                pbrt::sharedHemicubeWeights(static_cast<int>(map.header.width));
        const int64_t index = map.header.frameIndex;
        if (index < 0 || index > 0xFFFFFFFFll)
            throw std::runtime_error(path + ": frame index " + std::to_string(index) +
                                     " is not a vertex index");
        const uint32_t vertex = static_cast<uint32_t>(index);
        if (fileOf.count(vertex))
            throw std::runtime_error(path + ": vertex " + std::to_string(vertex) +
                                     " was given already by " + fileOf[vertex]);
        fileOf[vertex] = path;
        try {
            if (!haar) {
                if (map.header.frameType != pbrt::VismapFrameType::Local)
                    throw std::invalid_argument(
                        "--sh needs local (hemicube) vismaps, this one is " +
                        pbrt::vismapFrameTypeName(map.header.frameType));
                const std::vector<double> t = pbrt::prt::shTransferFromVismap(map, order);
                byVertex[vertex] = dense.size();
                dense.emplace_back(t.begin(), t.end());
            } else {
                if (map.header.frameType != pbrt::VismapFrameType::Global)
                    throw std::invalid_argument(
                        "--haar needs global (cube map) vismaps, this one is " +
                        pbrt::vismapFrameTypeName(map.header.frameType));
                const int r = static_cast<int>(map.header.width);
                if (out.resolution == 0) out.resolution = r;
                if (r != out.resolution)
                    throw std::invalid_argument("resolution " + std::to_string(r) +
                                                " differs from the first map's " +
                                                std::to_string(out.resolution));
                const std::vector<double> t =
                    pbrt::prt::haarTransferFromVismap(map, map.header.view);
                std::vector<uint32_t> indices;
                if (keep >= 0) {
                    indices = pbrt::prt::largestCoefficients(t, static_cast<size_t>(keep));
                    std::sort(indices.begin(), indices.end());
                } else {
                    for (size_t k = 0; k < t.size(); ++k)
                        if (t[k] != 0) indices.push_back(static_cast<uint32_t>(k));
                }
                std::vector<std::pair<uint32_t, float>> s;
                for (uint32_t k : indices)
                    if (static_cast<float>(t[k]) != 0) s.emplace_back(k, static_cast<float>(t[k]));
                byVertex[vertex] = sparse.size();
                sparse.push_back(std::move(s));
            }
        } catch (const std::invalid_argument& e) {
            throw std::runtime_error(path + ": " + e.what());
        }
    }
    for (const auto& [vertex, k] : byVertex) {
        out.vertices.push_back(vertex);
        if (haar)
            out.sparse.push_back(std::move(sparse[k]));
        else
            out.dense.push_back(std::move(dense[k]));
    }
    pbrt::prt::writePrtFile(output, out);
    const size_t bytes = storedBytes(out);
    std::cout << output << ": " << out.vertices.size() << " vertices, " << describeBasis(out)
              << ", " << number(static_cast<double>(bytes) / out.vertices.size())
              << " bytes per vertex\n";
    return 0;
}

int info(const std::vector<std::string>& args) {
    if (args.size() != 1) throw Usage("info needs one FILE.prt");
    const PrtTransfer t = pbrt::prt::readPrtFile(args[0]);
    const size_t n = t.vertices.size();
    size_t values = 0, minValues = n ? SIZE_MAX : 0, maxValues = 0;
    for (size_t v = 0; v < n; ++v) {
        const size_t c = t.basis == PrtTransfer::Basis::Sh ? t.dense[v].size() : t.sparse[v].size();
        values += c;
        minValues = std::min(minValues, c);
        maxValues = std::max(maxValues, c);
    }
    const size_t bytes = storedBytes(t);
    std::cout << args[0] << ": basis " << describeBasis(t) << "\n"
              << "  vertices: " << n;
    if (n) std::cout << " (indices " << t.vertices.front() << " .. " << t.vertices.back() << ")";
    std::cout << "\n  stored values per vertex: min " << minValues << ", mean "
              << number(n ? static_cast<double>(values) / n : 0) << ", max " << maxValues << "\n"
              << "  bytes per vertex: " << number(n ? static_cast<double>(bytes) / n : 0) << "\n"
              << "  file bytes: " << bytes + pbrt::prt::kPrtHeaderBytes + 4 << "\n";
    return 0;
}

int relight(const std::vector<std::string>& args) {
    std::vector<std::string> positional;
    double scale = 1;
    double degrees = 0;
    glm::dvec3 axis(0, 0, 1), albedo(1.0);
    long long wavelets = -1;
    for (size_t i = 0; i < args.size(); ++i) {
        const std::string& a = args[i];
        auto need = [&](size_t n) {
            if (i + n >= args.size())
                throw Usage("relight: " + a + " needs " + std::to_string(n) + " value" +
                            (n > 1 ? "s" : ""));
        };
        if (a == "--scale") {
            need(1);
            scale = pbrt::parseCliNumber(args[++i], "relight: --scale", 0);
        } else if (a == "--rotate") {
            need(4);
            degrees = pbrt::parseCliNumber(args[i + 1], "relight: --rotate DEG");
            axis = {pbrt::parseCliNumber(args[i + 2], "relight: --rotate AX"),
                    pbrt::parseCliNumber(args[i + 3], "relight: --rotate AY"),
                    pbrt::parseCliNumber(args[i + 4], "relight: --rotate AZ")};
            i += 4;
            if (!(glm::length(axis) > 0) || !std::isfinite(glm::length(axis)))
                throw Usage("relight: --rotate needs a non-zero axis");
        } else if (a == "--wavelets") {
            need(1);
            wavelets = pbrt::parseCliInteger(args[++i], "relight: --wavelets", 1, 1LL << 32);
        } else if (a == "--albedo") {
            need(3);
            albedo = {pbrt::parseCliNumber(args[i + 1], "relight: --albedo R", 0),
                      pbrt::parseCliNumber(args[i + 2], "relight: --albedo G", 0),
                      pbrt::parseCliNumber(args[i + 3], "relight: --albedo B", 0)};
            i += 3;
        } else if (a.size() > 1 && a[0] == '-') {
            throw Usage("relight: unknown option '" + a + "'");
        } else {
            positional.push_back(a);
        }
    }
    if (positional.size() != 2) throw Usage("relight needs FILE.prt and ENV");
    const PrtTransfer t = pbrt::prt::readPrtFile(positional[0]);
    if (wavelets >= 0 && t.basis != PrtTransfer::Basis::Haar)
        throw Usage("relight: --wavelets needs a Haar transfer file; " + positional[0] +
                    " holds spherical harmonics");

    pbrt::prt::Environment env;
    if (positional[1] != "constant") env.latlong = pbrt::readEXR(positional[1]);
    env.scale = glm::dvec3(scale);
    env.lightToWorld = pbrt::prt::rotationMatrix(degrees, axis) * env.lightToWorld;
    std::vector<glm::dvec3> lighting;
    if (t.basis == PrtTransfer::Basis::Sh) {
        lighting = pbrt::prt::shProjectEnvironment(env, t.order);
    } else {
        lighting = pbrt::prt::haarProjectEnvironment(env, t.resolution);
        if (wavelets >= 0) pbrt::prt::keepLargest(lighting, static_cast<size_t>(wavelets));
    }
    std::string line;
    for (size_t v = 0; v < t.vertices.size(); ++v) {
        glm::dvec3 sum(0.0);
        if (t.basis == PrtTransfer::Basis::Sh) {
            for (size_t k = 0; k < t.dense[v].size(); ++k)
                sum += lighting[k] * double(t.dense[v][k]);
        } else {
            for (const auto& [k, value] : t.sparse[v]) sum += lighting[k] * double(value);
        }
        const glm::dvec3 rgb = albedo * sum;
        line = "{\"vertex\": " + std::to_string(t.vertices[v]) + ", \"rgb\": [" + number(rgb.r) +
               ", " + number(rgb.g) + ", " + number(rgb.b) + "]}\n";
        std::cout << line;
    }
    return 0;
}

int run(std::vector<std::string> args) {
    if (args.empty()) throw Usage("no command");
    const std::string cmd = args[0];
    args.erase(args.begin());
    if (pbrt::printedCommandHelp(kUsage, "pbrt-prt", cmd, args)) return 0;
    if (cmd == "-h" || cmd == "--help" || cmd == "help") {
        std::cout << kUsage;
        return 0;
    }
    if (cmd == "transfer") return transfer(args);
    if (cmd == "info") return info(args);
    if (cmd == "relight") return relight(args);
    throw Usage("unknown command '" + cmd + "'");
}

}  // namespace

int main(int argc, char** argv) {
    pbrt::setDiagnosticProgramName("pbrt-prt");
    std::vector<std::string> args(argv + 1, argv + argc);
    try {
        return run(args);
    } catch (const Usage& e) {
        std::cerr << "pbrt-prt: error: " << e.what() << "\n" << kUsage;
        return 2;
    } catch (const std::exception& e) {
        std::cerr << "pbrt-prt: error: " << e.what() << "\n";
        return 1;
    }
}
