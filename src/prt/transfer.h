// Diffuse shadowed transfer vectors from vismaps (Sloan, Kautz and Snyder 2002; Ng,
// Ramamoorthi and Hanrahan 2003).
//
// With lighting coefficients L_k = integral of L(w) Y_k(w) dw in an orthonormal basis Y, and a
// transfer vector t_k = integral of V(w) max(0, n . w) Y_k(w) dw / pi, the irradiance over pi
// at the vertex is E / pi = sum_k L_k t_k, and a diffuse surface of albedo a sends
// a * sum_k L_k t_k in every direction.
#pragma once

#include <vector>

#include <glm/vec3.hpp>

#include "core/vismap/vismap.h"

namespace pbrt::prt {

// Spherical harmonics transfer from a LOCAL-frame vismap (header.frameType Local; its frame is
// HemicubeFrame::fromViewOrNormal(header.position, header.view, header.up)): order^2 values
//     t_k = sum over above-horizon texels of V(texel) * cosineWeight(texel) * Y_k(d),
// d the unit world direction of the texel centre and cosineWeight core's exact per-texel weight
// (HemicubeWeights; the five faces sum to 1). An all-visible map has t_0 = 1 / (2 sqrt(pi))
// exactly, so a constant environment L relights it to exactly L.
// Throws std::invalid_argument for a map that is not Local (or malformed), a frame that cannot
// be built, or an invalid order.
std::vector<double> shTransferFromVismap(const Vismap& localMap, int order);

// Haar transfer from a GLOBAL-frame vismap (a cube map in world axes) at a vertex with world
// normal `normal` (normalized here): per face, T(texel) = V(texel) * max(0, n . d) *
// solidAngle(texel) / pi (d the unit texel-centre direction, the solid angle exact from core),
// then haar2D per face. Returns 6 R^2 values, face-major: face f's block at f R^2, texel (i, j)
// at j R + i before the transform. Throws std::invalid_argument for a map that is not Global,
// R not a power of two, or a zero / non-finite normal.
std::vector<double> haarTransferFromVismap(const Vismap& globalMap, const glm::dvec3& normal);

}  // namespace pbrt::prt
