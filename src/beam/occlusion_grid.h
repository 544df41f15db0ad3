// What the occluders kept so far cover for certain, on a fine grid over a cube face's texel range:
// the occlusion culling of exact_visibility (beam_tracer.cpp).
//
// Binary visibility is the union U of the projected occluders, whatever their depth. A polygon
// that lies inside U adds nothing to it, so it can be left out of the union without changing a
// single covered point: taking the occluders nearest first makes most of the far ones such
// polygons. The grid proves "inside U" without computing U. A cell is covered when
//   - the centre of the cell lies strictly inside one kept polygon, and
//   - no open edge touches the cell.
// U's boundary is made of its polygons' edges, and an edge shared by two kept triangles of a mesh
// that lie on opposite sides of it (one sheet, not a fold or a silhouette) has U on both sides:
// it is closed. Every other edge is open. So no point of U's boundary lies inside a cell that no
// open edge touches, and such a cell is wholly inside U or wholly outside; its centre decides.
// Edges are drawn conservatively (every cell within a small margin of the segment), and closing
// an edge subtracts exactly what opening it added (the same segment, the same cells).
#pragma once

#include <cstdint>
#include <vector>

#include "beam/polygon.h"

namespace pbrt::beam {

class OcclusionGrid {
  public:
    // The texels [i0, i1) x [j0, j1) of a face, each divided into cellsPerTexel^2 cells.
    OcclusionGrid(int i0, int i1, int j0, int j1, int cellsPerTexel);

    // Whether every cell that the polygon's bounding box meets is covered (texel coordinates).
    bool covers(const Polygon2& polygon) const;

    // Marks the cells whose centres lie strictly inside a convex polygon (either winding).
    void addInterior(const Polygon2& convex);

    // Adds delta (+1 opens, -1 closes) to every cell that the segment p-q touches.
    void addEdge(const Point2& p, const Point2& q, int delta);

    // Freezes the grid (no more add*), for rectCovered.
    void finish();

    // After finish(): whether every cell that the rectangle [x0, x1] x [y0, y1] (texel
    // coordinates, inside the range) meets is covered.
    bool rectCovered(double x0, double y0, double x1, double y1) const;

    // After finish(): whether any texel of [i0, i1) x [j0, j1) is wholly covered.
    bool anyTexelCovered(int i0, int j0, int i1, int j1) const;

  private:
    bool cellCovered(int64_t c) const { return inside_[c] && open_[c] == 0; }
    double toCellX(double x) const { return (x - i0_) * perTexel_; }
    double toCellY(double y) const { return (y - j0_) * perTexel_; }

    int i0_, j0_, perTexel_, width_, height_;
    std::vector<uint8_t> inside_;
    std::vector<int32_t> open_;
    std::vector<int32_t> uncoveredSums_;     // (width + 1) x (height + 1) prefix sums, after finish
    std::vector<int32_t> coveredTexelSums_;  // the same over texels wholly covered
};

}  // namespace pbrt::beam
