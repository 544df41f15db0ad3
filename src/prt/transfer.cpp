#include "prt/transfer.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include <glm/geometric.hpp>

#include "core/hemicube/hemicube.h"
#include "prt/haar.h"
#include "prt/sh.h"

namespace pbrt::prt {

namespace {

void checkCubeMap(const Vismap& map, VismapFrameType type, const char* what) {
    const VismapHeader& h = map.header;
    const uint32_t faces = vismapFaceCount(type);
    if (h.frameType != type)
        throw std::invalid_argument(std::string(what) + " needs a " + vismapFrameTypeName(type) +
                                    " vismap, not a " + vismapFrameTypeName(h.frameType) + " one");
    if (h.width != h.height || h.width == 0)
        throw std::invalid_argument(std::string(what) + ": faces are " + std::to_string(h.width) +
                                    " x " + std::to_string(h.height) + ", not square");
    const size_t perFace = static_cast<size_t>(h.width) * h.height;
    if (map.faces.size() != faces)
        throw std::invalid_argument(std::string(what) + ": the map has " +
                                    std::to_string(map.faces.size()) + " faces, not " +
                                    std::to_string(faces));
    for (const auto& face : map.faces)
        if (face.size() != perFace)
            throw std::invalid_argument(std::string(what) + ": a face has " +
                                        std::to_string(face.size()) + " texels, not " +
                                        std::to_string(perFace));
}

}  // namespace

std::vector<double> shTransferFromVismap(const Vismap& map, int order) {
    const int count = shCoefficientCount(order);
    checkCubeMap(map, VismapFrameType::Local, "SH transfer");
    const int r = static_cast<int>(map.header.width);
    std::string why;
    std::optional<HemicubeFrame> frame =
        HemicubeFrame::fromViewOrNormal(map.header.position, map.header.view, map.header.up, &why);
    if (!frame) throw std::invalid_argument("SH transfer: the map's frame: " + why);
    std::shared_ptr<const HemicubeWeights> weights = sharedHemicubeWeights(r);

    std::vector<double> transfer(count, 0.0), y(count);
    for (int f = 0; f < kLocalFaceCount; ++f) {
        const CubeFace face = *cubeFaceFromIndex(f);
        const TexelRange range = localTexelRange(face, r);
        const std::vector<double>& cosine = weights->cosineWeights(face);
        for (int j = range.j0; j < range.j1; ++j)
            for (int i = range.i0; i < range.i1; ++i) {
                const size_t t = static_cast<size_t>(texelIndex(i, j, r));
                // 0 or 1, or a coverage map's visible fraction of the texel.
                const double visible = vismapTexelValue(map, f, t);
                if (visible == 0) continue;
                shEvaluate(order, frame->texelDirection(face, i, j, r), y.data());
                const double w = visible * cosine[t];
                for (int k = 0; k < count; ++k) transfer[k] += w * y[k];
            }
    }
    return transfer;
}

std::vector<double> haarTransferFromVismap(const Vismap& map, const glm::dvec3& normal) {
    checkCubeMap(map, VismapFrameType::Global, "Haar transfer");
    const int r = static_cast<int>(map.header.width);
    if (!isPowerOfTwo(r))
        throw std::invalid_argument("Haar transfer: the cube map's resolution " +
                                    std::to_string(r) +
                                    " is not a power of two (the Haar transform halves each face "
                                    "down to one texel)");
    const double length = glm::length(normal);
    if (!(length > 0) || !std::isfinite(length))
        throw std::invalid_argument("Haar transfer: the normal is zero or not finite");
    const glm::dvec3 n = normal / length;
    // The shared table needs an even resolution; R = 1 uses the closed form directly.
    std::shared_ptr<const HemicubeWeights> weights;
    if (r >= 2) weights = sharedHemicubeWeights(r);
    const size_t perFace = static_cast<size_t>(r) * r;
    std::vector<double> transfer(kCubeFaceCount * perFace, 0.0);
    for (int f = 0; f < kCubeFaceCount; ++f) {
        const CubeFace face = *cubeFaceFromIndex(f);
        double* block = transfer.data() + f * perFace;
        for (int j = 0; j < r; ++j)
            for (int i = 0; i < r; ++i) {
                const size_t t = static_cast<size_t>(texelIndex(i, j, r));
                const double visible = vismapTexelValue(map, f, t);
                if (visible == 0) continue;
                const glm::dvec3 d = glm::normalize(texelCenterDirection(face, i, j, r));
                const double cosine = glm::dot(n, d);
                if (!(cosine > 0)) continue;
                const double solid =
                    weights ? weights->solidAngle(face, i, j) : texelSolidAngle(i, j, r);
                block[t] = visible * cosine * solid / M_PI;
            }
        haar2D(block, r);
    }
    return transfer;
}

}  // namespace pbrt::prt
