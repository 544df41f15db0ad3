// OBJ for pbrt-bake: each `v x y z` line gains the grey vertex colour `r g b` (the common
// extension that Blender, MeshLab and assimp read); every other line is copied. OBJ has no place
// for other per-vertex values: the float AO, the bent normal and the transfer vector are not
// written, and a note says so.
#include <charconv>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "bake/mesh_document.h"

namespace pbrt::bake {

namespace {

class ObjDocument : public MeshDocument {
  public:
    explicit ObjDocument(const std::string& path);
    std::vector<std::string> writableExtensions() const override { return {".obj"}; }
    void write(const std::string& path, const std::vector<VertexBake>& values,
               const BakeOutputs& outputs, std::vector<std::string>& notes) const override;

  private:
    std::string path_, bytes_;
    std::vector<size_t> vertexLineEnd_;  // offset of the end of each `v` line's numbers
    std::vector<bool> hasColour_;
    std::vector<bool> hasWeight_;  // `v x y z w`
};

ObjDocument::ObjDocument(const std::string& path) : path_(path), bytes_(readWholeFile(path)) {
    size_t pos = 0;
    int lineNo = 0;
    while (pos < bytes_.size()) {
        size_t end = bytes_.find('\n', pos);
        if (end == std::string::npos) end = bytes_.size();
        ++lineNo;
        size_t contentEnd = end;
        if (contentEnd > pos && bytes_[contentEnd - 1] == '\r') --contentEnd;
        const std::string line = bytes_.substr(pos, contentEnd - pos);
        auto fail = [&](const std::string& why) {
            throw std::runtime_error(path_ + ":" + std::to_string(lineNo) + ": " + why);
        };
        std::istringstream in(line);
        std::string word;
        in >> word;
        if (word == "v") {
            std::vector<double> numbers;
            std::string token;
            while (in >> token) {
                if (token[0] == '#') break;
                char* e = nullptr;
                const double x = std::strtod(token.c_str(), &e);
                if (e != token.c_str() + token.size()) fail("'" + token + "' is not a number");
                numbers.push_back(x);
            }
            if (numbers.size() < 3) fail("a vertex needs x y z");
            mesh_.positions.push_back({numbers[0], numbers[1], numbers[2]});
            // x y z r g b: colours of its own, kept. x y z w: colours after a w would be read
            // as something else; such vertices are left as they are, too.
            hasColour_.push_back(numbers.size() >= 6);
            hasWeight_.push_back(numbers.size() == 4);
            size_t numbersEnd = line.find('#');
            if (numbersEnd == std::string::npos) numbersEnd = line.size();
            while (numbersEnd > 0 && std::isspace(static_cast<unsigned char>(line[numbersEnd - 1])))
                --numbersEnd;
            vertexLineEnd_.push_back(pos + numbersEnd);
        } else if (word == "f") {
            std::vector<uint32_t> polygon;
            std::string corner;
            while (in >> corner) {
                if (corner[0] == '#') break;
                const std::string index = corner.substr(0, corner.find('/'));
                char* e = nullptr;
                const long k = std::strtol(index.c_str(), &e, 10);
                if (index.empty() || e != index.c_str() + index.size() || k == 0)
                    fail("bad face corner '" + corner + "'");
                // Negative indices count back from the last vertex read so far.
                const long n = static_cast<long>(mesh_.positions.size());
                const long v = k > 0 ? k - 1 : n + k;
                if (v < 0 || v >= n)
                    fail("face corner '" + corner + "' names vertex " + std::to_string(k) +
                         ", but " + std::to_string(n) + " are defined so far");
                polygon.push_back(static_cast<uint32_t>(v));
            }
            if (polygon.size() < 3) fail("a face needs at least 3 corners");
            for (size_t k = 1; k + 1 < polygon.size(); ++k) {
                mesh_.triangles.push_back(polygon[0]);
                mesh_.triangles.push_back(polygon[k]);
                mesh_.triangles.push_back(polygon[k + 1]);
            }
        }
        pos = end + 1;
    }
    if (mesh_.positions.empty()) throw std::runtime_error(path_ + ": no vertices ('v' lines)");
}

void ObjDocument::write(const std::string& path, const std::vector<VertexBake>& values,
                        const BakeOutputs& outputs, std::vector<std::string>& notes) const {
    if (outputs.aoFloat || outputs.bentNormal || outputs.shOrder > 0)
        notes.push_back(
            "OBJ keeps ambient occlusion as vertex colours only: write .ply or .glb "
            "for the float AO, the bent normals and the transfer vectors");
    size_t coloured = 0, weighted = 0;
    for (size_t v = 0; v < hasColour_.size(); ++v) {
        coloured += hasColour_[v];
        weighted += hasWeight_[v];
    }
    if (coloured > 0)
        notes.push_back(std::to_string(coloured) +
                        " vertices have colours of their own: they are kept, without AO");
    if (weighted > 0)
        notes.push_back(std::to_string(weighted) +
                        " vertices have a w coordinate (v x y z w), after which no colour can "
                        "follow: they are kept, without AO");
    std::string out;
    out.reserve(bytes_.size() + 16 * values.size());
    size_t copied = 0;
    char buf[32];
    for (size_t v = 0; v < vertexLineEnd_.size(); ++v) {
        out.append(bytes_, copied, vertexLineEnd_[v] - copied);
        copied = vertexLineEnd_[v];
        if (!outputs.colour || hasColour_[v] || hasWeight_[v]) continue;
        const float grey = static_cast<float>(std::min(1.0, std::max(0.0, values[v].ao)));
        const auto r = std::to_chars(buf, buf + sizeof buf, grey);
        for (int c = 0; c < 3; ++c) {
            out += ' ';
            out.append(buf, r.ptr);
        }
    }
    out.append(bytes_, copied, std::string::npos);
    writeWholeFile(path, out);
}

}  // namespace

std::unique_ptr<MeshDocument> openObj(const std::string& path) {
    return std::make_unique<ObjDocument>(path);
}

}  // namespace pbrt::bake
