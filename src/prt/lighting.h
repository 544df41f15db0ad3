// Distant lighting for relighting: an environment map (the latitude-longitude convention of
// the infinite light, src/shading/light.h) projected onto spherical harmonics or onto Haar
// wavelets on a world-axis cube map.
#pragma once

#include <cstddef>
#include <vector>

#include <glm/mat3x3.hpp>
#include <glm/vec3.hpp>

#include "core/image/image_io.h"

namespace pbrt::prt {

// Radiance arriving from every direction: scale * the bilinear lookup of the latitude-longitude
// image (in light space; lightToWorld takes light space to world), or the constant `scale`
// when the image is empty. Texels that are negative or not finite count as 0, as the infinite
// light treats them.
struct Environment {
    RGBImage latlong;
    glm::dvec3 scale{1.0};
    glm::dmat3 lightToWorld{1.0};
};

// Radiance arriving from world direction w (not necessarily unit): world to light space by
// inverse(lightToWorld), then directionToLatLong (theta from +z = the top row, phi = atan2(y, x)
// from +x = the left column), bilinear, wrapping in phi and clamping in theta, exactly as the
// infinite light of src/shading/light.cpp (in double precision).
glm::dvec3 environmentRadiance(const Environment& env, const glm::dvec3& w);

// L_k = integral over the sphere of L(w) Y_k(w) dw per RGB channel, order^2 values: the sum
// over the latitude-longitude texels, each split into supersample x supersample cells of exact
// solid angle (2 pi / (W s)) (cos theta0 - cos theta1) with the bilinear radiance at the cell
// centre; Y_k is evaluated at the world direction. A constant environment is exact (only
// L_0 = L sqrt(4 pi) nonzero). Throws std::invalid_argument for an invalid order or
// supersample < 1.
std::vector<glm::dvec3> shProjectEnvironment(const Environment& env, int order,
                                             int supersample = 2);

// The environment on a world-axis cube map of resolution R (6 R^2 texels, hemicube.h's face
// order and orientation, face-major, texel (i, j) at j R + i): each texel the mean radiance
// over it (supersample^2 cell-centre directions, each weighted by its cell's solid angle), then
// haar2D per face per channel: the lighting in the basis of haarTransferFromVismap, so that
// sum_k L_k t_k = sum over texels of mean radiance * T. Throws std::invalid_argument unless R is
// a power of two (at most 8192) and supersample >= 1.
std::vector<glm::dvec3> haarProjectEnvironment(const Environment& env, int resolution,
                                               int supersample = 4);

// Keeps the n coefficients of largest luminance magnitude |0.2126 r + 0.7152 g + 0.0722 b|
// (ties to the smaller index) and zeroes the rest; n >= size keeps all.
void keepLargest(std::vector<glm::dvec3>& coefficients, size_t n);

// The rotation by `degrees` about `axis` (right-handed, core's rotateMatrix); rotating the
// lighting by R is env.lightToWorld = R * env.lightToWorld.
glm::dmat3 rotationMatrix(double degrees, const glm::dvec3& axis);

}  // namespace pbrt::prt
