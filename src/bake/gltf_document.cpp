// glTF 2 for pbrt-bake (.gltf and .glb): every triangle primitive of the default scene's meshes
// gains the vertex attributes COLOR_0 (the grey AO, VEC3 float; kept as it is where the
// primitive has one), _AO (float), _BENT_NORMAL (VEC3 float, in the mesh's own space) and _SH_k
// (float, one attribute per coefficient). Their data is appended to the binary chunk of a .glb,
// or to a new buffer file beside a .gltf (named after it, .bin). Everything else of the document
// is kept (its JSON re-written compactly, numbers as written).
#include <cctype>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <functional>
#include <stdexcept>

#include <glm/gtc/quaternion.hpp>
#include <glm/mat4x4.hpp>
#include <glm/matrix.hpp>

#include "bake/json.h"
#include "bake/mesh_document.h"

namespace pbrt::bake {

namespace {

namespace fs = std::filesystem;

constexpr uint32_t kGlbMagic = 0x46546C67;  // "glTF"
constexpr uint32_t kChunkJson = 0x4E4F534A, kChunkBin = 0x004E4942;

uint32_t getU32(const std::string& s, size_t at) {
    uint32_t v = 0;
    for (int k = 0; k < 4; ++k) v |= uint32_t(static_cast<uint8_t>(s[at + k])) << (8 * k);
    return v;
}
void putU32(std::string& s, uint32_t v) {
    for (int k = 0; k < 4; ++k) s += static_cast<char>((v >> (8 * k)) & 0xFF);
}

std::string base64Decode(const std::string& in, const std::string& where) {
    auto value = [](char c) -> int {
        if (c >= 'A' && c <= 'Z') return c - 'A';
        if (c >= 'a' && c <= 'z') return c - 'a' + 26;
        if (c >= '0' && c <= '9') return c - '0' + 52;
        if (c == '+') return 62;
        if (c == '/') return 63;
        return -1;
    };
    std::string out;
    uint32_t bits = 0;
    int n = 0;
    for (char c : in) {
        if (c == '=') break;
        const int v = value(c);
        if (v < 0) throw std::runtime_error(where + ": bad base64 in a data URI");
        bits = (bits << 6) | uint32_t(v);
        n += 6;
        if (n >= 8) {
            n -= 8;
            out += static_cast<char>((bits >> n) & 0xFF);
        }
    }
    return out;
}

std::string percentDecode(const std::string& uri) {
    std::string out;
    for (size_t k = 0; k < uri.size(); ++k) {
        if (uri[k] == '%' && k + 2 < uri.size()) {
            out += static_cast<char>(std::stoi(uri.substr(k + 1, 2), nullptr, 16));
            k += 2;
        } else {
            out += uri[k];
        }
    }
    return out;
}

std::string percentEncode(const std::string& path) {
    std::string out;
    for (char c : path) {
        if (c == ' ' || c == '%' || c == '#' || c == '?') {
            char buf[4];
            std::snprintf(buf, sizeof buf, "%%%02X", static_cast<unsigned char>(c));
            out += buf;
        } else {
            out += c;
        }
    }
    return out;
}

bool isRelativeFileUri(const std::string& uri) {
    return uri.rfind("data:", 0) != 0 && uri.find("://") == std::string::npos && !uri.empty() &&
           uri[0] != '/';
}

class GltfDocument : public MeshDocument {
  public:
    explicit GltfDocument(const std::string& path);
    std::vector<std::string> writableExtensions() const override {
        return {binary_ ? ".glb" : ".gltf"};
    }
    void write(const std::string& path, const std::vector<VertexBake>& values,
               const BakeOutputs& outputs, std::vector<std::string>& notes) const override;

  private:
    [[noreturn]] void fail(const std::string& what) const {
        throw std::runtime_error(path_ + ": " + what);
    }
    const Json& at(const Json& array, const Json* index, const char* what) const;
    const std::string& bufferBytes(size_t index) const;
    // An accessor's values as doubles, `components` a vertex.
    std::vector<double> readAccessor(const Json& accessor, int components, bool indices) const;

    struct Primitive {
        size_t mesh, primitive;
        uint32_t firstVertex, vertexCount;
    };

    std::string path_;
    bool binary_ = false;
    Json doc_;
    std::string bin_;                           // a .glb's binary chunk
    mutable std::vector<std::string> buffers_;  // loaded on demand
    mutable std::vector<bool> loaded_;
    std::vector<Primitive> primitives_;  // the baked ones, in vertex order
    size_t skippedPrimitives_ = 0;       // points, lines, or without positions
    const Json& field(const char* key) const {
        static const Json none;
        const Json* j = doc_.find(key);
        return j ? *j : none;
    }
};

const Json& GltfDocument::at(const Json& array, const Json* index, const char* what) const {
    if (!index || !index->isNumber()) fail(std::string("a ") + what + " index is missing");
    const int64_t k = index->asInteger();
    if (!array.isArray() || k < 0 || k >= int64_t(array.items.size()))
        fail(std::string(what) + " " + std::to_string(k) + " does not exist");
    return array.items[size_t(k)];
}

const std::string& GltfDocument::bufferBytes(size_t index) const {
    const Json* buffers = doc_.find("buffers");
    if (!buffers || !buffers->isArray() || index >= buffers->items.size())
        fail("buffer " + std::to_string(index) + " does not exist");
    if (!loaded_[index]) {
        const Json& b = buffers->items[index];
        const Json* uri = b.find("uri");
        if (!uri) {
            if (!binary_ || index != 0) fail("buffer " + std::to_string(index) + " has no uri");
            buffers_[index] = bin_;
        } else if (uri->text.rfind("data:", 0) == 0) {
            const size_t comma = uri->text.find(',');
            if (comma == std::string::npos || uri->text.find(";base64") > comma)
                fail("buffer " + std::to_string(index) + ": only base64 data URIs are read");
            buffers_[index] = base64Decode(uri->text.substr(comma + 1), path_);
        } else if (isRelativeFileUri(uri->text)) {
            buffers_[index] =
                readWholeFile((fs::path(path_).parent_path() / percentDecode(uri->text)).string());
        } else {
            fail("buffer " + std::to_string(index) + ": cannot read uri '" + uri->text + "'");
        }
        loaded_[index] = true;
    }
    return buffers_[index];
}

std::vector<double> GltfDocument::readAccessor(const Json& accessor, int components,
                                               bool indices) const {
    if (accessor.find("sparse")) fail("sparse accessors are not supported");
    const Json* typeJson = accessor.find("type");
    const std::string type = typeJson ? typeJson->text : "";
    const int expectComponents = type == "SCALAR" ? 1 : type == "VEC3" ? 3 : type == "VEC4" ? 4 : 0;
    if (expectComponents != components)
        fail("an accessor of type '" + type + "' where " + (components == 1 ? "SCALAR" : "VEC3") +
             " is needed");
    const Json* ct = accessor.find("componentType");
    const int64_t componentType = ct ? ct->asInteger() : 0;
    int bytes = 0;
    if (indices) {
        bytes = componentType == 5121   ? 1
                : componentType == 5123 ? 2
                : componentType == 5125 ? 4
                                        : 0;
    } else if (componentType == 5126) {
        bytes = 4;
    }
    if (!bytes)
        fail("accessor component type " + std::to_string(componentType) +
             (indices ? " for indices" : " for a position or normal (only float is read)"));
    const Json* countJson = accessor.find("count");
    const int64_t count = countJson ? countJson->asInteger() : -1;
    if (count < 0) fail("an accessor without a count");
    std::vector<double> out(size_t(count) * components, 0.0);
    const Json* viewIndex = accessor.find("bufferView");
    if (!viewIndex) return out;  // all zeros, as the specification says
    const Json& view = at(field("bufferViews"), viewIndex, "bufferView");
    const std::string& buffer =
        bufferBytes(size_t(view.find("buffer") ? view.find("buffer")->asInteger() : -1));
    const int64_t viewOffset = view.find("byteOffset") ? view.find("byteOffset")->asInteger() : 0;
    const int64_t viewLength = view.find("byteLength") ? view.find("byteLength")->asInteger() : 0;
    const int64_t offset =
        accessor.find("byteOffset") ? accessor.find("byteOffset")->asInteger() : 0;
    const int64_t stride = view.find("byteStride") ? view.find("byteStride")->asInteger()
                                                   : int64_t(bytes) * components;
    if (viewOffset < 0 || viewLength < 0 || viewOffset + viewLength > int64_t(buffer.size()))
        fail("a bufferView runs past the end of its buffer");
    if (count > 0 && offset + (count - 1) * stride + int64_t(bytes) * components > viewLength)
        fail("an accessor runs past the end of its bufferView");
    const char* base = buffer.data() + viewOffset + offset;
    for (int64_t v = 0; v < count; ++v)
        for (int c = 0; c < components; ++c) {
            const char* p = base + v * stride + static_cast<int64_t>(c) * bytes;
            double x;
            if (!indices) {
                float f;
                std::memcpy(&f, p, 4);
                x = f;
            } else {
                uint32_t u = 0;
                for (int k = 0; k < bytes; ++k)
                    u |= uint32_t(static_cast<uint8_t>(p[k])) << (8 * k);
                x = u;
            }
            out[size_t(v) * components + c] = x;
        }
    return out;
}

glm::dmat4 nodeMatrix(const Json& node) {
    if (const Json* m = node.find("matrix")) {
        glm::dmat4 out(1.0);
        for (int k = 0; k < 16 && k < int(m->items.size()); ++k)
            out[k / 4][k % 4] = m->items[k].asDouble();  // column-major, as glm
        return out;
    }
    glm::dmat4 t(1.0), r(1.0), s(1.0);
    if (const Json* v = node.find("translation"); v && v->items.size() == 3)
        t[3] =
            glm::dvec4(v->items[0].asDouble(), v->items[1].asDouble(), v->items[2].asDouble(), 1);
    if (const Json* q = node.find("rotation"); q && q->items.size() == 4)
        r = glm::mat4_cast(glm::dquat(q->items[3].asDouble(), q->items[0].asDouble(),
                                      q->items[1].asDouble(), q->items[2].asDouble()));
    if (const Json* v = node.find("scale"); v && v->items.size() == 3) {
        s[0][0] = v->items[0].asDouble();
        s[1][1] = v->items[1].asDouble();
        s[2][2] = v->items[2].asDouble();
    }
    return t * r * s;
}

GltfDocument::GltfDocument(const std::string& path) : path_(path) {
    const std::string bytes = readWholeFile(path);
    binary_ = bytes.size() >= 4 && getU32(bytes, 0) == kGlbMagic;
    std::string jsonText = bytes;
    if (binary_) {
        if (bytes.size() < 20) fail("truncated glb header");
        if (getU32(bytes, 4) != 2)
            fail("glb version " + std::to_string(getU32(bytes, 4)) + " (2 is read)");
        const uint32_t length = getU32(bytes, 8);
        if (length > bytes.size())
            fail("truncated glb (" + std::to_string(bytes.size()) + " of " +
                 std::to_string(length) + " bytes)");
        size_t pos = 12;
        jsonText.clear();
        while (pos + 8 <= length) {
            const uint32_t chunkLength = getU32(bytes, pos), chunkType = getU32(bytes, pos + 4);
            if (pos + 8 + uint64_t(chunkLength) > length) fail("a glb chunk runs past the end");
            if (chunkType == kChunkJson && jsonText.empty())
                jsonText = bytes.substr(pos + 8, chunkLength);
            else if (chunkType == kChunkBin && bin_.empty())
                bin_ = bytes.substr(pos + 8, chunkLength);
            pos += 8 + chunkLength;
        }
        if (jsonText.empty()) fail("a glb without a JSON chunk");
    }
    try {
        doc_ = parseJson(jsonText);
    } catch (const JsonError& e) {
        fail(std::string("JSON ") + e.what());
    }
    if (!doc_.isObject()) fail("the document is not a JSON object");
    if (const Json* required = doc_.find("extensionsRequired"))
        for (const Json& e : required->items)
            if (e.text == "KHR_draco_mesh_compression" || e.text == "EXT_meshopt_compression" ||
                e.text == "KHR_mesh_quantization")
                fail("extension " + e.text +
                     " is required and not supported: decompress the "
                     "file first (for example with gltf-transform)");
    const Json* buffers = doc_.find("buffers");
    const size_t bufferCount = buffers && buffers->isArray() ? buffers->items.size() : 0;
    buffers_.resize(bufferCount);
    loaded_.assign(bufferCount, false);

    const Json* scenes = doc_.find("scenes");
    const Json* nodes = doc_.find("nodes");
    const Json* meshes = doc_.find("meshes");
    if (!meshes || meshes->items.empty()) fail("no meshes");
    std::vector<std::pair<size_t, glm::dmat4>> placements;  // (mesh, matrix)
    std::function<void(int64_t, const glm::dmat4&, int)> walk =
        [&](int64_t n, const glm::dmat4& parent, int depth) {
            if (!nodes || n < 0 || n >= int64_t(nodes->items.size()))
                fail("node " + std::to_string(n) + " does not exist");
            if (depth > 256) fail("the node hierarchy is deeper than 256 (a cycle?)");
            const Json& node = nodes->items[size_t(n)];
            const glm::dmat4 m = parent * nodeMatrix(node);
            if (const Json* mesh = node.find("mesh"))
                placements.push_back({size_t(mesh->asInteger()), m});
            if (const Json* children = node.find("children"))
                for (const Json& c : children->items) walk(c.asInteger(), m, depth + 1);
        };
    {
        const Json* sceneIndex = doc_.find("scene");
        const int64_t s = sceneIndex ? sceneIndex->asInteger() : 0;
        if (scenes && s >= 0 && s < int64_t(scenes->items.size())) {
            if (const Json* roots = scenes->items[size_t(s)].find("nodes"))
                for (const Json& r : roots->items) walk(r.asInteger(), glm::dmat4(1.0), 0);
        } else {
            // No scene: every mesh once, untransformed (the specification leaves it open).
            for (size_t m = 0; m < meshes->items.size(); ++m)
                placements.push_back({m, glm::dmat4(1.0)});
        }
    }
    std::vector<bool> baked(meshes->items.size(), false);
    bool allNormals = true;
    size_t skippedPrimitives = 0, repeated = 0;
    for (const auto& [meshIndex, matrix] : placements) {
        if (meshIndex >= meshes->items.size())
            fail("mesh " + std::to_string(meshIndex) + " does not exist");
        const Json& mesh = meshes->items[meshIndex];
        const Json* prims = mesh.find("primitives");
        if (!prims) continue;
        const bool first = !baked[meshIndex];
        baked[meshIndex] = true;
        repeated += !first;
        const glm::dmat3 m3(matrix);
        const double det = glm::determinant(m3);
        if (!std::isfinite(det) || det == 0) fail("a node transform is singular");
        const glm::dmat3 normalMatrix = glm::transpose(glm::inverse(m3));
        const uint32_t space = static_cast<uint32_t>(mesh_.toObject.size());
        if (first) mesh_.toObject.push_back(glm::transpose(m3));
        for (size_t p = 0; p < prims->items.size(); ++p) {
            const Json& prim = prims->items[p];
            const int64_t mode = prim.find("mode") ? prim.find("mode")->asInteger() : 4;
            const Json* attributes = prim.find("attributes");
            const Json* position = attributes ? attributes->find("POSITION") : nullptr;
            if (!position || mode < 4 || mode > 6) {
                if (first) ++skippedPrimitives;
                continue;
            }
            const std::vector<double> pos =
                readAccessor(at(field("accessors"), position, "accessor"), 3, false);
            const uint32_t n = static_cast<uint32_t>(pos.size() / 3);
            std::vector<uint32_t> corner;
            if (const Json* idx = prim.find("indices")) {
                for (double i : readAccessor(at(field("accessors"), idx, "accessor"), 1, true)) {
                    if (i >= n)
                        fail("mesh " + std::to_string(meshIndex) + " primitive " +
                             std::to_string(p) + " uses vertex " + std::to_string(uint64_t(i)) +
                             " of " + std::to_string(n));
                    corner.push_back(static_cast<uint32_t>(i));
                }
            } else {
                for (uint32_t i = 0; i < n; ++i) corner.push_back(i);
            }
            std::vector<uint32_t> tris;
            if (mode == 4) tris.assign(corner.begin(), corner.begin() + corner.size() / 3 * 3);
            for (size_t k = 2; mode != 4 && k < corner.size(); ++k) {
                if (mode == 5) {  // strip: alternate the winding
                    const bool odd = k % 2 == 1;
                    tris.insert(tris.end(),
                                {corner[k - 2], corner[odd ? k : k - 1], corner[odd ? k - 1 : k]});
                } else {  // fan
                    tris.insert(tris.end(), {corner[0], corner[k - 1], corner[k]});
                }
            }
            std::vector<glm::dvec3>& outPositions =
                first ? mesh_.positions : mesh_.occluderPositions;
            std::vector<uint32_t>& outTriangles = first ? mesh_.triangles : mesh_.occluderTriangles;
            const uint32_t base = static_cast<uint32_t>(outPositions.size());
            for (uint32_t i = 0; i < n; ++i)
                outPositions.push_back(
                    glm::dvec3(matrix * glm::dvec4(pos[3 * size_t(i)], pos[3 * size_t(i) + 1],
                                                   pos[3 * size_t(i) + 2], 1.0)));
            for (uint32_t t : tris) outTriangles.push_back(base + t);
            if (!first) continue;
            primitives_.push_back({meshIndex, p, base, n});
            for (uint32_t i = 0; i < n; ++i) mesh_.space.push_back(space);
            const Json* normal = attributes->find("NORMAL");
            if (normal && allNormals) {
                std::vector<double> nv =
                    readAccessor(at(field("accessors"), normal, "accessor"), 3, false);
                if (nv.size() != pos.size()) fail("NORMAL and POSITION counts differ");
                for (uint32_t i = 0; i < n; ++i)
                    mesh_.normals.push_back(normalMatrix * glm::dvec3(nv[3 * size_t(i)],
                                                                      nv[3 * size_t(i) + 1],
                                                                      nv[3 * size_t(i) + 2]));
            } else {
                allNormals = false;
            }
        }
    }
    skippedPrimitives_ = skippedPrimitives;
    if (!allNormals && !mesh_.normals.empty())
        readNotes_.push_back(
            "some primitives have no NORMAL: the area-weighted normals are "
            "used for every vertex");
    if (!allNormals) mesh_.normals.clear();
    keepUsableNormals();
    size_t unplaced = 0;
    for (bool b : baked) unplaced += !b;
    if (unplaced)
        readNotes_.push_back(std::to_string(unplaced) +
                             " mesh(es) are placed by no node of the default scene: not baked "
                             "and not occluding");
    if (repeated)
        readNotes_.push_back(std::to_string(repeated) +
                             " further placement(s) of meshes that several nodes use occlude "
                             "but are not baked: a mesh holds its first placement's values");
    if (mesh_.positions.empty()) fail("no triangle primitives in the default scene");
}

void appendFloats(std::string& bin, const std::vector<float>& values) {
    const size_t at = bin.size();
    bin.resize(at + 4 * values.size());
    std::memcpy(&bin[at], values.data(), 4 * values.size());
}

void GltfDocument::write(const std::string& path, const std::vector<VertexBake>& values,
                         const BakeOutputs& outputs, std::vector<std::string>& notes) const {
    Json doc = doc_;
    std::string extension = fs::path(path).extension().string();
    for (char& c : extension) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    const bool toGlb = extension == ".glb";
    if (toGlb != binary_)
        throw std::runtime_error("a " + std::string(binary_ ? ".glb" : ".gltf") +
                                 " is written as " + (binary_ ? ".glb" : ".gltf"));
    std::string bin = binary_ ? bin_ : std::string();
    while (bin.size() % 4) bin += '\0';
    const size_t newBuffer = binary_ ? 0 : (doc.find("buffers") ? doc["buffers"].items.size() : 0);
    if (binary_ && !doc.find("buffers")) doc["buffers"] = Json::array();
    if (binary_ && doc["buffers"].items.empty()) doc["buffers"].items.push_back(Json::object());
    if (binary_ && doc["buffers"].items[0].find("uri"))
        throw std::runtime_error(path_ +
                                 ": the glb's first buffer has a uri (no binary chunk to extend)");
    Json& views = doc["bufferViews"];
    if (!views.isArray()) views = Json::array();
    Json& accessors = doc["accessors"];
    auto addAccessor = [&](const std::vector<float>& data, const char* type) {
        Json view = Json::object();
        view["buffer"] = Json::number(int64_t(newBuffer));
        view["byteOffset"] = Json::number(int64_t(bin.size()));
        view["byteLength"] = Json::number(int64_t(4 * data.size()));
        views.items.push_back(view);
        appendFloats(bin, data);
        Json a = Json::object();
        a["bufferView"] = Json::number(int64_t(views.items.size() - 1));
        a["componentType"] = Json::number(int64_t(5126));
        a["count"] = Json::number(int64_t(data.size() / (std::strcmp(type, "VEC3") == 0 ? 3 : 1)));
        a["type"] = Json::string(type);
        accessors.items.push_back(a);
        return Json::number(int64_t(accessors.items.size() - 1));
    };
    size_t keptColours = 0;
    for (const Primitive& p : primitives_) {
        Json& attributes =
            doc["meshes"].items[p.mesh]["primitives"].items[p.primitive]["attributes"];
        for (const char* name : {"_AO", "_BENT_NORMAL"})
            if (attributes.find(name))
                throw std::runtime_error(path_ + ": a primitive already has the attribute " +
                                         std::string(name) + " (baked before?)");
        std::vector<float> ao, colour, bent;
        for (uint32_t i = 0; i < p.vertexCount; ++i) {
            const VertexBake& b = values[p.firstVertex + i];
            ao.push_back(static_cast<float>(b.ao));
            colour.insert(colour.end(), 3, static_cast<float>(b.ao));
            const glm::dvec3 n = toObjectDirection(mesh_, p.firstVertex + i, b.bentNormal);
            bent.insert(bent.end(), {float(n.x), float(n.y), float(n.z)});
        }
        if (outputs.colour) {
            if (attributes.find("COLOR_0"))
                ++keptColours;
            else
                attributes["COLOR_0"] = addAccessor(colour, "VEC3");
        }
        if (outputs.aoFloat) attributes["_AO"] = addAccessor(ao, "SCALAR");
        if (outputs.bentNormal) attributes["_BENT_NORMAL"] = addAccessor(bent, "VEC3");
        for (int k = 0; k < outputs.shOrder * outputs.shOrder; ++k) {
            std::vector<float> sh;
            for (uint32_t i = 0; i < p.vertexCount; ++i) {
                const VertexBake& b = values[p.firstVertex + i];
                sh.push_back(k < int(b.transfer.size()) ? float(b.transfer[k]) : 0.0f);
            }
            attributes["_SH_" + std::to_string(k)] = addAccessor(sh, "SCALAR");
        }
    }
    if (skippedPrimitives_)
        notes.push_back(std::to_string(skippedPrimitives_) +
                        " primitive(s) are points or lines (or have no positions): not baked");
    if (keptColours)
        notes.push_back(std::to_string(keptColours) +
                        " primitive(s) have COLOR_0 of their own: kept, "
                        "with ambient occlusion in _AO");
    if (Json* asset = doc.find("asset"); asset && asset->isObject()) {
        (*asset)["generator"] =
            Json::string("pbrt-bake (ambient occlusion: " + outputs.weighting + "-weighted)");
    }
    // Relative URIs of the input resolve from the output's directory.
    const fs::path inDir = fs::absolute(fs::path(path_)).parent_path();
    const fs::path outDir = fs::absolute(fs::path(path)).parent_path();
    auto rebase = [&](Json& owner) {
        Json* uri = owner.find("uri");
        if (!uri || !isRelativeFileUri(uri->text) || inDir == outDir) return;
        const fs::path target = inDir / percentDecode(uri->text);
        uri->text = percentEncode(fs::relative(target, outDir).generic_string());
    };
    if (Json* b = doc.find("buffers"))
        for (Json& x : b->items) rebase(x);
    if (Json* im = doc.find("images"))
        for (Json& x : im->items) rebase(x);

    if (binary_) {
        doc["buffers"].items[0]["byteLength"] = Json::number(int64_t(bin.size()));
        std::string json = writeJson(doc);
        while (json.size() % 4) json += ' ';
        std::string out;
        putU32(out, kGlbMagic);
        putU32(out, 2);
        putU32(out, static_cast<uint32_t>(12 + 8 + json.size() + 8 + bin.size()));
        putU32(out, static_cast<uint32_t>(json.size()));
        putU32(out, kChunkJson);
        out += json;
        putU32(out, static_cast<uint32_t>(bin.size()));
        putU32(out, kChunkBin);
        out += bin;
        writeWholeFile(path, out);
    } else {
        const std::string binName = fs::path(path).stem().string() + ".bin";
        Json buffer = Json::object();
        buffer["uri"] = Json::string(percentEncode(binName));
        buffer["byteLength"] = Json::number(int64_t(bin.size()));
        if (!doc.find("buffers")) doc["buffers"] = Json::array();
        doc["buffers"].items.push_back(buffer);
        const std::string binPath = (outDir / binName).string();
        for (const Json& b : field("buffers").items)
            if (const Json* u = b.find("uri");
                u && isRelativeFileUri(u->text) &&
                fs::absolute(inDir / percentDecode(u->text)) == fs::absolute(binPath))
                throw std::runtime_error("the output's buffer " + binPath +
                                         " would replace one the input uses: choose another name");
        writeWholeFile(binPath, bin);
        writeWholeFile(path, writeJson(doc));
    }
}

}  // namespace

std::unique_ptr<MeshDocument> openGltf(const std::string& path) {
    return std::make_unique<GltfDocument>(path);
}

}  // namespace pbrt::bake
