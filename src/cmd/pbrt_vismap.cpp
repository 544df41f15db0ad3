// pbrt-vismap: inspect, decode, measure, compare and export vismap files.
//
//   pbrt-vismap info FILE...
//   pbrt-vismap decode FILE OUTPREFIX          one EXR per face + the unfolded cross (EXR, PNG)
//   pbrt-vismap stats [--json] FILE...         visible fractions (exact texel weights)
//   pbrt-vismap diff [options] A B             two files, or two directories of vismaps
//   pbrt-vismap ply SCENE SHAPE BASE OUT.ply   per-vertex fractions of a sequence as a PLY mesh
//
// Exit status: 0 success, 1 a bad file or a difference above tolerance, 2 usage error.
#include <dirent.h>
#include <sys/stat.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "core/error.h"
#include "core/hemicube.h"
#include "core/image_io.h"
#include "core/parser.h"
#include "core/shapes.h"
#include "core/stats.h"
#include "core/vismap.h"
#include "core/vismap_stats.h"

namespace {

using pbrt::Vismap;
using pbrt::VismapFrameType;

constexpr const char* kUsage = R"(usage: pbrt-vismap COMMAND ...

  info FILE...                  header, sizes and per-face byte counts
  decode FILE OUTPREFIX         OUTPREFIX.<face>.exr for each face (px nx py ny pz nz, or
                                image) and OUTPREFIX.cross.exr/.png, the unfolded cube
  stats [--json] FILE...        visible fraction (solid-angle weighted) and cosine-weighted
                                visible fraction; --json prints one object per line per file
  diff [--max-texels N] [--max-fraction-diff X] A B
                                compares two vismaps, or every vismap of directory A with the
                                file of the same name in directory B; exit 1 above tolerance
                                (defaults: 0 texels, 0 difference: identical maps)
  ply SCENE SHAPE BASE OUT.ply  writes the mesh of shape number SHAPE (0-based, file order) of
                                SCENE with per-vertex visible fractions read from the sequence
                                BASE (base.ext -> base.<vertex>.ext) as attributes and colours

exit status: 0 success, 1 bad file or difference above tolerance, 2 usage error
)";

struct Usage : std::runtime_error {
    using std::runtime_error::runtime_error;
};

const char* frameTypeName(VismapFrameType t) {
    switch (t) {
        case VismapFrameType::Image:
            return "image";
        case VismapFrameType::Local:
            return "local";
        case VismapFrameType::Global:
            return "global";
    }
    return "?";
}

std::string vec(const glm::dvec3& v) {
    char buf[128];
    std::snprintf(buf, sizeof buf, "[%.17g, %.17g, %.17g]", v.x, v.y, v.z);
    return buf;
}

std::string readBytes(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw std::runtime_error("cannot read '" + path + "'");
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

int info(const std::vector<std::string>& files) {
    for (const std::string& f : files) {
        pbrt::VismapFileInfo i = pbrt::inspectVismap(readBytes(f), f);
        const pbrt::VismapHeader& h = i.header;
        std::cout << f << ":\n  version " << h.version << ", frame " << frameTypeName(h.frameType)
                  << ", " << h.width << "x" << h.height << " x " << h.faceCount << " face(s), "
                  << i.fileBytes << " bytes\n  frame index " << h.frameIndex << "\n  position "
                  << vec(h.position) << "\n  view " << vec(h.view) << "\n  up " << vec(h.up)
                  << "\n";
        for (size_t k = 0; k < i.faceBytes.size(); ++k)
            std::cout << "  face " << pbrt::vismapFaceName(h.frameType, static_cast<int>(k)) << ": "
                      << i.faceBytes[k] << " bytes at offset " << i.faceOffsets[k] << "\n";
    }
    return 0;
}

const char* kFaceFileNames[6] = {"px", "nx", "py", "ny", "pz", "nz"};

pbrt::RGBImage faceImage(const Vismap& m, int face) {
    pbrt::RGBImage img;
    img.width = static_cast<int>(m.header.width);
    img.height = static_cast<int>(m.header.height);
    img.pixels.resize(static_cast<size_t>(img.width) * img.height);
    for (int j = 0; j < img.height; ++j)
        for (int i = 0; i < img.width; ++i) {
            float v = m.at(face, i, j) ? 1.0f : 0.0f;
            if (m.header.frameType == VismapFrameType::Local &&
                !pbrt::aboveHorizon(*pbrt::cubeFaceFromIndex(face), i, j, img.width))
                v = 0.25f;  // never computed
            img.at(i, j) = glm::vec3(v);
        }
    return img;
}

int decode(const std::string& file, const std::string& prefix) {
    Vismap m = pbrt::readVismapFile(file);
    if (m.header.frameType == VismapFrameType::Image) {
        pbrt::writeEXR(prefix + ".image.exr", faceImage(m, 0));
        pbrt::writePNG(prefix + ".image.png", faceImage(m, 0));
        std::cout << "wrote " << prefix << ".image.exr and .png\n";
        return 0;
    }
    const int R = static_cast<int>(m.header.width);
    for (size_t f = 0; f < m.faces.size(); ++f) {
        std::string path = prefix + "." + kFaceFileNames[f] + ".exr";
        pbrt::writeEXR(path, faceImage(m, static_cast<int>(f)));
        std::cout << "wrote " << path << "\n";
    }
    // The unfolded cross: +Y above +Z, then -X +Z +X -Z, then -Y below +Z (faces as stored, rows
    // downwards; neighbouring edges meet as on the cube). Cells without a face are mid grey.
    pbrt::RGBImage cross;
    cross.width = 4 * R;
    cross.height = 3 * R;
    cross.pixels.assign(static_cast<size_t>(cross.width) * cross.height, glm::vec3(0.5f));
    const int cell[6][2] = {{2, 1}, {0, 1}, {1, 0}, {1, 2}, {1, 1}, {3, 1}};
    for (size_t f = 0; f < m.faces.size(); ++f) {
        pbrt::RGBImage face = faceImage(m, static_cast<int>(f));
        for (int j = 0; j < R; ++j)
            for (int i = 0; i < R; ++i)
                cross.at(cell[f][0] * R + i, cell[f][1] * R + j) = face.at(i, j);
    }
    pbrt::writeEXR(prefix + ".cross.exr", cross);
    pbrt::writePNG(prefix + ".cross.png", cross);
    std::cout << "wrote " << prefix << ".cross.exr and " << prefix << ".cross.png\n";
    return 0;
}

int stats(const std::vector<std::string>& files, bool json) {
    for (const std::string& f : files) {
        Vismap m = pbrt::readVismapFile(f);
        pbrt::VisibleFractions v = pbrt::visibleFractions(m);
        char buf[64];
        if (json) {
            std::cout << "{\"file\": " << pbrt::jsonQuote(f) << ", \"frame_type\": \""
                      << frameTypeName(m.header.frameType) << "\", \"resolution\": ["
                      << m.header.width << ", " << m.header.height
                      << "], \"faces\": " << m.header.faceCount
                      << ", \"frame_index\": " << m.header.frameIndex;
            std::snprintf(buf, sizeof buf, "%.17g", v.visible);
            std::cout << ", \"visible_fraction\": " << buf;
            std::snprintf(buf, sizeof buf, "%.17g", v.cosineWeighted);
            std::cout << ", \"cosine_weighted_visible_fraction\": " << buf
                      << ", \"position\": " << vec(m.header.position)
                      << ", \"view\": " << vec(m.header.view) << "}\n";
        } else {
            std::snprintf(buf, sizeof buf, "%.6f %.6f", v.visible, v.cosineWeighted);
            std::cout << f << ": " << frameTypeName(m.header.frameType) << " " << m.header.width
                      << "x" << m.header.height << ", visible fraction / cosine-weighted: " << buf
                      << "\n";
        }
    }
    return 0;
}

bool isDirectory(const std::string& path) {
    struct stat st;
    return ::stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode);
}

std::vector<std::string> directoryFiles(const std::string& dir) {
    std::vector<std::string> out;
    DIR* d = opendir(dir.c_str());
    if (!d) throw std::runtime_error("cannot read directory '" + dir + "'");
    while (dirent* e = readdir(d)) {
        std::string name = e->d_name;
        if (name != "." && name != ".." && !isDirectory(dir + "/" + name)) out.push_back(name);
    }
    closedir(d);
    std::sort(out.begin(), out.end());
    return out;
}

int diff(const std::vector<std::string>& args) {
    int64_t maxTexels = 0;
    double maxFraction = 0;
    std::vector<std::string> paths;
    for (size_t i = 0; i < args.size(); ++i) {
        auto value = [&](const char* flag) {
            if (i + 1 >= args.size()) throw Usage(std::string(flag) + " needs a value");
            return args[++i];
        };
        if (args[i] == "--max-texels")
            maxTexels = std::stoll(value("--max-texels"));
        else if (args[i] == "--max-fraction-diff")
            maxFraction = std::stod(value("--max-fraction-diff"));
        else
            paths.push_back(args[i]);
    }
    if (paths.size() != 2) throw Usage("diff needs two files or two directories");
    std::vector<std::pair<std::string, std::string>> pairs;
    if (isDirectory(paths[0]) && isDirectory(paths[1])) {
        for (const std::string& name : directoryFiles(paths[0]))
            pairs.emplace_back(paths[0] + "/" + name, paths[1] + "/" + name);
    } else {
        pairs.emplace_back(paths[0], paths[1]);
    }
    int64_t texels = 0, differing = 0, framesOver = 0;
    double maxVisible = 0, maxCosine = 0, sumVisible = 0, sumCosine = 0;
    for (const auto& [a, b] : pairs) {
        Vismap ma = pbrt::readVismapFile(a), mb = pbrt::readVismapFile(b);
        if (ma.header.frameType != mb.header.frameType || ma.header.width != mb.header.width ||
            ma.header.height != mb.header.height)
            throw std::runtime_error("'" + a + "' and '" + b +
                                     "' are different kinds of vismap (frame type or resolution)");
        int64_t d = 0;
        for (size_t f = 0; f < ma.faces.size(); ++f)
            for (size_t t = 0; t < ma.faces[f].size(); ++t) d += ma.faces[f][t] != mb.faces[f][t];
        pbrt::VisibleFractions fa = pbrt::visibleFractions(ma), fb = pbrt::visibleFractions(mb);
        double dv = std::abs(fa.visible - fb.visible),
               dc = std::abs(fa.cosineWeighted - fb.cosineWeighted);
        texels += static_cast<int64_t>(ma.faces.size() * ma.faces[0].size());
        differing += d;
        maxVisible = std::max(maxVisible, dv);
        maxCosine = std::max(maxCosine, dc);
        sumVisible += dv;
        sumCosine += dc;
        bool over = d > maxTexels || dv > maxFraction || dc > maxFraction;
        framesOver += over;
        if (d > 0) {
            char buf[128];
            std::snprintf(buf, sizeof buf, "%lld texels differ, fractions differ by %.3g / %.3g",
                          static_cast<long long>(d), dv, dc);
            std::cout << a << " vs " << b << ": " << buf << (over ? " (above tolerance)" : "")
                      << "\n";
        }
    }
    char buf[256];
    std::snprintf(buf, sizeof buf,
                  "%zu frame(s): %lld of %lld texels differ (%.4f%%); visible fraction differs "
                  "by at most %.3g (mean %.3g), cosine-weighted by at most %.3g (mean %.3g)",
                  pairs.size(), static_cast<long long>(differing), static_cast<long long>(texels),
                  texels ? 100.0 * differing / texels : 0.0, maxVisible,
                  pairs.empty() ? 0.0 : sumVisible / pairs.size(), maxCosine,
                  pairs.empty() ? 0.0 : sumCosine / pairs.size());
    std::cout << buf << "\n";
    if (framesOver > 0) {
        std::cout << framesOver << " frame(s) above tolerance\n";
        return 1;
    }
    return 0;
}

// A perceptually ordered ramp from dark blue (0) through teal and green to yellow (1).
glm::vec3 ramp(double v) {
    static const glm::vec3 stops[5] = {{0.18f, 0.0f, 0.33f},
                                       {0.23f, 0.32f, 0.55f},
                                       {0.13f, 0.57f, 0.55f},
                                       {0.37f, 0.79f, 0.38f},
                                       {0.99f, 0.91f, 0.14f}};
    double x = std::clamp(v, 0.0, 1.0) * 4;
    int k = std::min(3, static_cast<int>(x));
    float f = static_cast<float>(x - k);
    return stops[k] * (1 - f) + stops[k + 1] * f;
}

int ply(const std::string& scenePath, int shape, const std::string& base, const std::string& out) {
    pbrt::Diagnostics quiet([](const std::string&) {});
    pbrt::SceneDescription d = pbrt::parseSceneFile(scenePath, quiet);
    pbrt::Geometry g = pbrt::buildGeometry(d, quiet);
    const pbrt::TriangleMesh* mesh = nullptr;
    for (const pbrt::TriangleMesh& m : g.meshes)
        if (m.origin.shapeIndex == shape) mesh = &m;
    if (!mesh)
        throw std::runtime_error("shape " + std::to_string(shape) + " of '" + scenePath +
                                 "' is not a triangle mesh");
    const size_t n = mesh->positions.size();
    std::vector<pbrt::VisibleFractions> fractions(n);
    for (size_t v = 0; v < n; ++v)
        fractions[v] = pbrt::visibleFractions(
            pbrt::readVismapFile(pbrt::insertFileSuffix(base, "." + std::to_string(v))));
    std::ostringstream s;
    s << "ply\nformat binary_little_endian 1.0\ncomment pbrt-vismap: per-vertex visible "
         "fractions of "
      << base << "\nelement vertex " << n
      << "\nproperty float x\nproperty float y\nproperty float z\n"
         "property uchar red\nproperty uchar green\nproperty uchar blue\n"
         "property float visible_fraction\nproperty float cosine_weighted_visible_fraction\n"
         "element face "
      << mesh->triangleCount() << "\nproperty list uchar int vertex_indices\nend_header\n";
    auto put = [&](const void* p, size_t size) {  // the host is little-endian (x86-64, arm64)
        s.write(static_cast<const char*>(p), static_cast<std::streamsize>(size));
    };
    for (size_t v = 0; v < n; ++v) {
        put(&mesh->positions[v], 12);
        glm::vec3 c = ramp(fractions[v].cosineWeighted);
        uint8_t rgb[3] = {static_cast<uint8_t>(std::lround(c.x * 255)),
                          static_cast<uint8_t>(std::lround(c.y * 255)),
                          static_cast<uint8_t>(std::lround(c.z * 255))};
        put(rgb, 3);
        float f[2] = {static_cast<float>(fractions[v].visible),
                      static_cast<float>(fractions[v].cosineWeighted)};
        put(f, 8);
    }
    for (size_t t = 0; t < mesh->triangleCount(); ++t) {
        uint8_t three = 3;
        put(&three, 1);
        int32_t idx[3] = {static_cast<int32_t>(mesh->indices[3 * t]),
                          static_cast<int32_t>(mesh->indices[3 * t + 1]),
                          static_cast<int32_t>(mesh->indices[3 * t + 2])};
        put(idx, 12);
    }
    pbrt::writeFileAtomically(out, s.str());
    std::cout << "wrote " << out << " (" << n << " vertices)\n";
    return 0;
}

int run(const std::vector<std::string>& a) {
    if (a.empty()) throw Usage("no command");
    const std::string& cmd = a[0];
    std::vector<std::string> rest(a.begin() + 1, a.end());
    if (cmd == "--help" || cmd == "-h" || cmd == "help") {
        std::cout << kUsage;
        return 0;
    }
    if (cmd == "info") {
        if (rest.empty()) throw Usage("info needs a file");
        return info(rest);
    }
    if (cmd == "decode") {
        if (rest.size() != 2) throw Usage("decode needs FILE OUTPREFIX");
        return decode(rest[0], rest[1]);
    }
    if (cmd == "stats") {
        bool json = !rest.empty() && rest[0] == "--json";
        if (json) rest.erase(rest.begin());
        if (rest.empty()) throw Usage("stats needs a file");
        return stats(rest, json);
    }
    if (cmd == "diff") return diff(rest);
    if (cmd == "ply") {
        if (rest.size() != 4) throw Usage("ply needs SCENE SHAPE BASE OUT.ply");
        char* end = nullptr;
        long shape = std::strtol(rest[1].c_str(), &end, 10);
        if (*end != 0 || shape < 0) throw Usage("ply: SHAPE must be a shape number");
        return ply(rest[0], static_cast<int>(shape), rest[2], rest[3]);
    }
    throw Usage("unknown command '" + cmd + "'");
}

}  // namespace

int main(int argc, char** argv) {
    std::vector<std::string> args(argv + 1, argv + argc);
    try {
        return run(args);
    } catch (const Usage& e) {
        std::cerr << "pbrt-vismap: error: " << e.what() << "\n" << kUsage;
        return 2;
    } catch (const pbrt::SceneError& e) {
        std::cerr << e.what() << "\n";
        return 1;
    } catch (const std::exception& e) {
        std::cerr << "pbrt-vismap: error: " << e.what() << "\n";
        return 1;
    }
}
