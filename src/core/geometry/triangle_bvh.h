// A bounding volume hierarchy over triangles for the queries that are not rays: every triangle
// that may lie inside a convex cone of directions from an eye (a cube face's frustum, cut by the
// horizon: beam tracing in exact_visibility), and every triangle whose box meets a box (which
// frames lie on a surface: core/geometry/surface_offset.h). The Accelerator plugins answer rays
// only.
#pragma once

#include <cstdint>
#include <vector>

#include <glm/vec3.hpp>

#include "core/geometry/transform.h"

namespace pbrt {

class TriangleBvh {
  public:
    TriangleBvh() = default;
    // Triangle k is (positions[3k], positions[3k+1], positions[3k+2]).
    explicit TriangleBvh(const std::vector<glm::vec3>& positions);

    // Appends to `out` every triangle whose bounding box reaches into all half-spaces
    // dot(normals[p], x - eye) >= 0 (a superset of the triangles that meet the cone).
    void query(const Vec3& eye, const Vec3* normals, int planeCount,
               std::vector<uint32_t>& out) const;

    // Appends to `out` every triangle whose bounding box meets the box [lower, upper].
    void overlapping(const Vec3& lower, const Vec3& upper, std::vector<uint32_t>& out) const;

    size_t triangleCount() const { return triangles_.size(); }

    // Whether any triangle t with meets(t) lies in a box that `reaches(lower, upper)` accepts,
    // descending only into accepted boxes (depth first, left child last); stops at the first.
    // query() and overlapping() are this with a meets() that collects and never stops.
    template <typename Reaches, typename Meets>
    bool any(const Reaches& reaches, const Meets& meets) const {
        if (nodes_.empty()) return false;
        uint32_t stack[64];
        int top = 0;
        stack[top++] = 0;
        while (top > 0) {
            const Node& node = nodes_[stack[--top]];
            if (!reaches(node.lower, node.upper)) continue;
            if (node.count > 0) {
                for (uint32_t k = node.first; k < node.first + node.count; ++k)
                    if (meets(triangles_[k])) return true;
            } else {
                stack[top++] = node.first;
                stack[top++] = node.right;
            }
        }
        return false;
    }

  private:
    struct Node {
        glm::vec3 lower, upper;
        uint32_t first = 0;  // leaf: first of triangles_; inner: index of the left child
        uint32_t count = 0;  // leaf: triangle count; inner: 0 (the right child follows left)
        uint32_t right = 0;  // inner: index of the right child
    };
    uint32_t build(uint32_t begin, uint32_t end, const std::vector<glm::vec3>& centroids,
                   const std::vector<glm::vec3>& lower, const std::vector<glm::vec3>& upper);
    std::vector<Node> nodes_;
    std::vector<uint32_t> triangles_;
};

}  // namespace pbrt
