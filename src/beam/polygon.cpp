#include "beam/polygon.h"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

namespace pbrt::beam {

Box2 boundingBox(const Polygon2& polygon) {
    Box2 box{polygon[0].x, polygon[0].y, polygon[0].x, polygon[0].y};
    for (const Point2& p : polygon) {
        box.x0 = std::min(box.x0, p.x);
        box.x1 = std::max(box.x1, p.x);
        box.y0 = std::min(box.y0, p.y);
        box.y1 = std::max(box.y1, p.y);
    }
    return box;
}

double signedArea(const Polygon2& polygon) {
    const size_t n = polygon.size();
    if (n < 3) return 0;
    // Relative to the first vertex: less cancellation for polygons far from the origin.
    const Point2 o = polygon[0];
    double twice = 0;
    for (size_t i = 1; i + 1 < n; ++i) {
        const double ax = polygon[i].x - o.x, ay = polygon[i].y - o.y;
        const double bx = polygon[i + 1].x - o.x, by = polygon[i + 1].y - o.y;
        twice += ax * by - ay * bx;
    }
    return 0.5 * twice;
}

double signedSolidAngle(const Polygon2& polygon) {
    const size_t n = polygon.size();
    if (n < 3) return 0;
    const Vec3 a(polygon[0].x, polygon[0].y, 1.0);
    const double la = glm::length(a);
    double sum = 0;
    Vec3 b(polygon[1].x, polygon[1].y, 1.0);
    double lb = glm::length(b);
    for (size_t i = 2; i < n; ++i) {
        const Vec3 c(polygon[i].x, polygon[i].y, 1.0);
        const double lc = glm::length(c);
        // Van Oosterom and Strackee (1983): tan(omega / 2) = [a b c] / (|a||b||c| + (a.b)|c| +
        // (a.c)|b| + (b.c)|a|). The triple product of points on z = 1 is twice the planar
        // area of the triangle, computed from differences to keep thin triangles accurate.
        const double triple = (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
        const double denominator =
            la * lb * lc + glm::dot(a, b) * lc + glm::dot(a, c) * lb + glm::dot(b, c) * la;
        sum += 2 * std::atan2(triple, denominator);
        b = c;
        lb = lc;
    }
    return sum;
}

double signedProjectedSolidAngle(const Polygon2& polygon, const Vec3& axis) {
    const size_t n = polygon.size();
    if (n < 3) return 0;
    Vec3 sum(0.0);
    for (size_t i = 0; i < n; ++i) {
        const Point2& p = polygon[i];
        const Point2& q = polygon[(i + 1) % n];
        const Vec3 a(p.x, p.y, 1.0), b(q.x, q.y, 1.0);
        const Vec3 normal = glm::cross(a, b);
        const double length = glm::length(normal);
        if (length == 0) continue;
        const double angle = std::atan2(length, glm::dot(a, b));
        sum += (angle / length) * normal;
    }
    return 0.5 * glm::dot(axis, sum);
}

void clipHalfPlane(const Polygon2& in, double a, double b, double c, Polygon2& out) {
    out.clear();
    const size_t n = in.size();
    if (n < 3) return;
    for (size_t i = 0; i < n; ++i) {
        const Point2& p = in[i];
        const Point2& q = in[(i + 1) % n];
        const double dp = a * p.x + b * p.y + c, dq = a * q.x + b * q.y + c;
        if (dp >= 0) out.push_back(p);
        if ((dp >= 0) != (dq >= 0) && dp != 0 && dq != 0) {
            const double t = dp / (dp - dq);
            out.push_back({p.x + t * (q.x - p.x), p.y + t * (q.y - p.y)});
        }
    }
    if (out.size() < 3) out.clear();
}

void splitAxis(const Polygon2& in, int axis, double at, Polygon2& below, Polygon2& above) {
    below.clear();
    above.clear();
    const size_t n = in.size();
    if (n < 3) return;
    auto coordinate = [axis](const Point2& p) { return axis == 0 ? p.x : p.y; };
    for (size_t i = 0; i < n; ++i) {
        const Point2& p = in[i];
        const Point2& q = in[(i + 1) % n];
        const double vp = coordinate(p), vq = coordinate(q);
        if (vp <= at) below.push_back(p);
        if (vp >= at) above.push_back(p);
        if ((vp < at && vq > at) || (vp > at && vq < at)) {
            const double t = (at - vp) / (vq - vp);
            Point2 cut =
                axis == 0 ? Point2{at, p.y + t * (q.y - p.y)} : Point2{p.x + t * (q.x - p.x), at};
            below.push_back(cut);
            above.push_back(cut);
        }
    }
    if (below.size() < 3) below.clear();
    if (above.size() < 3) above.clear();
}

Polygon2 clipRect(const Polygon2& in, double x0, double y0, double x1, double y1) {
    Polygon2 current = in, below, above;
    splitAxis(current, 0, x0, below, above);
    current.swap(above);  // x >= x0
    splitAxis(current, 0, x1, below, above);
    current.swap(below);  // x <= x1
    splitAxis(current, 1, y0, below, above);
    current.swap(above);  // y >= y0
    splitAxis(current, 1, y1, below, above);
    current.swap(below);  // y <= y1
    return current;
}

void clipFrustumSide(const std::vector<Vec3>& in, int side, std::vector<Vec3>& out) {
    out.clear();
    const size_t n = in.size();
    if (n < 3) return;
    const int axis = side / 2;                  // 0: s, 1: t
    const double sign = side % 2 ? -1.0 : 1.0;  // which of +w and -w bounds it
    auto distance = [&](const Vec3& h) { return h.z - sign * h[axis]; };
    for (size_t i = 0; i < n; ++i) {
        const Vec3& p = in[i];
        const Vec3& q = in[(i + 1) % n];
        const double dp = distance(p), dq = distance(q);
        if (dp >= 0) out.push_back(p);
        if ((dp >= 0) != (dq >= 0) && dp != 0 && dq != 0) {
            Vec3 cut = p + (dp / (dp - dq)) * (q - p);
            cut[axis] = sign * cut.z;
            out.push_back(cut);
        }
    }
    if (out.size() < 3) out.clear();
}

}  // namespace pbrt::beam
