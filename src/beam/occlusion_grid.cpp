#include "beam/occlusion_grid.h"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace pbrt::beam {

namespace {

// Margin, in cells, by which edges are widened and interiors narrowed. The coordinates are at
// most a few thousand cells, where a double's rounding is below 1e-12: the margin only has to
// be larger than that, and it makes every decision conservative.
constexpr double kMargin = 1e-6;

int clampIndex(double v, int size) {
    if (!(v > 0)) return 0;
    if (v >= size - 1) return size - 1;
    return static_cast<int>(v);
}

}  // namespace

OcclusionGrid::OcclusionGrid(int i0, int i1, int j0, int j1, int cellsPerTexel)
    : i0_(i0),
      j0_(j0),
      perTexel_(cellsPerTexel),
      width_((i1 - i0) * cellsPerTexel),
      height_((j1 - j0) * cellsPerTexel),
      inside_(static_cast<size_t>(width_) * height_, 0),
      open_(static_cast<size_t>(width_) * height_, 0) {}

bool OcclusionGrid::covers(const Polygon2& polygon) const {
    if (polygon.empty() || width_ <= 0 || height_ <= 0) return false;
    const Box2 box = boundingBox(polygon);
    const int c0 = clampIndex(std::floor(toCellX(box.x0) - kMargin), width_);
    const int c1 = clampIndex(std::floor(toCellX(box.x1) + kMargin), width_);
    const int r0 = clampIndex(std::floor(toCellY(box.y0) - kMargin), height_);
    const int r1 = clampIndex(std::floor(toCellY(box.y1) + kMargin), height_);
    for (int r = r0; r <= r1; ++r) {
        const int64_t row = static_cast<int64_t>(r) * width_;
        for (int c = c0; c <= c1; ++c)
            if (!cellCovered(row + c)) return false;
    }
    return true;
}

void OcclusionGrid::addInterior(const Polygon2& convex) {
    const size_t n = convex.size();
    if (n < 3) return;
    double ymin = convex[0].y, ymax = ymin;
    for (const Point2& p : convex) {
        ymin = std::min(ymin, p.y);
        ymax = std::max(ymax, p.y);
    }
    const double cy0 = toCellY(ymin) + kMargin, cy1 = toCellY(ymax) - kMargin;
    // Rows whose centre line r + 0.5 lies strictly inside (cy0, cy1).
    const int r0 = std::max(0, static_cast<int>(std::ceil(cy0 - 0.5)));
    const int r1 = std::min(height_ - 1, static_cast<int>(std::floor(cy1 - 0.5)));
    for (int r = r0; r <= r1; ++r) {
        const double yc = r + 0.5;
        if (!(yc > cy0 && yc < cy1)) continue;
        double xl = INFINITY, xr = -INFINITY;
        for (size_t k = 0; k < n; ++k) {
            const Point2& p = convex[k];
            const Point2& q = convex[(k + 1) % n];
            const double py = toCellY(p.y), qy = toCellY(q.y);
            if ((py - yc) * (qy - yc) > 0 || py == qy) continue;
            const double px = toCellX(p.x), qx = toCellX(q.x);
            const double x = px + (yc - py) / (qy - py) * (qx - px);
            xl = std::min(xl, x);
            xr = std::max(xr, x);
        }
        // Cells whose centre c + 0.5 lies strictly inside (xl, xr), by the margin.
        const double a = xl + kMargin, b = xr - kMargin;
        if (!(a < b)) continue;
        const int c0 = std::max(0, static_cast<int>(std::ceil(a - 0.5)));
        const int c1 = std::min(width_ - 1, static_cast<int>(std::floor(b - 0.5)));
        if (c0 > c1) continue;
        std::memset(&inside_[static_cast<size_t>(r) * width_ + c0], 1,
                    static_cast<size_t>(c1) - static_cast<size_t>(c0) + 1);
    }
}

void OcclusionGrid::addEdge(const Point2& p, const Point2& q, int delta) {
    if (width_ <= 0 || height_ <= 0) return;
    const double x0 = toCellX(p.x), y0 = toCellY(p.y), x1 = toCellX(q.x), y1 = toCellY(q.y);
    const double dx = x1 - x0, dy = y1 - y0;
    const double ylo = std::min(y0, y1), yhi = std::max(y0, y1);
    const int r0 = clampIndex(std::floor(ylo - kMargin), height_);
    const int r1 = clampIndex(std::floor(yhi + kMargin), height_);
    for (int r = r0; r <= r1; ++r) {
        // The part of the segment within the row's slab, widened by the margin.
        const double sa = std::max(r - kMargin, ylo), sb = std::min(r + 1 + kMargin, yhi);
        double xa, xb;
        if (std::abs(dy) <= kMargin || !(sa <= sb)) {
            xa = std::min(x0, x1);
            xb = std::max(x0, x1);
        } else {
            const double ta = std::clamp((sa - y0) / dy, 0.0, 1.0);
            const double tb = std::clamp((sb - y0) / dy, 0.0, 1.0);
            xa = x0 + ta * dx;
            xb = x0 + tb * dx;
            if (xa > xb) std::swap(xa, xb);
        }
        const int c0 = clampIndex(std::floor(xa - kMargin), width_);
        const int c1 = clampIndex(std::floor(xb + kMargin), width_);
        int32_t* row = &open_[static_cast<size_t>(r) * width_];
        for (int c = c0; c <= c1; ++c) row[c] += delta;
    }
}

void OcclusionGrid::finish() {
    const int w = width_ + 1;
    uncoveredSums_.assign(static_cast<size_t>(w) * (height_ + 1), 0);
    for (int r = 0; r < height_; ++r) {
        int32_t rowSum = 0;
        for (int c = 0; c < width_; ++c) {
            rowSum += cellCovered(static_cast<int64_t>(r) * width_ + c) ? 0 : 1;
            uncoveredSums_[static_cast<size_t>(r + 1) * w + c + 1] =
                uncoveredSums_[static_cast<size_t>(r) * w + c + 1] + rowSum;
        }
    }
    const int texelsX = width_ / perTexel_, texelsY = height_ / perTexel_, tw = texelsX + 1;
    coveredTexelSums_.assign(static_cast<size_t>(tw) * (texelsY + 1), 0);
    for (int j = 0; j < texelsY; ++j) {
        int32_t rowSum = 0;
        for (int i = 0; i < texelsX; ++i) {
            const int c0 = i * perTexel_, r0 = j * perTexel_;
            auto at = [&](int r, int c) { return uncoveredSums_[static_cast<size_t>(r) * w + c]; };
            const int32_t uncovered = at(r0 + perTexel_, c0 + perTexel_) - at(r0, c0 + perTexel_) -
                                      at(r0 + perTexel_, c0) + at(r0, c0);
            rowSum += uncovered == 0 ? 1 : 0;
            coveredTexelSums_[static_cast<size_t>(j + 1) * tw + i + 1] =
                coveredTexelSums_[static_cast<size_t>(j) * tw + i + 1] + rowSum;
        }
    }
}

bool OcclusionGrid::anyTexelCovered(int i0, int j0, int i1, int j1) const {
    const int texelsX = width_ / perTexel_, texelsY = height_ / perTexel_;
    const int a = std::max(0, i0 - i0_), b = std::min(texelsX, i1 - i0_);
    const int c = std::max(0, j0 - j0_), d = std::min(texelsY, j1 - j0_);
    if (a >= b || c >= d || coveredTexelSums_.empty()) return false;
    const int w = texelsX + 1;
    auto at = [&](int r, int col) { return coveredTexelSums_[static_cast<size_t>(r) * w + col]; };
    return at(d, b) - at(c, b) - at(d, a) + at(c, a) > 0;
}

bool OcclusionGrid::rectCovered(double x0, double y0, double x1, double y1) const {
    if (width_ <= 0 || height_ <= 0 || uncoveredSums_.empty()) return false;
    // Every cell the closed rectangle meets: rounded outward (the coordinates of texel lines and
    // of their binary fractions are exact in cells).
    const int c0 = std::max(0, static_cast<int>(std::floor(toCellX(x0))));
    const int c1 = std::min(width_, static_cast<int>(std::ceil(toCellX(x1))));
    const int r0 = std::max(0, static_cast<int>(std::floor(toCellY(y0))));
    const int r1 = std::min(height_, static_cast<int>(std::ceil(toCellY(y1))));
    if (c0 >= c1 || r0 >= r1) return false;
    const int w = width_ + 1;
    auto at = [&](int r, int c) { return uncoveredSums_[static_cast<size_t>(r) * w + c]; };
    return at(r1, c1) - at(r0, c1) - at(r1, c0) + at(r0, c0) == 0;
}

}  // namespace pbrt::beam
