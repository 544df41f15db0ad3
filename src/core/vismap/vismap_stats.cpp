#include "core/vismap/vismap_stats.h"

#include <array>
#include <cmath>
#include <map>
#include <mutex>

#include <glm/geometric.hpp>

#include "core/hemicube/hemicube.h"
#include "core/vismap/vismap_runs.h"

namespace pbrt {

// Per-row prefix sums of the local texel weights, so that a run of open texels costs one
// subtraction per row it touches instead of one addition per texel.
struct FractionTables {
    int resolution = 0;
    std::shared_ptr<const HemicubeWeights> weights;
    // Row j of a face: R + 1 sums, entry i the sum of texels 0 .. i-1 of the row.
    std::vector<double> solidRows;                  // the same on every face
    std::array<std::vector<double>, 5> cosineRows;  // +X -X +Y -Y +Z (0 below the horizon)
    bool summedByRuns() const { return !solidRows.empty(); }
};

namespace {

// Binary local maps up to this resolution are summed run by run; the tables take 6 R (R + 1)
// doubles (48 MiB at 1024). Larger ones are summed texel by texel.
constexpr int kRunTablesMaxResolution = 1024;

std::vector<double> rowPrefixes(const std::vector<double>& texels, int R) {
    std::vector<double> rows(static_cast<size_t>(R) * (R + 1));
    for (int j = 0; j < R; ++j) {
        double* row = &rows[static_cast<size_t>(j) * (R + 1)];
        const double* w = &texels[static_cast<size_t>(j) * R];
        row[0] = 0;
        for (int i = 0; i < R; ++i) row[i + 1] = row[i] + w[i];
    }
    return rows;
}

std::shared_ptr<FractionTables> buildFractionTables(int R) {
    auto t = std::make_shared<FractionTables>();
    t->resolution = R;
    t->weights = sharedHemicubeWeights(R);
    if (R > kRunTablesMaxResolution) return t;
    t->solidRows = rowPrefixes(t->weights->solidAngles(CubeFace::PosZ), R);
    for (int f = 0; f < 5; ++f)
        t->cosineRows[f] = rowPrefixes(t->weights->cosineWeights(*cubeFaceFromIndex(f)), R);
    return t;
}

// Adds one face's weights of a binary local file's stream to solid and cosine; false where the
// stream is not valid or opens a texel below the horizon (forEachOpenRowPiece).
bool sumFaceStream(const uint8_t* data, size_t size, const FractionTables& t, int f, double& solid,
                   double& cosine) {
    const size_t stride = static_cast<size_t>(t.resolution) + 1;
    const double* solidRows = t.solidRows.data();
    const double* cosineRows = t.cosineRows[f].data();
    return forEachOpenRowPiece(data, size, t.resolution, f, [&](size_t j, size_t i0, size_t i1) {
        solid += solidRows[j * stride + i1] - solidRows[j * stride + i0];
        cosine += cosineRows[j * stride + i1] - cosineRows[j * stride + i0];
    });
}

// Integral of the unit direction over the spherical quadrilateral with (unit) corners a, b, c,
// d, counter-clockwise seen from outside: half the sum over edges of the edge's angle times its
// unit normal (Arvo 1995). Its dot product with an axis is the exact cosine integral wherever
// the cosine does not change sign inside the quad.
glm::dvec3 directionIntegral(const glm::dvec3 corners[4]) {
    glm::dvec3 sum(0.0);
    for (int e = 0; e < 4; ++e) {
        const glm::dvec3& u = corners[e];
        const glm::dvec3& v = corners[(e + 1) % 4];
        glm::dvec3 n = glm::cross(u, v);
        double length = glm::length(n);
        if (length == 0) continue;
        double angle = std::atan2(length, glm::dot(u, v));
        sum += (angle / length) * n;
    }
    return 0.5 * sum;
}

// Clamped cosine integral of one texel of a global cube map about unit axis `axis`: exact where
// the texel lies on one side of the plane normal to the axis; where it straddles it, the texel
// is split into 8 x 8 sub-texels, each treated the same way (their error is second order in the
// sub-texel size, and only a thin band of texels straddles the plane).
double clampedCosine(CubeFace face, double s0, double t0, double s1, double t1,
                     const glm::dvec3& axis, int depth) {
    glm::dvec3 c[4] = {cubeFaceDirection(face, s0, t0), cubeFaceDirection(face, s1, t0),
                       cubeFaceDirection(face, s1, t1), cubeFaceDirection(face, s0, t1)};
    int positive = 0;
    for (glm::dvec3& v : c) {
        v = glm::normalize(v);
        positive += glm::dot(v, axis) > 0;
    }
    glm::dvec3 integral = directionIntegral(c);
    double value = glm::dot(integral, axis);
    // Corner order from the face's (s, t) may wind either way; the solid angle sign tells.
    glm::dvec3 centre = glm::normalize(cubeFaceDirection(face, (s0 + s1) / 2, (t0 + t1) / 2));
    if (glm::dot(integral, centre) < 0) value = -value;
    if (positive == 4) return value;
    if (positive == 0) return 0;
    if (depth == 0) return std::max(0.0, value);
    constexpr int kSplit = 8;
    double sum = 0;
    for (int j = 0; j < kSplit; ++j)
        for (int i = 0; i < kSplit; ++i)
            sum += clampedCosine(face, s0 + (s1 - s0) * i / kSplit, t0 + (t1 - t0) * j / kSplit,
                                 s0 + (s1 - s0) * (i + 1) / kSplit,
                                 t0 + (t1 - t0) * (j + 1) / kSplit, axis, depth - 1);
    return sum;
}

VisibleFractions localFractions(const Vismap& map) {
    const int R = static_cast<int>(map.header.width);
    const bool coverage = map.header.texelEncoding == VismapTexelEncoding::CoverageFloat;
    std::shared_ptr<const FractionTables> tables = sharedFractionTables(R);
    const HemicubeWeights* w = tables->weights.get();
    const bool byRuns = tables->summedByRuns();
    double solid = 0, cosine = 0;
    // Only the above-horizon texels carry weight, in the order of the face arrays. Runs of open
    // texels (1, or coverage exactly 1) within a row are summed from the row prefixes, in the
    // order a file's runs are (summarizeVismap): a map gives the same value read from its file
    // or built in memory, and a coverage map of 0s and 1s the binary map's.
    for (int f = 0; f < static_cast<int>(map.header.faceCount); ++f) {
        const CubeFace face = *cubeFaceFromIndex(f);
        const TexelRange range = localTexelRange(face, R);
        const double* solidAngles = w->solidAngles(face).data();
        const double* cosines = w->cosineWeights(face).data();
        const uint8_t* bits = map.faces[f].data();
        const float* values = coverage ? map.coverage[f].data() : nullptr;
        auto open = [&](size_t k) { return coverage ? values[k] == 1.0f : bits[k] != 0; };
        for (int j = range.j0; j < range.j1; ++j) {
            const size_t row = static_cast<size_t>(j) * R;
            for (int i = range.i0; i < range.i1;) {
                const size_t k = row + i;
                if (byRuns && open(k)) {
                    int e = i + 1;
                    while (e < range.i1 && open(row + e)) ++e;
                    const size_t prefix = static_cast<size_t>(j) * (R + 1);
                    solid += tables->solidRows[prefix + e] - tables->solidRows[prefix + i];
                    cosine += tables->cosineRows[f][prefix + e] - tables->cosineRows[f][prefix + i];
                    i = e;
                    continue;
                }
                const double v = coverage ? static_cast<double>(values[k]) : (bits[k] ? 1.0 : 0.0);
                if (v != 0) {
                    solid += v * solidAngles[k];
                    cosine += v * cosines[k];
                }
                ++i;
            }
        }
    }
    return {solid / (2 * M_PI), cosine};
}

VisibleFractions globalFractions(const Vismap& map) {
    const int R = static_cast<int>(map.header.width);
    std::shared_ptr<const HemicubeWeights> w = sharedHemicubeWeights(R);
    glm::dvec3 axis = glm::normalize(map.header.view);
    double solid = 0, cosine = 0;
    for (int f = 0; f < kCubeFaceCount; ++f) {
        CubeFace face = *cubeFaceFromIndex(f);
        for (int j = 0; j < R; ++j)
            for (int i = 0; i < R; ++i) {
                const double v = vismapTexelValue(map, f, size_t(j) * R + i);
                if (v != 0) {
                    solid += v * w->solidAngle(face, i, j);
                    cosine += v * clampedCosine(face, double(i) / R, double(j) / R,
                                                double(i + 1) / R, double(j + 1) / R, axis, 2);
                }
            }
    }
    return {solid / (4 * M_PI), cosine / M_PI};
}

// Hemisphere images: pixel (x, y) spans theta in [pi/2 y/H, pi/2 (y+1)/H], phi in
// [2 pi x/W, 2 pi (x+1)/W]; its solid angle is (cos theta0 - cos theta1) dphi and its cosine
// integral about the pole (sin^2 theta1 - sin^2 theta0) dphi / 2, both exact.
VisibleFractions imageFractions(const Vismap& map) {
    const uint32_t W = map.header.width, H = map.header.height;
    const double dphi = 2 * M_PI / W;
    double solid = 0, cosine = 0;
    for (uint32_t y = 0; y < H; ++y) {
        double t0 = (M_PI / 2) * y / H, t1 = (M_PI / 2) * (y + 1) / H;
        double rowSolid = (std::cos(t0) - std::cos(t1)) * dphi;
        double s0 = std::sin(t0), s1 = std::sin(t1);
        double rowCosine = 0.5 * (s1 * s1 - s0 * s0) * dphi;
        double visible = 0;  // a count of texels for a binary map: exact
        for (uint32_t x = 0; x < W; ++x) visible += vismapTexelValue(map, 0, size_t(y) * W + x);
        solid += visible * rowSolid;
        cosine += visible * rowCosine;
    }
    return {solid / (2 * M_PI), cosine / M_PI};
}

}  // namespace

std::shared_ptr<const FractionTables> sharedFractionTables(int resolution) {
    static std::mutex mutex;
    static std::map<int, std::weak_ptr<const FractionTables>> cache;
    std::lock_guard<std::mutex> lock(mutex);
    std::weak_ptr<const FractionTables>& slot = cache[resolution];
    std::shared_ptr<const FractionTables> tables = slot.lock();
    if (!tables) {
        tables = buildFractionTables(resolution);
        slot = tables;
    }
    return tables;
}

int64_t fractionalTexels(const Vismap& map) {
    int64_t n = 0;
    for (const std::vector<float>& face : map.coverage)
        for (float c : face) n += c > 0 && c < 1;
    return n;
}

VismapSummary summarizeVismap(const std::string& bytes, const std::string& name) {
    return summarizeVismap(bytes, inspectVismap(bytes, name), name);
}

VismapSummary summarizeVismap(const std::string& bytes, const VismapFileInfo& info,
                              const std::string& name) {
    const VismapHeader& h = info.header;
    if (h.frameType == VismapFrameType::Local &&
        h.texelEncoding != VismapTexelEncoding::CoverageFloat) {
        std::shared_ptr<const FractionTables> tables = sharedFractionTables(int(h.width));
        if (tables->summedByRuns()) {
            double solid = 0, cosine = 0;
            bool valid = true;
            for (int f = 0; f < 5 && valid; ++f)
                valid = sumFaceStream(
                    reinterpret_cast<const uint8_t*>(bytes.data()) + info.faceOffsets[f],
                    info.faceBytes[f], *tables, f, solid, cosine);
            if (valid) return {h, {solid / (2 * M_PI), cosine}, 0};
            // The decoder throws its message here; should it accept the map after all, the
            // texel-by-texel path below gives the fractions.
        }
    }
    const Vismap map = decodeVismap(bytes, name);
    return {h, visibleFractions(map), fractionalTexels(map)};
}

VisibleFractions visibleFractions(const Vismap& map) {
    switch (map.header.frameType) {
        case VismapFrameType::Local:
            return localFractions(map);
        case VismapFrameType::Global:
            return globalFractions(map);
        case VismapFrameType::Image:
            return imageFractions(map);
    }
    return {};
}

VisibleFractions recordedOrSummedFractions(const Vismap& map) {
    const VismapHeader& h = map.header;
    if (h.texelEncoding == VismapTexelEncoding::CoverageFloat && std::isfinite(h.exactVisible) &&
        std::isfinite(h.exactCosineWeighted))
        return {h.exactVisible, h.exactCosineWeighted};
    return visibleFractions(map);
}

}  // namespace pbrt
