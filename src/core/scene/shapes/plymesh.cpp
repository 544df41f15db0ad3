// plymesh: a PLY file read through assimp.
//
//   plymesh  string filename   required; relative to the directory of the scene file that
//                              named it (ShapeDesc::baseDirectory) unless absolute
//            displacement, edgelength, alpha, shadowalpha: ignored (marked used)
//
// Vertex order: assimp 5.2's PLY importer, with aiProcess_Triangulate as the only
// post-processing step, returns one mesh whose vertices are the file's vertex element in file
// order, count included (unreferenced vertices too); triangulation only splits faces (a quad
// a b c d becomes a b c, a c d). tests/core/shapes_test.cpp checks this on ascii and binary
// files. The builder also reads the PLY header itself and compares its vertex count with
// assimp's: should they ever differ (another assimp version, a file assimp splits into several
// meshes), the mesh is still built, with sourceVertexCount 0 and a warning that its vertices do
// not correspond to the file's.
//
// Faces that are not polygons (points, lines) are skipped with a warning. Face indices are
// checked against the vertex count (assimp does not check them without ValidateDataStructure).
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <string_view>
#include <vector>

#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <assimp/Importer.hpp>

#include "core/runtime/suggest.h"
#include "core/scene/shapes/shape_builders.h"

namespace pbrt::shapes {

namespace {

struct PlyHeader {
    bool isPly = false;
    std::optional<size_t> vertexCount;
    std::string problem;  // what is wrong with the file's layout; "" when it is sound
};

// A PLY type's bytes (0: unknown) and whether it is a floating-point type.
int plyTypeBytes(const std::string& type, bool* isFloat = nullptr) {
    if (isFloat)
        *isFloat = type == "float" || type == "float32" || type == "double" || type == "float64";
    if (type == "char" || type == "uchar" || type == "int8" || type == "uint8") return 1;
    if (type == "short" || type == "ushort" || type == "int16" || type == "uint16") return 2;
    if (type == "int" || type == "uint" || type == "int32" || type == "uint32" || type == "float" ||
        type == "float32")
        return 4;
    if (type == "double" || type == "float64") return 8;
    return 0;
}

struct PlyProperty {
    bool list = false;
    std::string countType;  // a list's count
    int bytes = 0;          // a scalar's, or a list item's
};

struct PlyElement {
    std::string name;
    uint64_t count = 0;
    std::vector<PlyProperty> properties;
};

// A binary list count as a number of items; -1 when it is negative or not a whole number.
double binaryCount(const unsigned char* p, const std::string& type, bool bigEndian) {
    bool isFloat = false;
    const int n = plyTypeBytes(type, &isFloat);
    uint64_t bits = 0;
    for (int i = 0; i < n; ++i) bits |= uint64_t(p[bigEndian ? n - 1 - i : i]) << (8 * i);
    const bool isSigned = type == "char" || type == "int8" || type == "short" || type == "int16" ||
                          type == "int" || type == "int32";
    double v;
    if (isFloat && n == 4) {
        float f;
        uint32_t b = static_cast<uint32_t>(bits);
        std::memcpy(&f, &b, 4);
        v = f;
    } else if (isFloat) {
        std::memcpy(&v, &bits, 8);
    } else if (isSigned && (bits >> (8 * n - 1)) & 1) {
        v = -1;
    } else {
        v = double(bits);
    }
    return v >= 0 && std::floor(v) == v ? v : -1;
}

// Reads the header (ascii in binary files too) and walks the data it declares: assimp 5.2
// trusts both (a header without end_header makes it loop forever, a negative list count makes
// it abort, an element count or list length the file cannot hold makes it allocate gigabytes
// or read past its buffer), so the file is checked before assimp sees it. Data after the last
// element is allowed.
PlyHeader readPlyHeader(const std::string& path) {
    PlyHeader header;
    std::string data;
    {
        std::ifstream in(path, std::ios::binary);
        if (!in) return header;  // assimp says why
        std::ostringstream all;
        all << in.rdbuf();
        data = all.str();
    }
    std::vector<PlyElement> elements;
    std::string format;
    size_t pos = 0;
    bool ended = false;
    bool unknown = false;  // a format or type this check does not know: assimp says why
    for (int lineNumber = 0; pos < data.size(); ++lineNumber) {
        size_t eol = data.find('\n', pos);
        if (eol == std::string::npos) eol = data.size();
        std::string line = data.substr(pos, std::min<size_t>(eol - pos, 4096));
        pos = eol + 1;
        if (!line.empty() && line.back() == '\r') line.pop_back();
        if (lineNumber == 0) {
            header.isPly = line == "ply" || line == "PLY";
            if (!header.isPly) return header;
            continue;
        }
        std::istringstream words(line);
        std::string keyword;
        words >> keyword;
        if (keyword == "end_header") {
            ended = true;
            break;
        }
        if (keyword == "format") {
            words >> format;
            unknown = unknown || (format != "ascii" && format != "binary_little_endian" &&
                                  format != "binary_big_endian");
        } else if (keyword == "element") {
            PlyElement e;
            std::string count;
            words >> e.name >> count;
            char* end = nullptr;
            e.count = std::strtoull(count.c_str(), &end, 10);
            if (count.empty() || count[0] == '-' || *end != 0) {
                header.problem = "the header line '" + line + "' has no element count";
                return header;
            }
            if (e.name == "vertex") header.vertexCount = e.count;
            elements.push_back(std::move(e));
        } else if (keyword == "property") {
            PlyProperty prop;
            std::string type, itemType;
            words >> type;
            if (type == "list") {
                prop.list = true;
                words >> prop.countType >> itemType;
                unknown = unknown || plyTypeBytes(prop.countType) == 0;
                type = itemType;
            }
            prop.bytes = plyTypeBytes(type);
            unknown = unknown || prop.bytes == 0 || elements.empty();
            if (!unknown) elements.back().properties.push_back(prop);
        }
    }
    if (!header.isPly) return header;  // empty, or not readable as a file: assimp says why
    if (!ended) {
        header.problem = "its header has no end_header line";
        return header;
    }
    if (unknown) return header;

    auto past = [&](const PlyElement& e, uint64_t record) {
        return "'" + e.name + "' element " + std::to_string(record) + " (of " +
               std::to_string(e.count) + " the header declares) runs past the end of the file";
    };
    if (format == "ascii") {
        auto token = [&]() -> std::string_view {
            while (pos < data.size() && std::isspace(static_cast<unsigned char>(data[pos]))) ++pos;
            const size_t start = pos;
            while (pos < data.size() && !std::isspace(static_cast<unsigned char>(data[pos]))) ++pos;
            return std::string_view(data).substr(start, pos - start);
        };
        for (const PlyElement& e : elements)
            for (uint64_t r = 0; r < e.count && !e.properties.empty(); ++r)
                for (const PlyProperty& prop : e.properties) {
                    std::string_view t = token();
                    if (t.empty()) {
                        header.problem = past(e, r);
                        return header;
                    }
                    if (!prop.list) continue;
                    const std::string text(t.substr(0, 64));
                    char* end = nullptr;
                    const double n = std::strtod(text.c_str(), &end);
                    if (*end != 0 || !(n >= 0) || std::floor(n) != n) {
                        header.problem = "a list of '" + e.name + "' element " + std::to_string(r) +
                                         " has the count '" + text + "', not a whole number >= 0";
                        return header;
                    }
                    for (double k = 0; k < n; ++k)
                        if (token().empty()) {
                            header.problem = past(e, r);
                            return header;
                        }
                }
        return header;
    }
    const bool bigEndian = format == "binary_big_endian";
    const auto* bytes = reinterpret_cast<const unsigned char*>(data.data());
    pos = std::min(pos, data.size());
    for (const PlyElement& e : elements) {
        bool fixed = true;
        uint64_t recordBytes = 0;
        for (const PlyProperty& prop : e.properties) {
            fixed = fixed && !prop.list;
            recordBytes += uint64_t(prop.bytes);
        }
        if (fixed) {  // all records the same size: one check
            if (recordBytes > 0 && e.count > (data.size() - pos) / recordBytes) {
                header.problem = "its header declares " + std::to_string(e.count) + " '" + e.name +
                                 "' elements of " + std::to_string(recordBytes) +
                                 " bytes, but only " + std::to_string(data.size() - pos) +
                                 " bytes are left for them";
                return header;
            }
            pos += size_t(e.count * recordBytes);
            continue;
        }
        for (uint64_t r = 0; r < e.count; ++r)
            for (const PlyProperty& prop : e.properties) {
                const size_t left = data.size() - pos;
                const size_t countBytes = prop.list ? size_t(plyTypeBytes(prop.countType)) : 0;
                if (left < (prop.list ? countBytes : size_t(prop.bytes))) {
                    header.problem = past(e, r);
                    return header;
                }
                if (!prop.list) {
                    pos += size_t(prop.bytes);
                    continue;
                }
                const double n = binaryCount(bytes + pos, prop.countType, bigEndian);
                pos += countBytes;
                if (n < 0) {
                    header.problem = "a list of '" + e.name + "' element " + std::to_string(r) +
                                     " has a negative or fractional count";
                    return header;
                }
                if (n > double(left - countBytes) / prop.bytes) {
                    header.problem = past(e, r);
                    return header;
                }
                pos += size_t(n) * size_t(prop.bytes);
            }
    }
    return header;
}

}  // namespace

void buildPlyMesh(const BuildContext& ctx, Geometry& out) {
    const ShapeDesc& shape = ctx.shape;
    const ParamSet& params = shape.params;
    markIgnoredCommon(params);
    params.markUsed("displacement");
    params.markUsed("edgelength");
    const std::string filename = params.getString("filename", "");
    const SourceLocation loc = paramLocation(shape, "filename");
    if (filename.empty()) throwSceneError(loc, "shape 'plymesh' needs parameter 'string filename'");
    std::filesystem::path path(filename);
    if (path.is_relative() && !shape.baseDirectory.empty())
        path = std::filesystem::path(shape.baseDirectory) / path;
    const std::string pathString = path.string();

    const PlyHeader header = readPlyHeader(pathString);
    if (!header.problem.empty())
        throwSceneError(loc, "'" + pathString + "' is not a valid PLY file: " + header.problem);

    Assimp::Importer importer;
    const aiScene* scene = readTriangulated(importer, pathString, loc, "PLY file");
    if (ctx.filesRead) ctx.filesRead->push_back(pathString);
    if (!header.isPly)
        throwSceneError(loc,
                        "'" + pathString + "' is not a PLY file (it does not start with 'ply')");

    AssimpGeometry g = gatherAssimpScene(scene, false, loc, pathString);
    const size_t vertexTotal = g.positions.size();
    const bool orderKept = scene->mNumMeshes == 1 && header.vertexCount == vertexTotal;
    if (!orderKept && vertexTotal > 0)
        ctx.diag.warning(loc, "assimp read " + std::to_string(vertexTotal) + " vertices in " +
                                  counted(scene->mNumMeshes, "mesh", "meshes") + " from '" +
                                  pathString + "', whose header declares " +
                                  (header.vertexCount ? std::to_string(*header.vertexCount)
                                                      : std::string("no vertex count")) +
                                  ": its vertices do not correspond to the file's "
                                  "(sourceVertexCount 0)");
    storeAssimpGeometry(ctx, std::move(g), loc, pathString, orderKept, out);
}

}  // namespace pbrt::shapes
