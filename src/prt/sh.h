// Real spherical harmonics for precomputed radiance transfer.
//
// Orthonormal over the unit sphere, real form, index k = l (l + 1) + m for band l and
// m = -l..l; an "order" is a number of bands, so order n has n^2 coefficients (bands 0..n-1).
// Without the Condon-Shortley phase in the real form:
//     Y_00 = 1 / (2 sqrt(pi)),  (Y_1,-1, Y_10, Y_11) = sqrt(3 / (4 pi)) (y, z, x),
//     Y_lm  = sqrt(2) N_lm cos(m phi) P_l^m(cos theta)   (m > 0)
//     Y_l-m = sqrt(2) N_lm sin(m phi) P_l^m(cos theta)   (m > 0)
// with theta from +z and phi = atan2(y, x). Evaluated in Cartesian form (sin^m(theta) cos(m phi)
// = Re (x + i y)^m) with the normalized associated Legendre recurrence, so no factorial is ever
// formed and the highest order (l = 11) is as accurate as the lowest.
#pragma once

#include <glm/vec3.hpp>

namespace pbrt::prt {

constexpr int kMaxShOrder = 12;  // order = number of bands; coefficients = order * order

// order * order; throws std::invalid_argument outside 1..kMaxShOrder.
int shCoefficientCount(int order);

// Writes the order^2 values Y_k(unitDirection) to out[0 .. order^2). The direction should be
// unit length (it is used as given). Throws std::invalid_argument for an invalid order.
void shEvaluate(int order, const glm::dvec3& unitDirection, double* out);

}  // namespace pbrt::prt
