// Polygons of directions and the exact integrals over them.
//
// A beam is the set of directions through a polygon. On a cube face the polygon lies on the
// face plane at unit distance from the eye, in face coordinates (sc, tc)
// (core/hemicube/hemicube.h): the direction through (sc, tc) is (sc, tc, 1) in the face's own axes
// (sAxis, tAxis, forward). Central projection maps straight edges to great-circle arcs, so a
// polygon on the plane is exactly a spherical polygon, and the integrals below are closed forms on
// its vertices, with no quadrature: their only error is floating-point rounding.
//
// Polygons are closed implicitly (the last vertex joins the first) and may wind either way;
// counter-clockwise in (x, y) is positive. Integrals of a set of polygons are sums of their
// signed integrals, which is the integral over the winding number: the outer boundaries and
// holes of a union (Clipper's output) add up to the union itself.
#pragma once

#include <vector>

#include "core/geometry/transform.h"

namespace pbrt::beam {

struct Point2 {
    double x = 0, y = 0;
};
using Polygon2 = std::vector<Point2>;

// The bounding box of a non-empty polygon.
struct Box2 {
    double x0, y0, x1, y1;
};
Box2 boundingBox(const Polygon2& polygon);

// Signed area (shoelace), positive when counter-clockwise.
double signedArea(const Polygon2& polygon);

// Signed solid angle of the directions (x, y, 1) over the polygon, as seen from the origin:
// the sum of Van Oosterom and Strackee's triangle formula over a fan.
double signedSolidAngle(const Polygon2& polygon);

// Signed integral of dot(axis, w) over the polygon's unit directions w (axis in the face's
// axes: x along sAxis, y along tAxis, z along forward): Lambert's edge sum,
// 1/2 sum over edges of angle(a, b) * dot(axis, unit(a x b)). Equals the cosine-weighted
// solid angle where the cosine is positive over the whole polygon.
double signedProjectedSolidAngle(const Polygon2& polygon, const Vec3& axis);

// Sutherland-Hodgman against one half-plane a x + b y + c >= 0. The result may contain
// zero-width bridges along the line; they add nothing to any integral above.
void clipHalfPlane(const Polygon2& in, double a, double b, double c, Polygon2& out);

// Splits at the vertical line x = at (axis 0) or horizontal line y = at (axis 1) into the part
// below (< at) and the part above. Points created on the line get exactly `at`, so the pieces
// of neighbouring cells meet exactly. A piece with fewer than 3 vertices comes out empty.
void splitAxis(const Polygon2& in, int axis, double at, Polygon2& below, Polygon2& above);

// Clips to the rectangle [x0, x1] x [y0, y1] (four splitAxis cuts).
Polygon2 clipRect(const Polygon2& in, double x0, double y0, double x1, double y1);

// Sutherland-Hodgman against one side of a cube face's frustum, in homogeneous face
// coordinates h = (dot(sAxis, p), dot(tAxis, p), dot(forward, p)) = (s, t, w) of points p
// relative to the eye. Side 0 keeps s <= w, 1 keeps -s <= w, 2 keeps t <= w, 3 keeps -t <= w.
// A point created on the side is put on it exactly (s = w, ...), so that it projects exactly
// onto the face's edge: interpolating between far vertices to a point near the eye would
// otherwise leave it off the edge by the rounding of the far coordinates over the small w.
void clipFrustumSide(const std::vector<Vec3>& in, int side, std::vector<Vec3>& out);

}  // namespace pbrt::beam
