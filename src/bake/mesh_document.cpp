#include "bake/mesh_document.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include <glm/geometric.hpp>

#include "core/image/image_io.h"

namespace pbrt::bake {

std::unique_ptr<MeshDocument> openMeshDocument(const std::string& path) {
    std::string ext = std::filesystem::path(path).extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    if (ext == ".ply") return openPly(path);
    if (ext == ".obj") return openObj(path);
    if (ext == ".gltf" || ext == ".glb") return openGltf(path);
    throw std::runtime_error(path +
                             ": pbrt-bake reads .ply, .obj, .gltf and .glb files (other "
                             "formats assimp reads render in scenes through Shape \"meshfile\"; "
                             "convert them to one of these to bake)");
}

std::string readWholeFile(const std::string& path) {
    std::error_code ec;
    if (std::filesystem::is_directory(path, ec))
        throw std::runtime_error(path + ": is a directory");
    std::ifstream in(path, std::ios::binary);
    if (!in) throw std::runtime_error(path + ": cannot open");
    std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (in.bad()) throw std::runtime_error(path + ": cannot read");
    return bytes;
}

void writeWholeFile(const std::string& path, const std::string& bytes) {
    writeFileAtomically(path, bytes);
}

void MeshDocument::keepUsableNormals() {
    for (size_t v = 0; v < mesh_.normals.size(); ++v) {
        const glm::dvec3& n = mesh_.normals[v];
        if (!(std::isfinite(n.x) && std::isfinite(n.y) && std::isfinite(n.z)) ||
            n == glm::dvec3(0.0)) {
            readNotes_.push_back("the normal of vertex " + std::to_string(v) +
                                 " is zero or not finite: the area-weighted normals are used "
                                 "for every vertex instead of the file's");
            mesh_.normals.clear();
            return;
        }
    }
}

glm::dvec3 toObjectDirection(const BakeMesh& mesh, size_t vertex, const glm::dvec3& d) {
    if (d == glm::dvec3(0.0)) return d;
    glm::dvec3 out = d;
    if (!mesh.space.empty()) out = mesh.toObject[mesh.space[vertex]] * d;
    const double length = glm::length(out);
    return length > 0 ? out / length : glm::dvec3(0.0);
}

}  // namespace pbrt::bake
