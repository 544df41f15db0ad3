// Exact unoccluded fractions for simple occluders above a vertex, for checking visibility maps
// (ray-traced or rasterized) against closed forms. Every case is in the vertex's local frame:
// the vertex at the origin, its normal along +z, the hemisphere z > 0. Two measures:
//   cosineWeighted: (1/pi) * integral over unoccluded directions of cos(theta) d(omega);
//   unweighted:     (1/(2 pi)) * solid angle of the unoccluded directions.
// Both are 1 for an empty hemisphere. Derivations: docs/hemicube.md ("Closed-form references").
// Inputs outside a case's domain are clamped to its limits, so no case returns NaN.
// The test oracle: it lives with the tests (core, pipeline and beam suites), not in the core
// the plugins link, so no renderer can compute a map from the answer it is checked against.
#pragma once

#include <cmath>

namespace pbrt {
namespace reference {

struct UnoccludedFraction {
    double cosineWeighted = 1;
    double unweighted = 1;
};

constexpr double kPi = 3.14159265358979323846;

// A vertex inside a closed mesh sees nothing; a vertex of a convex mesh sees everything.
inline UnoccludedFraction insideClosedMesh() {
    return {0, 0};
}
inline UnoccludedFraction convexVertex() {
    return {1, 1};
}

// A disk of radius r centred on the normal at height h > 0, parallel to the tangent plane.
// It blocks the cone of half-angle alpha, tan(alpha) = r / h: cosine-weighted sin^2(alpha) =
// r^2 / (h^2 + r^2), solid angle 2 pi (1 - cos(alpha)) = 2 pi (1 - h / sqrt(h^2 + r^2)).
inline UnoccludedFraction coaxialDisk(double radius, double height) {
    if (!(radius > 0)) return {1, 1};
    if (!(height > 0)) return {0, 0};
    double l = std::hypot(height, radius);
    double cosAlpha = height / l;
    return {cosAlpha * cosAlpha, cosAlpha};
}

// A sphere of radius r whose centre is at distance d > r straight above (on the normal). It
// blocks the cone of half-angle alpha, sin(alpha) = r / d: cosine-weighted (r/d)^2, solid angle
// 2 pi (1 - sqrt(1 - (r/d)^2)). d <= r (the vertex on or in the sphere): fully blocked.
inline UnoccludedFraction sphereAbove(double radius, double distance) {
    if (!(radius > 0)) return {1, 1};
    if (!(distance > radius)) return {0, 0};
    double q = radius / distance;
    return {1 - q * q, std::sqrt((1 - q) * (1 + q))};
}

// The vertex on the crease of an infinitely long, infinitely deep V-groove whose two walls meet
// at opening angle b (radians), the normal bisecting it. The unoccluded directions are those
// whose projection on the plane across the crease lies within b/2 of the normal:
// cosine-weighted sin(b/2), unweighted b / pi. b >= pi is a flat or convex crease (1, 1).
inline UnoccludedFraction vGroove(double openingAngle) {
    if (!(openingAngle > 0)) return {0, 0};
    if (openingAngle >= kPi) return {1, 1};
    return {std::sin(openingAngle / 2), openingAngle / kPi};
}

// The vertex at an inside corner of a cube (three mutually perpendicular walls, e.g. the
// corner of a room), the normal along the diagonal (1, 1, 1)/sqrt(3). The unoccluded directions
// are one octant: cosine-weighted sqrt(3)/4, unweighted 1/4.
inline UnoccludedFraction insideCubeCorner() {
    return {std::sqrt(3.0) / 4, 0.25};
}

// An asymmetric case (catches a mirrored or rotated face that totals cannot): an infinite wall,
// the plane x = d > 0 between z = 0 and z = h > 0 (infinite along y). It blocks the directions
// with x > 0 and z / x < h / d; with beta = atan(h / d): cosine-weighted blocked (1 - cos beta)/2,
// unweighted blocked beta / pi.
inline UnoccludedFraction lowWall(double distance, double height) {
    if (!(height > 0)) return {1, 1};
    if (!(distance > 0)) return {0.5, 0.5};
    double cosBeta = distance / std::hypot(distance, height);
    double beta = std::atan2(height, distance);
    return {(1 + cosBeta) / 2, 1 - beta / kPi};
}

}  // namespace reference
}  // namespace pbrt
