// What a baker stores per vertex, from the vertex's local vismap: ambient occlusion, the bent
// normal, and optionally the spherical-harmonics transfer vector.
#pragma once

#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include "core/vismap/vismap.h"

namespace pbrt::bake {

// How ambient occlusion weights the directions of the hemisphere.
enum class AoWeighting {
    Cosine,   // the cosine-weighted visible fraction (the irradiance of a uniform sky, over pi)
    Uniform,  // the solid-angle fraction (pbrt-v2's ambientocclusion integrator)
};

struct VertexBake {
    double ao = 1;                 // in [0, 1]: 1 unoccluded
    glm::dvec3 bentNormal{0.0};    // unit, world space; zero where every direction is blocked
    std::vector<double> transfer;  // order^2 SH coefficients (empty unless asked)
};

// From a local binary or coverage map (each texel counts with its visible fraction): ao as
// weighted; the bent normal is the cosine-weighted mean of the unoccluded texel-centre
// directions, normalized (about the frame's view: an unoccluded vertex's is its normal, exactly
// in the limit and to the texel quadrature here). Throws std::invalid_argument for a map that is
// not local or of a resolution above kMaxBakeResolution.
VertexBake bakeVertex(const Vismap& localMap, AoWeighting weighting, int shOrder);
// The same from a vismap file's bytes, checked as decodeVismap checks them (VismapError): a
// binary map's values come straight from its run-length streams, without expanding the texels;
// the same bits as bakeVertex of the decoded map.
VertexBake bakeVertexFile(const std::string& bytes, const std::string& name, AoWeighting weighting,
                          int shOrder);

// The largest hemicube resolution a bake takes (its per-resolution tables grow as R^2).
constexpr int kMaxBakeResolution = 1024;

}  // namespace pbrt::bake
