// pbrt-vismap: inspect, decode, measure, compare and export vismap files.
//
//   pbrt-vismap info FILE...
//   pbrt-vismap decode FILE OUTPREFIX          one EXR per face + the unfolded cross (EXR, PNG)
//   pbrt-vismap stats [--json] FILE...         visible fractions (exact texel weights)
//   pbrt-vismap diff [options] A B             two files, or two directories of vismaps
//   pbrt-vismap ply SCENE SHAPE BASE OUT.ply   per-vertex fractions and frame normals of a
//                                              sequence as a PLY mesh
//   pbrt-vismap render SCENE SHAPE BASE OUT.png  a picture of the mesh coloured by them
//   pbrt-vismap verify MANIFEST-OR-DIR...      a sharded sequence: missing or corrupt frames
//
// Every command reads binary (texel encoding binary-rle) and fractional (coverage-float) maps;
// a coverage texel counts with its visible fraction wherever texels are shown or summed.
//
// Exit status: 0 success, 1 a bad file or a difference above tolerance, 2 usage error.
#include <dirent.h>
#include <sys/stat.h>

#include <algorithm>
#include <charconv>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <glm/geometric.hpp>
#include <glm/matrix.hpp>
#include <iostream>
#include <iterator>
#include <limits>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <map>
#include "cmd/cli_numbers.h"
#include "cmd/cli_usage.h"
#include "cmd/picture_labels.h"
#include "core/geometry/vertex_frames.h"
#include "core/hemicube/hemicube.h"
#include "core/image/image_io.h"
#include "core/pipeline/shard.h"
#include "core/plugin/camera_util.h"
#include "core/plugin/plugin_registry.h"
#include "core/runtime/error.h"
#include "core/runtime/stats.h"
#include "core/scene/parser.h"
#include "core/scene/shapes.h"
#include "core/vismap/vismap.h"
#include "core/vismap/vismap_source.h"
#include "core/vismap/vismap_stats.h"

namespace {

using pbrt::Vismap;
using pbrt::VismapFrameType;

constexpr const char* kUsage = R"(usage: pbrt-vismap COMMAND ...

Every FILE may be a vismap file, a bundle (a directory such as bunny.vismaps, or one of its
chunk files: every frame in it) or one frame of a bundle (BUNDLE:N); every BASE a sequence's
per-frame files (base.ext -> base.<frame>.ext) or a bundle.

  info FILE...                  header, texel encoding (binary-rle or coverage-float), the exact
                                fractions a coverage map records, sizes and per-face byte counts
  decode [--scale N] [--no-labels] FILE OUTPREFIX
                                OUTPREFIX.<face>.exr for each face (px nx py ny pz nz, or
                                image) and OUTPREFIX.cross.exr/.png, the unfolded cube (the
                                PNG enlarged N times, each face named in its corner unless
                                --no-labels or too small); a coverage map's texels as grey
                                levels
  stats [--json] FILE...        visible fraction (solid-angle weighted) and cosine-weighted
                                visible fraction (coverage maps: weighted by each texel's
                                coverage; also their fractional texels and recorded exact
                                fractions); --json prints one object per line per file
  diff [--max-texels N] [--max-fraction-diff X] A B
                                compares two vismaps, or the vismaps of two directories by
                                name (where either is a bundle: by frame index), texel value
                                by texel value (a binary map is a coverage
                                map of 0s and 1s; with a coverage map also the largest
                                |difference| of a texel). In directories only vismap files (by
                                their first bytes) are compared; one missing from either side
                                is counted and named. Prints a summary and a result line; exit
                                1 above tolerance (N texels of a frame, X of either fraction;
                                defaults 0 and 0: identical maps), for a missing or unreadable
                                file, or when neither directory holds a vismap
  ply SCENE SHAPE BASE OUT.ply  writes the mesh of shape number SHAPE (0-based, file order) of
                                SCENE with per-vertex visible fractions read from the sequence
                                BASE (base.ext -> base.<vertex>.ext) as attributes and colours,
                                and as normals the ones the frames were rendered about (SCENE's
                                orientation); the faces are rewound if the file's winding
                                points against them. Exit 1 if a vismap's frame has another
                                normal (not this scene's sequence)
  render [--size WxH] [--up X Y Z] [--grey | --plain] SCENE SHAPE BASE OUT.png
                                a picture of that mesh coloured by cosine-weighted visible
                                fraction (dark blue 0 ... yellow 1, a colour bar below), seen
                                from above: --up, else the scene camera's up, else the way an
                                open surface faces, else the middle of the mesh's extents;
                                --grey: the fraction as a grey level, unlit (ambient
                                occlusion); --plain: plain grey under a headlight (no maps
                                shown); vertices without a map are shown grey (red with --grey)

  pack [--frames A:B] SOURCE... OUT.vismaps
                                the vismaps of the sources (files, directories of them,
                                bundles) as one bundle, in the chunks a run over frames [A, B)
                                writes (default: the frames the sources hold)
  merge [--frames A:B] BUNDLE... OUT.vismaps
                                the bundles of a sequence's shards as the bundle one run writes,
                                byte for byte (default range: the shards' chunks')
  unpack BUNDLE OUTBASE         a bundle's frames as per-frame files OUTBASE -> base.<frame>.ext,
                                the bytes a run with that filename writes

  verify MANIFEST-OR-DIR...     checks the shards of a sequence (pbrt --shard I/N --manifest):
                                every shard there, every frame's files present with the size
                                and hash the manifest recorded, vismaps decoding and holding
                                their frame; prints the frames to rerun and the commands that
                                rerun them (a directory: every *.manifest file in it)

exit status: 0 success, 1 bad file or difference above tolerance (verify: frames to rerun),
2 usage error
)";

using Usage = pbrt::CliUsageError;

// A double as printf's "%.17g" writes it (to_chars with a precision is specified to), without
// printf's cost, which dominated `stats` over a bundle.
void appendG17(std::string& out, double v) {
    char buf[64];
    const std::to_chars_result r =
        std::to_chars(buf, buf + sizeof buf, v, std::chars_format::general, 17);
    out.append(buf, r.ptr);
}

std::string vec(const glm::dvec3& v) {
    std::string out = "[";
    appendG17(out, v.x);
    out += ", ";
    appendG17(out, v.y);
    out += ", ";
    appendG17(out, v.z);
    out += "]";
    return out;
}

bool isCoverage(const Vismap& m) {
    return m.header.texelEncoding == pbrt::VismapTexelEncoding::CoverageFloat;
}

// An exact fraction of a coverage map's header: the number, or "not given" for NaN.
std::string exactText(double v) {
    if (std::isnan(v)) return "not given";
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.17g", v);
    return buf;
}
// The same for JSON: the number, or null.
std::string exactJson(double v) {
    return std::isnan(v) ? "null" : exactText(v);
}

bool isDirectory(const std::string& path);

// The texel weights of a hemicube resolution are shared only while someone holds them: the
// command holds each resolution it meets for its whole life, so that thousands of maps of one
// resolution build the table once.
void holdWeights(const pbrt::VismapHeader& h) {
    static std::map<uint32_t, std::shared_ptr<const pbrt::FractionTables>> held;
    if (h.frameType == VismapFrameType::Image || held.count(h.width)) return;
    held[h.width] = pbrt::sharedFractionTables(static_cast<int>(h.width));
}

// The maps of the command line's paths, bundles expanded into their frames.
std::vector<pbrt::VismapRef> refsOf(const std::vector<std::string>& paths) {
    std::vector<pbrt::VismapRef> refs;
    for (const std::string& p : paths) {
        if (!pbrt::isBundle(p) && isDirectory(p))
            pbrt::readVismapBytes(p);  // "cannot read: it is a directory"
        for (pbrt::VismapRef& r : pbrt::vismapRefs(p)) refs.push_back(std::move(r));
    }
    return refs;
}

int info(const std::vector<std::string>& files) {
    for (const pbrt::VismapRef& ref : refsOf(files)) {
        const std::string& f = ref.name;
        pbrt::VismapFileInfo i = pbrt::inspectVismap(ref.bytes(), f);
        const pbrt::VismapHeader& h = i.header;
        std::cout << f << ":\n  version " << h.version << ", frame "
                  << vismapFrameTypeName(h.frameType) << ", " << h.width << "x" << h.height << " x "
                  << h.faceCount << " face(s), " << i.fileBytes << " bytes\n  texel encoding "
                  << pbrt::vismapTexelEncodingName(h.texelEncoding) << "\n";
        if (h.texelEncoding == pbrt::VismapTexelEncoding::CoverageFloat)
            std::cout << "  exact visible fraction " << exactText(h.exactVisible)
                      << ", cosine-weighted " << exactText(h.exactCosineWeighted) << "\n";
        std::cout << "  frame index " << h.frameIndex << "\n  position " << vec(h.position)
                  << "\n  view " << vec(h.view) << "\n  up " << vec(h.up) << "\n";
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
            // 0 or 1, or a coverage map's visible fraction as a grey level.
            float v = static_cast<float>(
                pbrt::vismapTexelValue(m, face, static_cast<size_t>(j) * img.width + i));
            if (m.header.frameType == VismapFrameType::Local &&
                !pbrt::aboveHorizon(*pbrt::cubeFaceFromIndex(face), i, j, img.width))
                v = 0.25f;  // never computed
            img.at(i, j) = glm::vec3(v);
        }
    return img;
}

int decode(const std::string& file, const std::string& prefix, int scale, bool labels) {
    const std::vector<pbrt::VismapRef> refs = refsOf({file});
    if (refs.size() != 1)
        throw std::runtime_error("'" + file + "' holds " + std::to_string(refs.size()) +
                                 " frames: name one as " + file + ":<frame>");
    Vismap m = refs[0].read();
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
    pbrt::RGBImage shown = cross;  // the PNG is for looking at: enlarged, nearest texel
    shown.width = cross.width * scale;
    shown.height = cross.height * scale;
    shown.pixels.resize(static_cast<size_t>(shown.width) * shown.height);
    for (int y = 0; y < shown.height; ++y)
        for (int x = 0; x < shown.width; ++x) shown.at(x, y) = cross.at(x / scale, y / scale);
    // Each face's name in its top-left corner, in the PNG only (the EXR keeps every texel).
    if (labels) {
        const int faceSize = R * scale;
        const int labelScale = std::max(1, faceSize / 64);
        if (faceSize >= pbrt::labelWidth("+X", labelScale) * 2)
            for (size_t f = 0; f < m.faces.size(); ++f)
                pbrt::drawLabel(shown,
                                pbrt::cubeFaceName(*pbrt::cubeFaceFromIndex(static_cast<int>(f))),
                                cell[f][0] * faceSize + 1, cell[f][1] * faceSize + 1, labelScale,
                                glm::vec3(1.0f, 0.35f, 0.1f), glm::vec3(0.0f));
    }
    pbrt::writePNG(prefix + ".cross.png", shown);
    std::cout << "wrote " << prefix << ".cross.exr and " << prefix << ".cross.png\n";
    return 0;
}

int stats(const std::vector<std::string>& files, bool json) {
    std::string line;
    for (const pbrt::VismapRef& ref : refsOf(files)) {
        const std::string& f = ref.name;
        const pbrt::VismapSummary s = pbrt::summarizeVismap(ref.bytes(), f);
        holdWeights(s.header);
        const pbrt::VismapHeader& h = s.header;
        const pbrt::VisibleFractions& v = s.fractions;
        const bool coverage = h.texelEncoding == pbrt::VismapTexelEncoding::CoverageFloat;
        line.clear();
        if (json) {
            line += "{\"file\": " + pbrt::jsonQuote(f) + ", \"frame_type\": \"" +
                    vismapFrameTypeName(h.frameType) + "\", \"resolution\": [" +
                    std::to_string(h.width) + ", " + std::to_string(h.height) +
                    "], \"faces\": " + std::to_string(h.faceCount) +
                    ", \"frame_index\": " + std::to_string(h.frameIndex) +
                    ", \"visible_fraction\": ";
            appendG17(line, v.visible);
            line += ", \"cosine_weighted_visible_fraction\": ";
            appendG17(line, v.cosineWeighted);
            line += ", \"position\": " + vec(h.position) + ", \"view\": " + vec(h.view) +
                    ", \"texel_encoding\": \"" + pbrt::vismapTexelEncodingName(h.texelEncoding) +
                    "\"";
            if (coverage)
                line += ", \"fractional_texels\": " + std::to_string(s.fractionalTexels) +
                        ", \"exact_visible_fraction\": " + exactJson(h.exactVisible) +
                        ", \"exact_cosine_weighted_visible_fraction\": " +
                        exactJson(h.exactCosineWeighted);
            line += "}\n";
        } else {
            char buf[64];
            std::snprintf(buf, sizeof buf, "%.6f %.6f", v.visible, v.cosineWeighted);
            line += f + ": " + vismapFrameTypeName(h.frameType) + " " + std::to_string(h.width) +
                    "x" + std::to_string(h.height) + ", visible fraction / cosine-weighted: " + buf;
            if (coverage) {
                line += "; coverage-float, " + std::to_string(s.fractionalTexels) +
                        " fractional texel(s)";
                const double ev = h.exactVisible, ec = h.exactCosineWeighted;
                if (!std::isnan(ev) || !std::isnan(ec))
                    line += ", exact " + exactText(ev) + " / " + exactText(ec);
            }
            line += "\n";
        }
        std::cout.write(line.data(), static_cast<std::streamsize>(line.size()));
    }
    return 0;
}

bool isDirectory(const std::string& path) {
    struct stat st;
    return ::stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode);
}

bool isRegularFile(const std::string& path) {
    struct stat st;
    return ::stat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode);
}

// Whether the file begins with the vismap magic (docs/formats.md). Directories of vismaps hold
// other files too (run.sh's out/ has a .ply, a .png and stats.json; the seed's maps end in
// .dat), so diff decides by content which files are vismaps and leaves the others alone.
bool startsWithVismapMagic(const std::string& path) {
    static const char kMagic[8] = {'\x89', 'V', 'I', 'S', 'M', 'A', 'P', '\n'};
    std::ifstream in(path, std::ios::binary);
    char head[8] = {};
    return in.read(head, sizeof head) && std::memcmp(head, kMagic, sizeof kMagic) == 0;
}

// The names of the vismap files directly in `dir` (hidden files left out), sorted.
std::vector<std::string> vismapFileNames(const std::string& dir) {
    std::vector<std::string> out;
    DIR* d = opendir(dir.c_str());
    if (!d)
        throw std::runtime_error("cannot read directory '" + dir + "': " + std::strerror(errno));
    while (dirent* e = readdir(d)) {
        std::string name = e->d_name;
        const std::string path = dir + "/" + name;
        if (name[0] != '.' && isRegularFile(path) && startsWithVismapMagic(path))
            out.push_back(name);
    }
    closedir(d);
    std::sort(out.begin(), out.end());
    return out;
}

struct DiffTolerance {
    int64_t maxTexels = 0;
    double maxFraction = 0;
};

// What the pairs compared so far add up to.
struct DiffTotals {
    int64_t frames = 0, texels = 0, differing = 0, framesOver = 0, offSilhouette = 0;
    double maxVisible = 0, maxCosine = 0, sumVisible = 0, sumCosine = 0;
    // Texels compare by value (vismapTexelValue): a binary map is a coverage map of 0s and 1s.
    // Where a coverage map takes part, the largest |difference| of a texel is reported too.
    bool anyCoverage = false;
    double maxTexelDiff = 0;
};

// Compares one pair of files, adding to the totals; throws if either cannot be read or the two
// are different kinds of map.
void diffPair(const pbrt::VismapRef& ra, const pbrt::VismapRef& rb, const DiffTolerance& tolerance,
              DiffTotals& t) {
    const std::string& a = ra.name;
    const std::string& b = rb.name;
    Vismap ma = ra.read(), mb = rb.read();
    holdWeights(ma.header);
    if (ma.header.frameType != mb.header.frameType || ma.header.width != mb.header.width ||
        ma.header.height != mb.header.height)
        throw std::runtime_error("'" + a + "' and '" + b +
                                 "' are different kinds of vismap (frame type or resolution)");
    const bool coverage = isCoverage(ma) || isCoverage(mb);
    t.anyCoverage = t.anyCoverage || coverage;
    int64_t d = 0, off = 0;
    double maxDiff = 0;
    const int W = static_cast<int>(ma.header.width), H = static_cast<int>(ma.header.height);
    auto value = [&](const Vismap& m, size_t f, int i, int j) {
        return pbrt::vismapTexelValue(m, static_cast<int>(f), static_cast<size_t>(j) * W + i);
    };
    // A texel lies on a silhouette when its 3x3 neighbourhood on the face is not uniform in
    // one of the maps (texels at a face's edge count as on it: the neighbour is elsewhere).
    auto onSilhouette = [&](const Vismap& m, size_t f, int i, int j) {
        const double v = value(m, f, i, j);
        for (int dj = -1; dj <= 1; ++dj)
            for (int di = -1; di <= 1; ++di) {
                int x = i + di, y = j + dj;
                if (x < 0 || y < 0 || x >= W || y >= H) return true;
                if (value(m, f, x, y) != v) return true;
            }
        return false;
    };
    for (size_t f = 0; f < ma.header.faceCount; ++f)
        for (int j = 0; j < H; ++j)
            for (int i = 0; i < W; ++i) {
                const double va = value(ma, f, i, j), vb = value(mb, f, i, j);
                if (va == vb) continue;
                ++d;
                maxDiff = std::max(maxDiff, std::abs(va - vb));
                if (!onSilhouette(ma, f, i, j) && !onSilhouette(mb, f, i, j)) ++off;
            }
    t.maxTexelDiff = std::max(t.maxTexelDiff, maxDiff);
    t.offSilhouette += off;
    pbrt::VisibleFractions fa = pbrt::visibleFractions(ma), fb = pbrt::visibleFractions(mb);
    double dv = std::abs(fa.visible - fb.visible),
           dc = std::abs(fa.cosineWeighted - fb.cosineWeighted);
    ++t.frames;
    t.texels += static_cast<int64_t>(ma.header.faceCount) * W * H;
    t.differing += d;
    t.maxVisible = std::max(t.maxVisible, dv);
    t.maxCosine = std::max(t.maxCosine, dc);
    t.sumVisible += dv;
    t.sumCosine += dc;
    bool over = d > tolerance.maxTexels || dv > tolerance.maxFraction || dc > tolerance.maxFraction;
    t.framesOver += over;
    if (d > 0) {
        char buf[128];
        if (coverage)
            std::snprintf(buf, sizeof buf,
                          "%lld texels differ (by at most %.3g), fractions differ by %.3g / "
                          "%.3g",
                          static_cast<long long>(d), maxDiff, dv, dc);
        else
            std::snprintf(buf, sizeof buf, "%lld texels differ, fractions differ by %.3g / %.3g",
                          static_cast<long long>(d), dv, dc);
        std::cout << a << " vs " << b << ": " << buf << (over ? " (above tolerance)" : "") << "\n";
    }
}

// The names a directory lacks, at most 20 of them, then how many more.
void listMissing(const std::string& dir, const std::vector<std::string>& names) {
    if (names.empty()) return;
    std::cout << names.size() << " vismap file(s) missing from " << dir << ":\n";
    for (size_t k = 0; k < names.size() && k < 20; ++k) std::cout << "  " << names[k] << "\n";
    if (names.size() > 20) std::cout << "  ... and " << names.size() - 20 << " more\n";
}

int diff(const std::vector<std::string>& args) {
    DiffTolerance tolerance;
    std::vector<std::string> paths;
    for (size_t i = 0; i < args.size(); ++i) {
        auto value = [&](const char* flag) {
            if (i + 1 >= args.size()) throw Usage(std::string(flag) + " needs a value");
            return args[++i];
        };
        if (args[i] == "--max-texels")
            tolerance.maxTexels = pbrt::parseCliInteger(value("--max-texels"), "diff: --max-texels",
                                                        0, std::numeric_limits<int64_t>::max());
        else if (args[i] == "--max-fraction-diff")
            tolerance.maxFraction = pbrt::parseCliNumber(value("--max-fraction-diff"),
                                                         "diff: --max-fraction-diff", 0, 1);
        else if (args[i].rfind("--", 0) == 0)
            throw Usage("diff: unknown option '" + args[i] + "'");
        else
            paths.push_back(args[i]);
    }
    if (paths.size() != 2) throw Usage("diff needs two files or two directories");
    // Two directories of per-frame files are compared by name: every vismap of either is
    // compared with the file of the same name in the other, and one without it there is
    // missing, whichever side lacks it. Where either side is a bundle, maps are compared by
    // frame index (a directory's files by the index in their headers). Two files (a directory
    // beside a file is read as a file and named as unreadable, as any other path that is not a
    // vismap) are one pair.
    const bool bundles = pbrt::isBundle(paths[0]) || pbrt::isBundle(paths[1]);
    const bool sets = bundles || (isDirectory(paths[0]) && isDirectory(paths[1]));
    std::vector<std::pair<pbrt::VismapRef, pbrt::VismapRef>> pairs;
    std::vector<std::string> missingFromA, missingFromB;
    if (sets) {
        // Each side's maps by key: the file name, or "frame N".
        auto keyed = [&](const std::string& path) {
            std::map<std::string, pbrt::VismapRef> out;
            std::vector<pbrt::VismapRef> refs;
            if (pbrt::isBundle(path) || !isDirectory(path)) {
                refs = pbrt::vismapRefs(path);
            } else {
                for (const std::string& name : vismapFileNames(path)) {
                    pbrt::VismapRef r;
                    r.name = r.file = path + "/" + name;
                    refs.push_back(r);
                }
            }
            for (pbrt::VismapRef& r : refs) {
                std::string key = r.file.empty() ? r.name : r.file.substr(path.size() + 1);
                if (bundles) {
                    int64_t index = r.frame;
                    if (index < 0) index = pbrt::inspectVismap(r.bytes(), r.name).header.frameIndex;
                    char k[32];
                    std::snprintf(k, sizeof k, "frame %012lld", static_cast<long long>(index));
                    key = k;
                }
                out.emplace(key, std::move(r));
            }
            return out;
        };
        const auto inA = keyed(paths[0]), inB = keyed(paths[1]);
        for (const auto& [key, ref] : inA) {
            auto other = inB.find(key);
            if (other == inB.end())
                missingFromB.push_back(bundles ? ref.name : key);
            else
                pairs.emplace_back(ref, other->second);
        }
        for (const auto& [key, ref] : inB)
            if (!inA.count(key)) missingFromA.push_back(bundles ? ref.name : key);
    } else {
        pbrt::VismapRef a, b;
        a.name = a.file = paths[0];
        b.name = b.file = paths[1];
        const std::vector<pbrt::VismapRef> ra = pbrt::vismapRefs(paths[0]),
                                           rb = pbrt::vismapRefs(paths[1]);
        if (ra.size() == 1) a = ra[0];
        if (rb.size() == 1) b = rb[0];
        pairs.emplace_back(a, b);
    }
    DiffTotals t;
    int64_t unreadable = 0;
    for (const auto& [a, b] : pairs) {
        try {
            diffPair(a, b, tolerance, t);
        } catch (const std::exception& e) {  // counted, and the other pairs still compared
            std::cerr << "pbrt-vismap: error: " << e.what() << "\n";
            ++unreadable;
        }
    }
    char buf[320];
    std::snprintf(buf, sizeof buf,
                  "%lld frame(s): %lld of %lld texels differ (%.4f%%), %lld of them off any "
                  "silhouette; visible fraction differs by at most %.3g (mean %.3g), "
                  "cosine-weighted by at most %.3g (mean %.3g)",
                  static_cast<long long>(t.frames), static_cast<long long>(t.differing),
                  static_cast<long long>(t.texels), t.texels ? 100.0 * t.differing / t.texels : 0.0,
                  static_cast<long long>(t.offSilhouette), t.maxVisible,
                  t.frames ? t.sumVisible / t.frames : 0.0, t.maxCosine,
                  t.frames ? t.sumCosine / t.frames : 0.0);
    std::cout << buf;
    if (t.anyCoverage) {
        std::snprintf(buf, sizeof buf, "; a texel differs by at most %.3g", t.maxTexelDiff);
        std::cout << buf;
    }
    std::cout << "\n";
    listMissing(paths[0], missingFromA);
    listMissing(paths[1], missingFromB);
    std::vector<std::string> failures;
    if (t.framesOver > 0)
        failures.push_back(std::to_string(t.framesOver) + " frame(s) above tolerance");
    if (!missingFromA.empty())
        failures.push_back(std::to_string(missingFromA.size()) + " missing from " + paths[0]);
    if (!missingFromB.empty())
        failures.push_back(std::to_string(missingFromB.size()) + " missing from " + paths[1]);
    if (unreadable > 0)
        failures.push_back(std::to_string(unreadable) +
                           " pair(s) unreadable or of different kinds");
    if (pairs.empty() && failures.empty())
        failures.push_back("no vismap file in " + paths[0] + " or " + paths[1]);
    if (failures.empty()) {
        std::cout << "result: the same within tolerance (" << t.frames << " frame(s))\n";
        return 0;
    }
    std::cout << "result: different: ";
    for (size_t k = 0; k < failures.size(); ++k) std::cout << (k ? ", " : "") << failures[k];
    std::cout << "\n";
    return 1;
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

// The mesh whose vertices a sequence rendered: its first sourceVertexCount vertices (for a
// subdivision surface the limit positions of the control vertices, triangulated by the control
// mesh), with each vertex's fractions read from BASE.<vertex>.ext. A vertex without a file (one
// the sequence skipped: no normal) has NaN fractions.
struct VertexResults {
    std::vector<glm::vec3> positions;
    std::vector<uint32_t> indices;
    std::vector<pbrt::VisibleFractions> fractions;
    // The normal each frame was rendered about: the sequence renderer's own vertexPlacements
    // with the scene's "orientation" (hemicube cameras view along it, hemisphere cameras have it
    // as up); (0, 0, 0) for a vertex with no normal.
    std::vector<glm::dvec3> normals;
    std::string orientation;  // "auto", "file" or "flip", as the scene gives it
    // Whether the faces were reversed from the scene file's winding to agree with the normals,
    // and how many faces still disagree with them (a fold, a crease of the normals).
    bool rewound = false;
    size_t facesDisagreeing = 0;
    // The up of the scene's camera in world space, where the scene places its camera (a LookAt
    // or another transform before Camera); else zero.
    glm::dvec3 cameraUp{0.0};
};

// The orientation the scene's sequence_renderer was given ("auto" where it names none).
std::string sceneOrientation(const pbrt::SceneDescription& d, pbrt::NormalOrientation* out) {
    std::string name = "auto";
    if (d.renderer.name == "sequence_renderer")
        name = d.renderer.params.getString("orientation", "auto");
    if (!pbrt::parseNormalOrientation(name, out))
        pbrt::throwSceneError(
            d.renderer.location,
            "'string orientation' must be \"auto\", \"file\" or \"flip\", not \"" + name + "\"");
    return name;
}

// Whether the vismap's frame was rendered about `normal`: its view (hemicube cameras) or up
// (hemisphere cameras) is that unit vector, to rounding.
bool frameUsesNormal(const pbrt::VismapHeader& h, const glm::dvec3& normal) {
    return glm::dot(h.view, normal) > 1 - 1e-9 || glm::dot(h.up, normal) > 1 - 1e-9;
}

VertexResults loadVertexResults(const std::string& scenePath, int shape, const std::string& base) {
    pbrt::Diagnostics quiet([](const std::string&) {});
    pbrt::SceneDescription d = pbrt::parseSceneFile(scenePath, quiet);
    pbrt::Geometry g = pbrt::buildGeometry(d, quiet);
    const pbrt::TriangleMesh* mesh = nullptr;
    for (const pbrt::TriangleMesh& m : g.meshes)
        if (m.origin.shapeIndex == shape) mesh = &m;
    if (!mesh || mesh->sourceVertexCount == 0)
        throw std::runtime_error("shape " + std::to_string(shape) + " of '" + scenePath +
                                 "' is not a mesh with source vertices");
    VertexResults r;
    const size_t n = mesh->sourceVertexCount;
    r.positions.assign(mesh->positions.begin(), mesh->positions.begin() + n);
    bool own =
        std::all_of(mesh->indices.begin(), mesh->indices.end(), [&](uint32_t i) { return i < n; });
    if (own) {
        r.indices = mesh->indices;
    } else {  // subdivided: triangulate by the control mesh
        for (double v : d.shapes[shape].params.find("indices")->numbers)
            r.indices.push_back(static_cast<uint32_t>(v));
    }
    if (d.camera.cameraToWorld != pbrt::Mat4(1.0)) {
        const glm::dvec3 up(d.camera.cameraToWorld * glm::dvec4(0, 1, 0, 0));
        if (glm::length(up) > 0) r.cameraUp = glm::normalize(up);
    }
    pbrt::VertexFrameOptions frameOptions;
    r.orientation = sceneOrientation(d, &frameOptions.orientation);
    const std::vector<pbrt::VertexPlacement> placements =
        pbrt::vertexPlacements(g, shape, frameOptions, d.renderer.location);
    r.normals.resize(n);
    for (size_t v = 0; v < n; ++v)
        r.normals[v] = placements[v].skip ? glm::dvec3(0.0) : placements[v].view;
    // The winding that agrees with the normals: the scene file's, or reversed where its faces
    // (area-weighted) point against them, as for a mesh wound inwards whose normals the
    // renderer turned outwards (orientation "auto" or "flip").
    auto agreement = [&](size_t t) {
        const glm::dvec3 a(r.positions[r.indices[t]]), b(r.positions[r.indices[t + 1]]),
            c(r.positions[r.indices[t + 2]]);
        return glm::dot(
            glm::cross(b - a, c - a),
            r.normals[r.indices[t]] + r.normals[r.indices[t + 1]] + r.normals[r.indices[t + 2]]);
    };
    double total = 0;
    for (size_t t = 0; t + 2 < r.indices.size(); t += 3) total += agreement(t);
    r.rewound = total < 0;
    if (r.rewound)
        for (size_t t = 0; t + 2 < r.indices.size(); t += 3)
            std::swap(r.indices[t + 1], r.indices[t + 2]);
    for (size_t t = 0; t + 2 < r.indices.size(); t += 3) r.facesDisagreeing += agreement(t) < 0;

    r.fractions.resize(n);
    size_t missing = 0;
    const pbrt::VismapSequence sequence(base);
    for (size_t v = 0; v < n; ++v) {
        const std::optional<pbrt::VismapRef> ref = sequence.frame(static_cast<int64_t>(v));
        if (!ref) {
            r.fractions[v] = {std::nan(""), std::nan("")};
            ++missing;
            continue;
        }
        const std::string& path = ref->name;
        const Vismap map = ref->read();
        holdWeights(map.header);
        // Fractions measured about other normals (another scene, shape or orientation than
        // this run's) would be shown on the wrong side of the surface.
        if (!frameUsesNormal(map.header, r.normals[v]))
            throw std::runtime_error(
                "'" + path + "' was rendered with view " + vec(map.header.view) + " and up " +
                vec(map.header.up) + ", but vertex " + std::to_string(v) + " of shape " +
                std::to_string(shape) + " of '" + scenePath + "' has the normal " +
                vec(r.normals[v]) + " (orientation \"" + r.orientation +
                "\"): the files are not this scene's sequence");
        r.fractions[v] = pbrt::recordedOrSummedFractions(map);
    }
    if (missing == n)
        throw std::runtime_error(sequence.bundled()
                                     ? "bundle " + base + " holds no frame of these vertices"
                                     : "no vismap files " + base + " (base.<vertex>.ext)");
    if (missing > 0)
        std::cerr << "pbrt-vismap: warning: " << missing << " of " << n
                  << " vertices have no vismap (skipped by the sequence); shown grey\n";
    return r;
}

glm::vec3 fractionColour(double f) {
    return std::isfinite(f) ? ramp(f) : glm::vec3(0.6f);
}

int ply(const std::string& scenePath, int shape, const std::string& base, const std::string& out) {
    VertexResults r = loadVertexResults(scenePath, shape, base);
    const size_t n = r.positions.size();
    const size_t faces = r.indices.size() / 3;
    std::ostringstream s;
    s << "ply\nformat binary_little_endian 1.0\ncomment pbrt-vismap: per-vertex visible "
         "fractions of "
      << base
      << "\ncomment normals: nx ny nz is the normal each vertex's frame was rendered "
         "about (orientation \""
      << r.orientation << "\"; 0 0 0 where a vertex has no normal and no frame)\n"
      << "comment winding: "
      << (r.rewound ? "reversed from the scene file's, to agree with the normals"
                    : "the scene file's, which agrees with the normals")
      << "; " << r.facesDisagreeing << " of " << faces << " faces point against them\n"
      << "element vertex " << n
      << "\nproperty float x\nproperty float y\nproperty float z\n"
         "property float nx\nproperty float ny\nproperty float nz\n"
         "property uchar red\nproperty uchar green\nproperty uchar blue\n"
         "property float visible_fraction\nproperty float cosine_weighted_visible_fraction\n"
         "element face "
      << faces << "\nproperty list uchar int vertex_indices\nend_header\n";
    auto put = [&](const void* p, size_t size) {  // the host is little-endian (x86-64, arm64)
        s.write(static_cast<const char*>(p), static_cast<std::streamsize>(size));
    };
    for (size_t v = 0; v < n; ++v) {
        put(&r.positions[v], 12);
        const glm::vec3 normal(r.normals[v]);
        put(&normal, 12);
        glm::vec3 c = fractionColour(r.fractions[v].cosineWeighted);
        uint8_t rgb[3] = {static_cast<uint8_t>(std::lround(c.x * 255)),
                          static_cast<uint8_t>(std::lround(c.y * 255)),
                          static_cast<uint8_t>(std::lround(c.z * 255))};
        put(rgb, 3);
        float f[2] = {static_cast<float>(r.fractions[v].visible),
                      static_cast<float>(r.fractions[v].cosineWeighted)};
        put(f, 8);
    }
    for (size_t t = 0; t + 2 < r.indices.size(); t += 3) {
        uint8_t three = 3;
        put(&three, 1);
        int32_t idx[3] = {static_cast<int32_t>(r.indices[t]),
                          static_cast<int32_t>(r.indices[t + 1]),
                          static_cast<int32_t>(r.indices[t + 2])};
        put(idx, 12);
    }
    pbrt::writeFileAtomically(out, s.str());
    std::cout << "wrote " << out << " (" << n << " vertices, normals of orientation \""
              << r.orientation << "\"" << (r.rewound ? ", faces rewound to agree with them" : "")
              << ")\n";
    return 0;
}

// A picture of the mesh coloured by cosine-weighted visible fraction (interpolated across
// triangles), lit by a headlight so the shape reads; ray cast through the embree plugin.
// How render colours the mesh: the blue-to-yellow ramp of the cosine-weighted fraction under a
// headlight; the fraction itself as a grey level, unlit (ambient occlusion as a baker stores it);
// or a plain grey under the headlight (the mesh without its visibility).
enum class RenderShading { Ramp, Grey, Plain };

// The up of the picture where --up is not given, and why. The scene camera's up where the scene
// places its camera; else, for an open surface whose faces mostly face one way (a terrain), the
// axis they face; else the axis of the middle of the mesh's three extents: models mostly lie
// along their longest side and stand on the shortest-but-one (the killeroo's z, the bunny's y).
// A guess for closed meshes, so it is printed with the option that overrides it.
struct ChosenUp {
    glm::dvec3 up;
    std::string why;
};

ChosenUp chooseUp(const VertexResults& r) {
    if (glm::length(r.cameraUp) > 0) return {r.cameraUp, "the scene camera's up"};
    glm::dvec3 facing(0.0);
    double area = 0;
    for (size_t t = 0; t + 2 < r.indices.size(); t += 3) {
        const glm::dvec3 a(r.positions[r.indices[t]]), b(r.positions[r.indices[t + 1]]),
            c(r.positions[r.indices[t + 2]]);
        const glm::dvec3 n = glm::cross(b - a, c - a);
        facing += r.rewound ? -n : n;
        area += glm::length(n);
    }
    auto axisOf = [](const glm::dvec3& v) {
        int k = 0;
        for (int i = 1; i < 3; ++i)
            if (std::abs(v[i]) > std::abs(v[k])) k = i;
        glm::dvec3 axis(0.0);
        axis[k] = v[k] < 0 ? -1 : 1;
        return axis;
    };
    if (area > 0 && glm::length(facing) > 0.5 * area)
        return {axisOf(facing), "the way most of the surface faces"};
    pbrt::Bounds3 b;
    for (const glm::vec3& p : r.positions) b.extend(glm::dvec3(p));
    const glm::dvec3 extent = b.upper - b.lower;
    int order[3] = {0, 1, 2};
    std::sort(order, order + 3, [&](int i, int j) { return extent[i] < extent[j]; });
    glm::dvec3 up(0.0);
    up[order[1]] = 1;
    return {up, "the middle of the mesh's extents"};
}

std::string axisName(const glm::dvec3& v) {
    for (int i = 0; i < 3; ++i)
        if (std::abs(v[i]) == 1 && glm::length(v) == 1)
            return std::string(v[i] > 0 ? "+" : "-") + "xyz"[i];
    char b[96];
    std::snprintf(b, sizeof b, "%.3g %.3g %.3g", v.x, v.y, v.z);
    return b;
}

int render(const std::string& scenePath, int shape, const std::string& base, const std::string& out,
           int width, int height, const std::optional<glm::dvec3>& givenUp, RenderShading shading) {
    VertexResults r = loadVertexResults(scenePath, shape, base);
    const ChosenUp chosen = givenUp ? ChosenUp{*givenUp, "--up"} : chooseUp(r);
    const glm::dvec3 up = chosen.up;
    pbrt::Geometry geometry;
    pbrt::TriangleMesh mesh;
    mesh.positions = r.positions;
    mesh.indices = r.indices;
    mesh.sourceVertexCount = r.positions.size();
    geometry.meshes.push_back(mesh);

    pbrt::PluginRegistry registry;
    const pbrt::LoadedModule& module = registry.load(pbrt::PluginCategory::Accelerator, "embree");
    pbrt::Diagnostics quiet([](const std::string&) {});
    pbrt::SceneDescription none;
    pbrt::ParamSet noParams;
    pbrt::PluginParams params(noParams, *module.info, {});
    pbrt::CreateContext context{quiet, none, {}, pbrt::Mat4(1.0)};
    std::unique_ptr<pbrt::Plugin> plugin = module.manifest->create(params, context);
    auto* accelerator = dynamic_cast<pbrt::Accelerator*>(plugin.get());
    accelerator->build(geometry);

    // The colour bar's band below the mesh (where the picture shows fractions and is tall
    // enough for it), then the mesh in the rest, framed so that its bounding sphere fits.
    const bool bar = shading != RenderShading::Plain && height >= 64 && width >= 64;
    const int labelScale = std::max(1, height / 240);
    const int band = bar ? 6 * labelScale + 2 + pbrt::labelHeight(labelScale) + 8 : 0;
    const int viewHeight = height - band;
    pbrt::Bounds3 b = geometry.bounds();
    glm::dvec3 centre = 0.5 * (b.lower + b.upper);
    double radius = 0.5 * glm::length(b.upper - b.lower);
    glm::dvec3 u = glm::normalize(up);
    glm::dvec3 side, front;
    pbrt::orthonormalBasis(u, &side, &front);
    const double tanHalf = std::tan(0.5 * 28.0 * M_PI / 180.0);  // of the shorter side
    const double aspect = static_cast<double>(width) / viewHeight;
    const double tanX = tanHalf * (aspect > 1 ? aspect : 1),
                 tanY = tanHalf / (aspect > 1 ? 1 : aspect);
    // The nearest distance at which every corner of the bounding box is in view (camera z =
    // distance + offset along the view, |x| <= tanX z, |y| <= tanY z), plus a margin.
    const glm::dvec3 toEye = glm::normalize(0.55 * u + 0.8 * side + 0.9 * front);
    const glm::dvec3 forward = -toEye;
    const glm::dvec3 upInView = glm::normalize(u - glm::dot(u, forward) * forward);
    const glm::dvec3 right = glm::cross(forward, upInView);
    double distance = 0;
    for (int k = 0; k < 8; ++k) {
        const glm::dvec3 corner((k & 1) ? b.upper.x : b.lower.x, (k & 2) ? b.upper.y : b.lower.y,
                                (k & 4) ? b.upper.z : b.lower.z);
        const glm::dvec3 o = corner - centre;
        distance = std::max({distance, std::abs(glm::dot(o, right)) / tanX - glm::dot(o, forward),
                             std::abs(glm::dot(o, upInView)) / tanY - glm::dot(o, forward)});
    }
    distance = 1.08 * std::max(distance, radius);  // never inside the box
    glm::dvec3 eye = centre + distance * toEye;
    pbrt::Mat4 worldToCamera;
    pbrt::lookAtMatrix(eye, centre, u, &worldToCamera);
    pbrt::Mat4 cameraToWorld = glm::inverse(worldToCamera);

    pbrt::RGBImage image;
    image.width = width;
    image.height = height;
    const glm::vec3 background(shading == RenderShading::Grey ? 0.05f : 0.96f);
    image.pixels.assign(static_cast<size_t>(width) * height, background);
    for (int y = 0; y < viewHeight; ++y)
        for (int x = 0; x < width; ++x) {
            glm::vec3 sum(0.0f);
            for (int sy = 0; sy < 2; ++sy)
                for (int sx = 0; sx < 2; ++sx) {
                    double px = (x + 0.25 + 0.5 * sx) / width * 2 - 1;
                    double py = 1 - (y + 0.25 + 0.5 * sy) / viewHeight * 2;
                    glm::dvec3 d(px * tanX, py * tanY, 1.0);
                    pbrt::Ray ray = pbrt::cameraToWorldRay(cameraToWorld, glm::dvec3(0.0), d);
                    pbrt::Hit hit;
                    if (!accelerator->intersect(ray, &hit)) {
                        // A dark ground for the grey levels of --grey, which run up to white.
                        sum += background;
                        continue;
                    }
                    uint32_t i0 = r.indices[3 * hit.triangle], i1 = r.indices[3 * hit.triangle + 1],
                             i2 = r.indices[3 * hit.triangle + 2];
                    glm::dvec3 a(r.positions[i0]), bb(r.positions[i1]), c(r.positions[i2]);
                    glm::dvec3 p =
                        glm::dvec3(ray.origin) + double(hit.t) * glm::dvec3(ray.direction);
                    glm::dvec3 n = glm::cross(bb - a, c - a);
                    double area = glm::dot(n, n);
                    double w1 = area > 0 ? glm::dot(glm::cross(p - a, c - a), n) / area : 0;
                    double w2 = area > 0 ? glm::dot(glm::cross(bb - a, p - a), n) / area : 0;
                    double w0 = 1 - w1 - w2;
                    auto value = [&](uint32_t v) { return r.fractions[v].cosineWeighted; };
                    double f = w0 * value(i0) + w1 * value(i1) + w2 * value(i2);
                    double light = std::abs(glm::dot(glm::normalize(n), glm::dvec3(ray.direction)));
                    if (shading == RenderShading::Grey) {
                        // The PNG stores the fraction itself as the grey level (the image is
                        // linear and written sRGB-encoded: decode first), as a vertex colour
                        // is shown.
                        const double g = std::clamp(f, 0.0, 1.0);
                        const double linear =
                            g <= 0.04045 ? g / 12.92 : std::pow((g + 0.055) / 1.055, 2.4);
                        sum += std::isfinite(f) ? glm::vec3(static_cast<float>(linear))
                                                : glm::vec3(0.6f, 0.3f, 0.3f);
                    } else if (shading == RenderShading::Plain)
                        sum += glm::vec3(0.8f) * static_cast<float>(0.35 + 0.65 * light);
                    else
                        sum += fractionColour(f) * static_cast<float>(0.35 + 0.65 * light);
                }
            image.at(x, y) = sum * 0.25f;
        }
    if (bar) {
        const int barWidth = std::max(32, width / 3);
        pbrt::drawColourBar(image, (width - barWidth) / 2, viewHeight + 4, barWidth, 6 * labelScale,
                            labelScale, [shading](double f) {
                                if (shading == RenderShading::Grey) {
                                    const double linear = f <= 0.04045
                                                              ? f / 12.92
                                                              : std::pow((f + 0.055) / 1.055, 2.4);
                                    return glm::vec3(static_cast<float>(linear));
                                }
                                return ramp(f);
                            });
    }
    pbrt::writePNG(out, image);
    std::cout << "wrote " << out << " (up " << axisName(up) << ": " << chosen.why
              << (givenUp ? "" : "; --up X Y Z chooses another") << ")\n";
    return 0;
}

// Ranges "3, 7-9, 12" of sorted frames, and the [A, B) pairs behind them.
std::vector<std::pair<int64_t, int64_t>> frameRanges(const std::vector<int64_t>& frames) {
    std::vector<std::pair<int64_t, int64_t>> out;
    for (int64_t f : frames) {
        if (!out.empty() && out.back().second == f)
            out.back().second = f + 1;
        else
            out.emplace_back(f, f + 1);
    }
    return out;
}

std::string shellQuoted(const std::string& a) {
    if (!a.empty() && a.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ"
                                          "0123456789_-./:=,+@%") == std::string::npos)
        return a;
    std::string q = "'";
    for (char c : a) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return q + "'";
}

// The command that reruns shard `index` of a run: the recorded command line with --shard and
// --manifest set for that shard and --resume added, in the recorded working directory.
std::string rerunCommand(const pbrt::ShardManifest& recorded, int64_t index, int64_t count) {
    std::vector<std::string> args = recorded.commandLine;
    if (args.empty()) return "";
    const std::string from = "-" + std::to_string(recorded.shard.index) + "-of-";
    const std::string to = "-" + std::to_string(index) + "-of-";
    bool resume = false;
    for (size_t i = 1; i < args.size(); ++i) {
        if (args[i] == "--resume") resume = true;
        if (args[i] == "--shard" && i + 1 < args.size())
            args[i + 1] = std::to_string(index) + "/" + std::to_string(count);
        if (args[i] == "--manifest" && i + 1 < args.size()) {
            const size_t at = args[i + 1].rfind(from);
            if (at != std::string::npos) args[i + 1].replace(at, from.size(), to);
        }
    }
    if (!resume) args.insert(args.begin() + 1, "--resume");
    std::string line = "cd " + shellQuoted(recorded.workingDirectory) + " &&";
    for (const std::string& a : args) line += " " + shellQuoted(a);
    return line;
}

int verify(const std::vector<std::string>& paths) {
    namespace fs = std::filesystem;
    std::vector<std::string> manifests;
    for (const std::string& p : paths) {
        std::error_code ec;
        if (fs::is_directory(p, ec)) {
            std::vector<std::string> found;
            for (const auto& entry : fs::directory_iterator(p, ec))
                if (entry.path().extension() == ".manifest") found.push_back(entry.path().string());
            std::sort(found.begin(), found.end());
            if (found.empty())
                throw std::runtime_error("no *.manifest file in directory '" + p + "'");
            manifests.insert(manifests.end(), found.begin(), found.end());
        } else {
            manifests.push_back(p);
        }
    }
    std::vector<pbrt::ShardManifest> shards;
    std::vector<std::string> shardFiles;
    for (const std::string& m : manifests) {
        shards.push_back(pbrt::readShardManifest(m));
        shardFiles.push_back(m);
    }
    const pbrt::ShardManifest& first = shards.front();
    const int64_t count = first.shard.count;
    std::vector<int> seen(static_cast<size_t>(count), -1);
    std::vector<std::string> problems;
    for (size_t k = 0; k < shards.size(); ++k) {
        const pbrt::ShardManifest& m = shards[k];
        if (m.shard.count != count || m.runBegin != first.runBegin || m.runEnd != first.runEnd ||
            m.scenes != first.scenes)
            throw std::runtime_error("'" + shardFiles[k] + "' is a shard of another run than '" +
                                     shardFiles[0] + "' (scene, frames or shard count differ)");
        int& slot = seen[static_cast<size_t>(m.shard.index)];
        if (slot >= 0)
            throw std::runtime_error("shard " + std::to_string(m.shard.index) +
                                     " appears twice: '" + shardFiles[static_cast<size_t>(slot)] +
                                     "' and '" + shardFiles[k] + "'");
        slot = static_cast<int>(k);
    }
    std::vector<int64_t> rerun;
    std::vector<int64_t> shardsToRerun;
    int64_t good = 0, skipped = 0;
    // A bundle's chunk holds many frames: it is described and decoded once.
    std::map<std::string, std::optional<pbrt::ManifestFile>> described;
    std::map<std::string, std::pair<std::string, std::vector<int64_t>>> chunks;  // error, frames
    for (int64_t i = 0; i < count; ++i) {
        const size_t rerunBefore = rerun.size();
        struct MarkShard {
            std::vector<int64_t>& rerun;
            size_t before;
            std::vector<int64_t>& shards;
            int64_t index;
            ~MarkShard() {
                if (rerun.size() > before) shards.push_back(index);
            }
        } mark{rerun, rerunBefore, shardsToRerun, i};
        int64_t b, e;
        pbrt::shardRange(first.runBegin, first.runEnd, pbrt::ShardSpec{i, count}, &b, &e);
        const int slot = seen[static_cast<size_t>(i)];
        if (slot < 0) {
            problems.push_back("shard " + std::to_string(i) + " of " + std::to_string(count) +
                               " has no manifest (frames " + std::to_string(b) + " to " +
                               std::to_string(e - 1) + ")");
            for (int64_t f = b; f < e; ++f) rerun.push_back(f);
            continue;
        }
        const pbrt::ShardManifest& m = shards[static_cast<size_t>(slot)];
        const fs::path dir = fs::path(shardFiles[static_cast<size_t>(slot)]).parent_path();
        if (m.shardBegin != b || m.shardEnd != e) {
            problems.push_back("'" + shardFiles[static_cast<size_t>(slot)] + "' holds frames " +
                               std::to_string(m.shardBegin) + " to " + std::to_string(m.shardEnd) +
                               ", not the shard's " + std::to_string(b) + " to " +
                               std::to_string(e));
            for (int64_t f = b; f < e; ++f) rerun.push_back(f);
            continue;
        }
        std::vector<const pbrt::ManifestFrame*> byFrame(
            static_cast<size_t>(std::max<int64_t>(e - b, 0)), nullptr);
        for (const pbrt::ManifestFrame& f : m.frames)
            if (f.frame >= b && f.frame < e) byFrame[static_cast<size_t>(f.frame - b)] = &f;
        for (int64_t f = b; f < e; ++f) {
            const pbrt::ManifestFrame* mf = byFrame[static_cast<size_t>(f - b)];
            std::string why;
            if (!mf) {
                why = "not in its shard's manifest";
            } else if (mf->status == "skipped") {
                ++skipped;
                continue;
            } else if (mf->status != "rendered" && mf->status != "resumed") {
                why = mf->status;
            } else if (mf->files.empty()) {
                why = "no file recorded";
            } else {
                for (const pbrt::ManifestFile& file : mf->files) {
                    const fs::path path =
                        fs::path(file.path).is_absolute() ? fs::path(file.path) : dir / file.path;
                    auto seenFile = described.find(path.string());
                    if (seenFile == described.end())
                        seenFile =
                            described.emplace(path.string(), pbrt::describeFile(path.string()))
                                .first;
                    const std::optional<pbrt::ManifestFile>& now = seenFile->second;
                    if (!now) {
                        why = "'" + path.string() + "' is missing";
                    } else if (now->bytes != file.bytes || now->hash != file.hash) {
                        why = "'" + path.string() + "' differs from the manifest (size or hash)";
                    } else if (path.extension() == ".chunk") {
                        auto c = chunks.find(path.string());
                        if (c == chunks.end()) {
                            std::pair<std::string, std::vector<int64_t>> read;
                            try {
                                for (const auto& entry :
                                     pbrt::readBundleChunk(path.string()).entries)
                                    read.second.push_back(entry.index);
                            } catch (const std::exception& ex) {
                                read.first = ex.what();
                            }
                            c = chunks.emplace(path.string(), std::move(read)).first;
                        }
                        if (!c->second.first.empty())
                            why = c->second.first;
                        else if (!std::binary_search(c->second.second.begin(),
                                                     c->second.second.end(), f))
                            why =
                                "'" + path.string() + "' does not hold frame " + std::to_string(f);
                    } else if (path.extension() == ".vismap") {
                        try {
                            const pbrt::Vismap map = pbrt::readVismapFile(path.string());
                            if (map.header.frameIndex != f)
                                why = "'" + path.string() + "' holds frame " +
                                      std::to_string(map.header.frameIndex);
                        } catch (const std::exception& ex) {
                            why = ex.what();
                        }
                    }
                    if (!why.empty()) break;
                }
            }
            if (why.empty()) {
                ++good;
            } else {
                if (problems.size() < 20)
                    problems.push_back("frame " + std::to_string(f) + ": " + why);
                rerun.push_back(f);
            }
        }
    }
    std::sort(rerun.begin(), rerun.end());
    rerun.erase(std::unique(rerun.begin(), rerun.end()), rerun.end());
    const int64_t total = first.runEnd - first.runBegin;
    std::cout << "verify: " << shards.size() << " of " << count << " shard manifests, " << total
              << " frames: " << good << " complete, " << skipped << " skipped (no normal), "
              << rerun.size() << " to rerun\n";
    for (const std::string& p : problems) std::cout << "  " << p << "\n";
    if (rerun.empty()) return 0;
    std::string list;
    for (const auto& r : frameRanges(rerun))
        list += (list.empty() ? "" : ", ") + std::to_string(r.first) +
                (r.second - r.first > 1 ? "-" + std::to_string(r.second - 1) : "");
    std::cout << "frames to rerun: " << list << "\n";
    std::cout << "to rerun them (each shard's own command, as its manifest recorded it):\n";
    for (int64_t i : shardsToRerun) {
        const int slot = seen[static_cast<size_t>(i)];
        const std::string command =
            rerunCommand(slot >= 0 ? shards[static_cast<size_t>(slot)] : first, i, count);
        if (!command.empty()) std::cout << "  " << command << "\n";
    }
    return 1;
}

// The frames [begin, end) of a --frames A:B option.
std::pair<int64_t, int64_t> parseFramesOption(const std::string& text, const char* command) {
    const size_t colon = text.find(':');
    if (colon == std::string::npos || colon == 0 || colon + 1 == text.size())
        throw Usage(std::string(command) + ": --frames needs A:B (the run's frames [A, B))");
    const int64_t a = pbrt::parseCliInteger(text.substr(0, colon), "--frames A", 0,
                                            std::numeric_limits<int64_t>::max() - 1);
    const int64_t b = pbrt::parseCliInteger(text.substr(colon + 1), "--frames B", a + 1,
                                            std::numeric_limits<int64_t>::max());
    return {a, b};
}

// pack, merge: the maps of the sources (vismap files, directories of them, bundles) by frame
// index, written as the bundle OUT in the chunks a single run over [begin, end) writes (by
// default the sources' range: their chunks' for bundles, else their frames'). A frame given
// twice must be the same bytes. One chunk is held at a time.
int writeBundleFrom(const std::vector<std::string>& args, const char* command) {
    namespace fs = std::filesystem;
    std::optional<std::pair<int64_t, int64_t>> range;
    std::vector<std::string> paths;
    for (size_t i = 0; i < args.size(); ++i) {
        if (args[i] == "--frames") {
            if (i + 1 >= args.size()) throw Usage(std::string(command) + ": --frames needs A:B");
            range = parseFramesOption(args[++i], command);
        } else if (args[i].rfind("--", 0) == 0) {
            throw Usage(std::string(command) + ": unknown option '" + args[i] + "'");
        } else {
            paths.push_back(args[i]);
        }
    }
    if (paths.size() < 2) throw Usage(std::string(command) + " needs SOURCE... OUT.vismaps");
    const std::string out = paths.back();
    paths.pop_back();
    if (!pbrt::isBundlePath(out))
        throw Usage(std::string(command) + ": the bundle's name must end in .vismaps, not '" + out +
                    "'");
    std::error_code error;
    if (fs::exists(out, error) && !(fs::is_directory(out, error) && fs::is_empty(out, error)))
        throw std::runtime_error("'" + out + "' exists: " + command +
                                 " writes a new bundle (remove it, or name another)");
    std::map<int64_t, pbrt::VismapRef> frames;
    int64_t low = std::numeric_limits<int64_t>::max(), high = std::numeric_limits<int64_t>::min();
    for (const std::string& p : paths) {
        std::vector<pbrt::VismapRef> refs;
        if (pbrt::isBundle(p)) {
            refs = pbrt::vismapRefs(p);
            if (!refs.empty())
                for (const pbrt::BundleChunk& c : refs.front().bundle->chunks()) {
                    low = std::min(low, c.begin);
                    high = std::max(high, c.end);
                }
        } else if (isDirectory(p)) {
            for (const std::string& name : vismapFileNames(p)) {
                pbrt::VismapRef r;
                r.name = r.file = p + "/" + name;
                refs.push_back(r);
            }
        } else {
            refs = pbrt::vismapRefs(p);
        }
        for (pbrt::VismapRef& r : refs) {
            const int64_t index =
                r.frame >= 0 ? r.frame : pbrt::inspectVismap(r.bytes(), r.name).header.frameIndex;
            if (!r.bundle) {
                low = std::min(low, index);
                high = std::max(high, index + 1);
            }
            auto it = frames.find(index);
            if (it == frames.end())
                frames.emplace(index, std::move(r));
            else if (it->second.bytes() != r.bytes())
                throw std::runtime_error("frame " + std::to_string(index) + " differs between " +
                                         it->second.name + " and " + r.name);
        }
    }
    if (frames.empty())
        throw std::runtime_error(std::string(command) + ": no vismap in the sources");
    const auto [begin, end] = range ? *range : std::make_pair(low, high);
    if (frames.begin()->first < begin || frames.rbegin()->first >= end)
        throw std::runtime_error("frames " + std::to_string(frames.begin()->first) + " to " +
                                 std::to_string(frames.rbegin()->first) +
                                 " reach outside --frames " + std::to_string(begin) + ":" +
                                 std::to_string(end));
    int64_t chunks = 0;
    for (const auto& [b, e] : pbrt::bundleChunkRanges(begin, end)) {
        std::vector<pbrt::BundleFrame> chunk;
        for (auto it = frames.lower_bound(b); it != frames.end() && it->first < e; ++it)
            chunk.push_back({it->first, it->second.bytes()});
        if (chunk.empty()) continue;
        pbrt::writeBundleChunk(out, b, e, chunk);
        ++chunks;
    }
    std::cout << command << ": " << frames.size() << " frame(s) in " << chunks << " chunk(s) of "
              << out << " (frames " << begin << " to " << end - 1 << ")\n";
    return 0;
}

// unpack: a bundle's frames as the per-frame files base.<frame>.ext, the bytes a run writes.
int unpack(const std::string& bundle, const std::string& base) {
    if (!pbrt::isBundle(bundle)) throw std::runtime_error("'" + bundle + "' is not a bundle");
    if (pbrt::isBundlePath(base))
        throw Usage(
            "unpack: OUTBASE names per-frame files (base.ext -> base.<frame>.ext), not a "
            "bundle");
    int64_t n = 0;
    for (const pbrt::VismapRef& r : pbrt::vismapRefs(bundle)) {
        const std::string path = pbrt::insertFileSuffix(base, "." + std::to_string(r.frame));
        pbrt::writeFileAtomically(path, r.bytes());
        ++n;
    }
    std::cout << "unpack: " << n << " frame(s) of " << bundle << " as " << base
              << " (base.<frame>.ext)\n";
    return 0;
}

int run(const std::vector<std::string>& a) {
    if (a.empty()) throw Usage("no command");
    const std::string& cmd = a[0];
    std::vector<std::string> rest(a.begin() + 1, a.end());
    if (pbrt::printedCommandHelp(kUsage, "pbrt-vismap", cmd, rest)) return 0;
    if (cmd == "--help" || cmd == "-h" || cmd == "help") {
        std::cout << kUsage;
        return 0;
    }
    if (cmd == "info") {
        if (rest.empty()) throw Usage("info needs a file");
        return info(rest);
    }
    if (cmd == "decode") {
        int scale = 1;
        bool labels = true;
        std::vector<std::string> positional;
        for (size_t i = 0; i < rest.size(); ++i) {
            if (rest[i] == "--scale") {
                if (i + 1 >= rest.size()) throw Usage("decode: --scale needs a value");
                scale =
                    static_cast<int>(pbrt::parseCliInteger(rest[++i], "decode: --scale", 1, 64));
            } else if (rest[i] == "--no-labels") {
                labels = false;
            } else if (rest[i].rfind("--", 0) == 0) {
                throw Usage("decode: unknown option '" + rest[i] + "'");
            } else {
                positional.push_back(rest[i]);
            }
        }
        if (positional.size() != 2)
            throw Usage("decode needs [--scale N] [--no-labels] FILE OUTPREFIX");
        return decode(positional[0], positional[1], scale, labels);
    }
    if (cmd == "stats") {
        bool json = !rest.empty() && rest[0] == "--json";
        if (json) rest.erase(rest.begin());
        if (rest.empty()) throw Usage("stats needs a file");
        return stats(rest, json);
    }
    if (cmd == "diff") return diff(rest);
    if (cmd == "verify") {
        if (rest.empty()) throw Usage("verify needs manifests or a directory of them");
        return verify(rest);
    }
    if (cmd == "render") {
        int width = 640, height = 480;
        std::optional<glm::dvec3> up;
        RenderShading shading = RenderShading::Ramp;
        std::vector<std::string> positional;
        for (size_t i = 0; i < rest.size(); ++i) {
            if (rest[i] == "--grey" || rest[i] == "--plain") {
                shading = rest[i] == "--grey" ? RenderShading::Grey : RenderShading::Plain;
            } else if (rest[i] == "--size") {
                if (i + 1 >= rest.size()) throw Usage("render: --size needs WxH");
                const std::string& size = rest[++i];
                const size_t x = size.find('x');
                if (x == std::string::npos)
                    throw Usage("render: --size needs WxH, for example 640x480, not '" + size +
                                "'");
                width = static_cast<int>(
                    pbrt::parseCliInteger(size.substr(0, x), "render: --size width", 1, 8192));
                height = static_cast<int>(
                    pbrt::parseCliInteger(size.substr(x + 1), "render: --size height", 1, 8192));
            } else if (rest[i] == "--up") {
                if (i + 3 >= rest.size()) throw Usage("render: --up needs X Y Z");
                up = glm::dvec3(pbrt::parseCliNumber(rest[i + 1], "render: --up X"),
                                pbrt::parseCliNumber(rest[i + 2], "render: --up Y"),
                                pbrt::parseCliNumber(rest[i + 3], "render: --up Z"));
                i += 3;
                if (!(glm::length(*up) > 0) || !std::isfinite(glm::length(*up)))
                    throw Usage("render: --up needs a non-zero vector");
            } else if (rest[i].rfind("--", 0) == 0) {
                throw Usage("render: unknown option '" + rest[i] + "'");
            } else {
                positional.push_back(rest[i]);
            }
        }
        if (positional.size() != 4) throw Usage("render needs SCENE SHAPE BASE OUT.png");
        const int shape = static_cast<int>(pbrt::parseCliInteger(positional[1], "render: SHAPE", 0,
                                                                 std::numeric_limits<int>::max()));
        return render(positional[0], shape, positional[2], positional[3], width, height, up,
                      shading);
    }
    if (cmd == "pack" || cmd == "merge") return writeBundleFrom(rest, cmd.c_str());
    if (cmd == "unpack") {
        if (rest.size() != 2) throw Usage("unpack needs BUNDLE OUTBASE");
        return unpack(rest[0], rest[1]);
    }
    if (cmd == "ply") {
        if (rest.size() != 4) throw Usage("ply needs SCENE SHAPE BASE OUT.ply");
        const int shape = static_cast<int>(
            pbrt::parseCliInteger(rest[1], "ply: SHAPE", 0, std::numeric_limits<int>::max()));
        return ply(rest[0], shape, rest[2], rest[3]);
    }
    throw Usage("unknown command '" + cmd + "'");
}

}  // namespace

int main(int argc, char** argv) {
    pbrt::setDiagnosticProgramName("pbrt-vismap");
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
