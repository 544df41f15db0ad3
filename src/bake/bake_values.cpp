#include "bake/bake_values.h"

#include <cmath>
#include <map>
#include <memory>
#include <mutex>
#include <stdexcept>

#include <glm/geometric.hpp>

#include "core/hemicube/hemicube.h"
#include "core/vismap/vismap_runs.h"
#include "core/vismap/vismap_stats.h"
#include "prt/transfer.h"

namespace pbrt::bake {

namespace {

// Per resolution: the cosine weight times the unit texel-centre direction in the local frame,
// per face (zero below the horizon); and the fraction tables, held so that every vertex of a
// bake reuses them.
struct BentTable {
    std::vector<glm::dvec3> weighted[5];
    // Row j of a face: R + 1 prefix sums of `weighted` (binary maps sum runs of open texels).
    std::vector<glm::dvec3> rows[5];
    std::shared_ptr<const FractionTables> fractions;
};

std::shared_ptr<const BentTable> bentTable(int R) {
    static std::mutex mutex;
    static std::map<int, std::shared_ptr<const BentTable>> cache;
    std::lock_guard<std::mutex> lock(mutex);
    auto& slot = cache[R];
    if (!slot) {
        auto t = std::make_shared<BentTable>();
        t->fractions = sharedFractionTables(R);
        std::shared_ptr<const HemicubeWeights> w = sharedHemicubeWeights(R);
        for (int f = 0; f < 5; ++f) {
            const CubeFace face = static_cast<CubeFace>(f);
            t->weighted[f].assign(static_cast<size_t>(R) * R, glm::dvec3(0.0));
            const TexelRange above = localTexelRange(face, R);
            for (int j = above.j0; j < above.j1; ++j)
                for (int i = above.i0; i < above.i1; ++i)
                    t->weighted[f][static_cast<size_t>(j) * R + i] =
                        w->cosineWeight(face, i, j) *
                        glm::normalize(texelCenterDirection(face, i, j, R));
            t->rows[f].assign(static_cast<size_t>(R) * (R + 1), glm::dvec3(0.0));
            for (int j = 0; j < R; ++j)
                for (int i = 0; i < R; ++i)
                    t->rows[f][static_cast<size_t>(j) * (R + 1) + i + 1] =
                        t->rows[f][static_cast<size_t>(j) * (R + 1) + i] +
                        t->weighted[f][static_cast<size_t>(j) * R + i];
        }
        slot = t;
    }
    return slot;
}

// The bent normal from the local-frame sum, and the transfer vector (from the decoded map).
void finish(VertexBake& out, const VismapHeader& h, const glm::dvec3& local, const Vismap& map,
            int shOrder) {
    const std::optional<HemicubeFrame> frame =
        HemicubeFrame::fromViewOrNormal(h.position, h.view, h.up);
    if (!frame) throw std::invalid_argument("the map's frame cannot be built");
    const glm::dvec3 world = frame->toWorld(local);
    const double length = glm::length(world);
    if (length > 0 && std::isfinite(length)) out.bentNormal = world / length;
    if (shOrder > 0) out.transfer = prt::shTransferFromVismap(map, shOrder);
}

}  // namespace

VertexBake bakeVertex(const Vismap& map, AoWeighting weighting, int shOrder) {
    const VismapHeader& h = map.header;
    if (h.frameType != VismapFrameType::Local)
        throw std::invalid_argument("a bake needs local (hemicube) maps, not " +
                                    vismapFrameTypeName(h.frameType) + " ones");
    const int R = static_cast<int>(h.width);
    if (R > kMaxBakeResolution)
        throw std::invalid_argument("a bake takes hemicubes up to " +
                                    std::to_string(kMaxBakeResolution) + " texels a side, not " +
                                    std::to_string(R));
    std::shared_ptr<const BentTable> table = bentTable(R);
    VertexBake out;
    // A coverage map's header holds the exact fractions (exact_visibility); its texels' sum
    // would take each texel's cosine as constant over the covered part.
    const VisibleFractions fractions = recordedOrSummedFractions(map);
    out.ao = weighting == AoWeighting::Cosine ? fractions.cosineWeighted : fractions.visible;
    out.ao = std::min(1.0, std::max(0.0, out.ao));

    const bool coverage = h.texelEncoding == VismapTexelEncoding::CoverageFloat;
    glm::dvec3 local(0.0);
    const size_t stride = static_cast<size_t>(R) + 1;
    for (int f = 0; f < 5; ++f) {
        if (coverage) {
            const glm::dvec3* weighted = table->weighted[f].data();
            const float* c = map.coverage[f].data();
            for (size_t k = 0; k < static_cast<size_t>(R) * R; ++k)
                if (c[k] != 0) local += static_cast<double>(c[k]) * weighted[k];
        } else {
            // The pieces a file's stream gives (bakeVertexFile): the same sum either way.
            const glm::dvec3* rows = table->rows[f].data();
            forEachOpenRowPiece(map.faces[f].data(), R, f, [&](size_t j, size_t i0, size_t i1) {
                local += rows[j * stride + i1] - rows[j * stride + i0];
            });
        }
    }
    finish(out, h, local, map, shOrder);
    return out;
}

VertexBake bakeVertexFile(const std::string& bytes, const std::string& name, AoWeighting weighting,
                          int shOrder) {
    const VismapFileInfo info = inspectVismap(bytes, name);
    const VismapHeader& h = info.header;
    if (h.frameType != VismapFrameType::Local || shOrder > 0 ||
        h.texelEncoding == VismapTexelEncoding::CoverageFloat || h.width > kMaxBakeResolution)
        return bakeVertex(decodeVismap(bytes, name), weighting, shOrder);
    const int R = static_cast<int>(h.width);
    std::shared_ptr<const BentTable> table = bentTable(R);
    const VismapSummary summary = summarizeVismap(bytes, info, name);  // checks the streams
    VertexBake out;
    out.ao = weighting == AoWeighting::Cosine ? summary.fractions.cosineWeighted
                                              : summary.fractions.visible;
    out.ao = std::min(1.0, std::max(0.0, out.ao));
    glm::dvec3 local(0.0);
    const size_t stride = static_cast<size_t>(R) + 1;
    for (int f = 0; f < 5; ++f) {
        const glm::dvec3* rows = table->rows[f].data();
        forEachOpenRowPiece(reinterpret_cast<const uint8_t*>(bytes.data()) + info.faceOffsets[f],
                            info.faceBytes[f], R, f, [&](size_t j, size_t i0, size_t i1) {
                                local += rows[j * stride + i1] - rows[j * stride + i0];
                            });
    }
    finish(out, h, local, Vismap(), 0);
    return out;
}

}  // namespace pbrt::bake
