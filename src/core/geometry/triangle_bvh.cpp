#include "core/geometry/triangle_bvh.h"

#include <algorithm>
#include <limits>
#include <numeric>
#include <stdexcept>

#include <glm/common.hpp>

namespace pbrt {

namespace {
constexpr uint32_t kLeafSize = 4;
}

TriangleBvh::TriangleBvh(const std::vector<glm::vec3>& positions) {
    if (positions.size() / 3 > std::numeric_limits<uint32_t>::max())
        throw std::length_error("more than 2^32 - 1 triangles in one hierarchy");
    const uint32_t n = static_cast<uint32_t>(positions.size() / 3);
    std::vector<glm::vec3> centroids(n), lower(n), upper(n);
    for (uint32_t k = 0; k < n; ++k) {
        const size_t first = 3 * static_cast<size_t>(k);
        const glm::vec3 &a = positions[first], &b = positions[first + 1], &c = positions[first + 2];
        lower[k] = glm::min(a, glm::min(b, c));
        upper[k] = glm::max(a, glm::max(b, c));
        centroids[k] = (lower[k] + upper[k]) * 0.5f;
    }
    triangles_.resize(n);
    std::iota(triangles_.begin(), triangles_.end(), 0u);
    nodes_.reserve(n > 0 ? 2 * (n / kLeafSize + 1) : 1);
    if (n > 0) build(0, n, centroids, lower, upper);
}

uint32_t TriangleBvh::build(uint32_t begin, uint32_t end, const std::vector<glm::vec3>& centroids,
                            const std::vector<glm::vec3>& lower,
                            const std::vector<glm::vec3>& upper) {
    const uint32_t index = static_cast<uint32_t>(nodes_.size());
    nodes_.emplace_back();
    glm::vec3 lo(3e38f), hi(-3e38f), clo(3e38f), chi(-3e38f);
    for (uint32_t k = begin; k < end; ++k) {
        const uint32_t t = triangles_[k];
        lo = glm::min(lo, lower[t]);
        hi = glm::max(hi, upper[t]);
        clo = glm::min(clo, centroids[t]);
        chi = glm::max(chi, centroids[t]);
    }
    nodes_[index].lower = lo;
    nodes_[index].upper = hi;
    const glm::vec3 extent = chi - clo;
    const int axis = extent.x >= extent.y && extent.x >= extent.z ? 0
                     : extent.y >= extent.z                       ? 1
                                                                  : 2;
    if (end - begin <= kLeafSize || extent[axis] == 0) {
        nodes_[index].first = begin;
        nodes_[index].count = end - begin;
        return index;
    }
    // Median split on the longest centroid axis.
    const uint32_t middle = begin + (end - begin) / 2;
    std::nth_element(
        triangles_.begin() + begin, triangles_.begin() + middle, triangles_.begin() + end,
        [&](uint32_t a, uint32_t b) { return centroids[a][axis] < centroids[b][axis]; });
    const uint32_t left = build(begin, middle, centroids, lower, upper);
    const uint32_t right = build(middle, end, centroids, lower, upper);
    nodes_[index].first = left;
    nodes_[index].right = right;
    nodes_[index].count = 0;
    return index;
}

void TriangleBvh::query(const Vec3& eye, const Vec3* normals, int planeCount,
                        std::vector<uint32_t>& out) const {
    any(
        [&](const glm::vec3& lower, const glm::vec3& upper) {
            for (int p = 0; p < planeCount; ++p) {
                // The box corner farthest along the normal: if even it is behind, all are.
                const Vec3& n = normals[p];
                const Vec3 far(n.x >= 0 ? upper.x : lower.x, n.y >= 0 ? upper.y : lower.y,
                               n.z >= 0 ? upper.z : lower.z);
                if (n.x * (far.x - eye.x) + n.y * (far.y - eye.y) + n.z * (far.z - eye.z) < 0)
                    return false;
            }
            return true;
        },
        [&](uint32_t t) {
            out.push_back(t);
            return false;
        });
}

void TriangleBvh::overlapping(const Vec3& lower, const Vec3& upper,
                              std::vector<uint32_t>& out) const {
    any(
        [&](const glm::vec3& nodeLower, const glm::vec3& nodeUpper) {
            return !(nodeLower.x > upper.x || nodeLower.y > upper.y || nodeLower.z > upper.z ||
                     nodeUpper.x < lower.x || nodeUpper.y < lower.y || nodeUpper.z < lower.z);
        },
        [&](uint32_t t) {
            out.push_back(t);
            return false;
        });
}

}  // namespace pbrt
