// PLY for pbrt-bake: the vertex element gains float properties (ao, bent_nx bent_ny bent_nz,
// sh_0 ...) and, where the file has no colours, uchar red green blue; every other byte of the
// file is copied.
#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstring>
#include <sstream>
#include <stdexcept>

#include "bake/mesh_document.h"

namespace pbrt::bake {

namespace {

enum class PlyFormat { Ascii, BinaryLittle, BinaryBig };

struct Property {
    std::string name, type, countType;  // countType: lists only
    bool list = false;
};

struct Element {
    std::string name;
    uint64_t count = 0;
    std::vector<Property> properties;
    size_t headerLineEnd = 0;  // offset just after the element's last header line
    size_t dataBegin = 0, dataEnd = 0;
};

int typeBytes(const std::string& t) {
    if (t == "char" || t == "uchar" || t == "int8" || t == "uint8") return 1;
    if (t == "short" || t == "ushort" || t == "int16" || t == "uint16") return 2;
    if (t == "int" || t == "uint" || t == "int32" || t == "uint32" || t == "float" ||
        t == "float32")
        return 4;
    if (t == "double" || t == "float64") return 8;
    return 0;
}

bool isFloatType(const std::string& t) {
    return t == "float" || t == "float32" || t == "double" || t == "float64";
}
bool isSignedType(const std::string& t) {
    return t == "char" || t == "int8" || t == "short" || t == "int16" || t == "int" || t == "int32";
}

class PlyDocument : public MeshDocument {
  public:
    explicit PlyDocument(const std::string& path);
    std::vector<std::string> writableExtensions() const override { return {".ply"}; }
    void write(const std::string& path, const std::vector<VertexBake>& values,
               const BakeOutputs& outputs, std::vector<std::string>& notes) const override;

  private:
    [[noreturn]] void fail(const std::string& what) const {
        throw std::runtime_error(path_ + ": " + what);
    }
    double binaryValue(size_t at, const std::string& type) const;
    void parseHeader();
    void walkData();

    std::string path_, bytes_;
    PlyFormat format_ = PlyFormat::Ascii;
    size_t headerEnd_ = 0;
    std::vector<Element> elements_;
    int vertexElement_ = -1;
    std::vector<size_t> vertexRecordBegin_;  // where each vertex record begins
    bool hasColour_ = false;
};

PlyDocument::PlyDocument(const std::string& path) : path_(path), bytes_(readWholeFile(path)) {
    parseHeader();
    walkData();
}

void PlyDocument::parseHeader() {
    if (bytes_.compare(0, 4, "ply\n") != 0 && bytes_.compare(0, 5, "ply\r\n") != 0)
        fail("not a PLY file (it does not start with 'ply')");
    size_t pos = 0;
    int lineNo = 0;
    bool sawFormat = false;
    while (true) {
        const size_t end = bytes_.find('\n', pos);
        if (end == std::string::npos) fail("the header has no 'end_header' line");
        std::string line = bytes_.substr(pos, end - pos);
        if (!line.empty() && line.back() == '\r') line.pop_back();
        ++lineNo;
        pos = end + 1;
        std::istringstream in(line);
        std::string word;
        in >> word;
        auto bad = [&](const std::string& why) {
            fail("header line " + std::to_string(lineNo) + " ('" + line + "'): " + why);
        };
        if (word == "end_header") break;
        if (word == "ply" || word == "comment" || word == "obj_info" || word.empty()) continue;
        if (word == "format") {
            std::string f, version;
            in >> f >> version;
            if (f == "ascii")
                format_ = PlyFormat::Ascii;
            else if (f == "binary_little_endian")
                format_ = PlyFormat::BinaryLittle;
            else if (f == "binary_big_endian")
                format_ = PlyFormat::BinaryBig;
            else
                bad("unknown format");
            sawFormat = true;
        } else if (word == "element") {
            Element e;
            if (!(in >> e.name >> e.count)) bad("expected 'element NAME COUNT'");
            e.headerLineEnd = pos;
            elements_.push_back(e);
        } else if (word == "property") {
            if (elements_.empty()) bad("a property before any element");
            Property p;
            std::string t;
            in >> t;
            if (t == "list") {
                p.list = true;
                in >> p.countType >> p.type >> p.name;
                if (!typeBytes(p.countType) || isFloatType(p.countType)) bad("bad list count type");
            } else {
                p.type = t;
                in >> p.name;
            }
            if (!typeBytes(p.type)) bad("unknown type '" + p.type + "'");
            if (p.name.empty()) bad("a property without a name");
            elements_.back().properties.push_back(p);
            elements_.back().headerLineEnd = pos;
        } else {
            bad("unknown keyword '" + word + "'");
        }
    }
    if (!sawFormat) fail("the header has no 'format' line");
    headerEnd_ = pos;
    for (size_t k = 0; k < elements_.size(); ++k)
        if (elements_[k].name == "vertex") vertexElement_ = static_cast<int>(k);
    if (vertexElement_ < 0) fail("no vertex element");
}

double PlyDocument::binaryValue(size_t at, const std::string& type) const {
    const int n = typeBytes(type);
    if (at + n > bytes_.size()) fail("the data ends early (byte " + std::to_string(at) + ")");
    uint64_t bits = 0;
    const bool big = format_ == PlyFormat::BinaryBig;
    for (int i = 0; i < n; ++i)
        bits |= uint64_t(static_cast<uint8_t>(bytes_[at + (big ? n - 1 - i : i)])) << (8 * i);
    if (type == "float" || type == "float32") {
        float f;
        const uint32_t b = static_cast<uint32_t>(bits);
        std::memcpy(&f, &b, 4);
        return f;
    }
    if (n == 8 && isFloatType(type)) {
        double d;
        std::memcpy(&d, &bits, 8);
        return d;
    }
    if (isSignedType(type) && (bits >> (8 * n - 1)) & 1)
        return double(int64_t(bits | (~0ULL << (8 * n))));
    return double(bits);
}

void PlyDocument::walkData() {
    size_t pos = headerEnd_;
    std::vector<double> record;
    auto asciiToken = [&](double& out) {
        while (pos < bytes_.size() && std::isspace(static_cast<unsigned char>(bytes_[pos]))) ++pos;
        if (pos >= bytes_.size()) fail("the data ends early");
        const size_t start = pos;
        while (pos < bytes_.size() && !std::isspace(static_cast<unsigned char>(bytes_[pos]))) ++pos;
        const std::string token = bytes_.substr(start, pos - start);
        char* end = nullptr;
        out = std::strtod(token.c_str(), &end);
        if (end != token.c_str() + token.size())
            fail("'" + token + "' at byte " + std::to_string(start) + " is not a number");
    };
    auto next = [&](const std::string& type) {  // the next value of the data, of that type
        double v;
        if (format_ == PlyFormat::Ascii) {
            asciiToken(v);
        } else {
            v = binaryValue(pos, type);
            pos += typeBytes(type);
        }
        return v;
    };
    for (size_t e = 0; e < elements_.size(); ++e) {
        Element& el = elements_[e];
        el.dataBegin = pos;
        const bool isVertex = static_cast<int>(e) == vertexElement_;
        const bool isFace = el.name == "face";
        int xi = -1, yi = -1, zi = -1, nxi = -1, nyi = -1, nzi = -1, listIndex = -1;
        for (size_t k = 0; k < el.properties.size(); ++k) {
            const std::string& n = el.properties[k].name;
            if (isVertex) {
                if (n == "x") xi = int(k);
                if (n == "y") yi = int(k);
                if (n == "z") zi = int(k);
                if (n == "nx") nxi = int(k);
                if (n == "ny") nyi = int(k);
                if (n == "nz") nzi = int(k);
                if (n == "red" || n == "green" || n == "blue") hasColour_ = true;
            }
            if (isFace && el.properties[k].list && (n == "vertex_indices" || n == "vertex_index"))
                listIndex = int(k);
        }
        if (isVertex && (xi < 0 || yi < 0 || zi < 0)) fail("the vertex element has no x, y and z");
        const bool withNormals = isVertex && nxi >= 0 && nyi >= 0 && nzi >= 0;
        if (isFace && listIndex < 0) fail("the face element has no vertex_indices list");
        for (uint64_t r = 0; r < el.count; ++r) {
            if (isVertex) {
                if (format_ == PlyFormat::Ascii)
                    while (pos < bytes_.size() &&
                           std::isspace(static_cast<unsigned char>(bytes_[pos])))
                        ++pos;
                vertexRecordBegin_.push_back(pos);
            }
            record.clear();
            std::vector<uint32_t> polygon;
            for (size_t k = 0; k < el.properties.size(); ++k) {
                const Property& p = el.properties[k];
                if (p.list) {
                    const double count = next(p.countType);
                    if (count < 0 || std::floor(count) != count || count > 1e9)
                        fail("a list of " + std::to_string(count) + " items in element '" +
                             el.name + "'");
                    for (uint64_t i = 0; i < uint64_t(count); ++i) {
                        const double v = next(p.type);
                        if (int(k) == listIndex) {
                            if (v < 0 || std::floor(v) != v)
                                fail("face " + std::to_string(r) + " has the vertex index " +
                                     std::to_string(v));
                            polygon.push_back(static_cast<uint32_t>(v));
                        }
                    }
                    record.push_back(0);
                } else {
                    record.push_back(next(p.type));
                }
            }
            if (isVertex) {
                mesh_.positions.push_back({record[xi], record[yi], record[zi]});
                if (withNormals) mesh_.normals.push_back({record[nxi], record[nyi], record[nzi]});
            }
            if (isFace && polygon.size() >= 3)
                for (size_t k = 1; k + 1 < polygon.size(); ++k) {
                    mesh_.triangles.push_back(polygon[0]);
                    mesh_.triangles.push_back(polygon[k]);
                    mesh_.triangles.push_back(polygon[k + 1]);
                }
        }
        el.dataEnd = pos;  // ascii: after the last token (its line break follows)
    }
    for (uint32_t i : mesh_.triangles)
        if (i >= mesh_.positions.size())
            fail("a face uses vertex " + std::to_string(i) + ", but there are only " +
                 std::to_string(mesh_.positions.size()) + " vertices");
    keepUsableNormals();
}

void putBinary(std::string& out, double v, const std::string& type, bool big) {
    uint8_t b[8];
    int n = 4;
    if (type == "float") {
        const float f = static_cast<float>(v);
        uint32_t u;
        std::memcpy(&u, &f, 4);
        for (int i = 0; i < 4; ++i) b[i] = uint8_t(u >> (8 * i));
    } else {  // uchar
        n = 1;
        b[0] = static_cast<uint8_t>(v);
    }
    for (int i = 0; i < n; ++i) out += static_cast<char>(b[big ? n - 1 - i : i]);
}

void PlyDocument::write(const std::string& path, const std::vector<VertexBake>& values,
                        const BakeOutputs& outputs, std::vector<std::string>& notes) const {
    const Element& vertex = elements_[vertexElement_];
    std::vector<std::pair<std::string, std::string>> added;  // (type, name)
    if (outputs.aoFloat) added.push_back({"float", "ao"});
    if (outputs.bentNormal)
        for (const char* n : {"bent_nx", "bent_ny", "bent_nz"}) added.push_back({"float", n});
    for (int k = 0; k < outputs.shOrder * outputs.shOrder; ++k)
        added.push_back({"float", "sh_" + std::to_string(k)});
    const bool colour = outputs.colour && !hasColour_;
    if (outputs.colour && hasColour_)
        notes.push_back(
            "the file has vertex colours of its own: they are kept, and ambient "
            "occlusion is in the float property 'ao' only");
    if (colour)
        for (const char* n : {"red", "green", "blue"}) added.push_back({"uchar", n});
    for (const auto& a : added)
        for (const Property& p : vertex.properties)
            if (p.name == a.second)
                throw std::runtime_error(path_ + ": the vertex element already has a property '" +
                                         a.second + "' (baked before?)");

    // The comment goes after the format line: some readers (assimp) take a comment among an
    // element's properties for the end of the element.
    const size_t afterFormat = bytes_.find('\n', bytes_.find("\nformat ") + 1) + 1;
    // The new header lines end as the file's do (a header written on Windows ends in CR LF).
    const std::string eol = bytes_.compare(0, 5, "ply\r\n") == 0 ? "\r\n" : "\n";
    std::string out = bytes_.substr(0, afterFormat);
    out += "comment pbrt-bake: ao = " + outputs.weighting +
           "-weighted unoccluded fraction; bent normal = cosine-weighted mean unoccluded "
           "direction" +
           eol;
    out += bytes_.substr(afterFormat, vertex.headerLineEnd - afterFormat);
    for (const auto& a : added) out += "property " + a.first + " " + a.second + eol;
    out += bytes_.substr(vertex.headerLineEnd, vertex.dataBegin - vertex.headerLineEnd);
    const bool big = format_ == PlyFormat::BinaryBig;
    char buf[32];
    for (size_t v = 0; v < vertex.count; ++v) {
        const VertexBake& b = values[v];
        std::vector<double> extra;
        if (outputs.aoFloat) extra.push_back(b.ao);
        if (outputs.bentNormal) {
            const glm::dvec3 n = toObjectDirection(mesh_, v, b.bentNormal);
            extra.insert(extra.end(), {n.x, n.y, n.z});
        }
        for (int k = 0; k < outputs.shOrder * outputs.shOrder; ++k)
            extra.push_back(k < int(b.transfer.size()) ? b.transfer[k] : 0.0);
        const double grey = std::round(255 * std::min(1.0, std::max(0.0, b.ao)));
        const size_t begin = vertexRecordBegin_[v];
        const size_t end = v + 1 < vertex.count ? vertexRecordBegin_[v + 1] : vertex.dataEnd;
        if (format_ == PlyFormat::Ascii) {
            std::string rec = bytes_.substr(begin, end - begin);
            size_t trail = rec.size();
            while (trail > 0 && std::isspace(static_cast<unsigned char>(rec[trail - 1]))) --trail;
            std::string tail = rec.substr(trail);
            rec.resize(trail);
            for (double x : extra) {
                const auto r = std::to_chars(buf, buf + sizeof buf, static_cast<float>(x));
                rec += ' ';
                rec.append(buf, r.ptr);
            }
            if (colour)
                for (int c = 0; c < 3; ++c) rec += " " + std::to_string(int(grey));
            out += rec + (tail.empty() && v + 1 < vertex.count ? std::string("\n") : tail);
        } else {
            out += bytes_.substr(begin, end - begin);
            for (double x : extra) putBinary(out, x, "float", big);
            if (colour)
                for (int c = 0; c < 3; ++c) putBinary(out, grey, "uchar", big);
        }
    }
    out += bytes_.substr(vertex.dataEnd);
    writeWholeFile(path, out);
}

}  // namespace

std::unique_ptr<MeshDocument> openPly(const std::string& path) {
    return std::make_unique<PlyDocument>(path);
}

}  // namespace pbrt::bake
