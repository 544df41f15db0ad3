// Per-vertex relighting by precomputed radiance transfer, for the integrators that render it
// (diffuseprt: ray traced; opengl_prt: rasterized).
//
// At every vertex of every mesh: a hemicube (spherical harmonics) or cube map (Haar wavelets)
// of visibility, traced with the scene's accelerator from the vertex offset along its normal;
// the vismap of it turned into transfer by transfer.h (exactly what pbrt-prt does with the
// files of a sequence run); the transfer times the environment's coefficients, times the
// material's diffuse reflectance, is the vertex's outgoing radiance.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include <glm/mat3x3.hpp>
#include <glm/vec3.hpp>

#include "core/plugin/plugin.h"
#include "core/plugin/scene.h"
#include "prt/lighting.h"
#include "shading/shading_scene.h"

namespace pbrt::prt {

enum class Basis { Sh, Haar };

struct RelightOptions {
    Basis basis = Basis::Sh;
    int order = 5;             // spherical harmonics bands (order^2 coefficients)
    int resolution = 16;       // hemicube / cube map texels per face side
    size_t wavelets = 256;     // Haar: lighting coefficients kept
    glm::dmat3 rotation{1.0};  // applied to the environment
    // Visibility rays start this far off the vertex along its normal, in units of the largest
    // absolute coordinate of the scene (the sequence renderer's default, 2^-20).
    double normalOffset = 9.5367431640625e-07;
    // Where a vertex normal's side sees under half of the sky, trace the other side too and
    // keep the side that sees more: normals that point into a closed surface (as some of
    // prt-teapot's do) are turned out. false: the normals as the mesh gives them.
    bool autoOrientation = true;
};

// One vertex's transfer: the nonzero coefficients (all of them for spherical harmonics).
struct VertexTransfer {
    std::vector<uint32_t> index;
    std::vector<float> value;
};

struct RelightResult {
    std::vector<std::vector<glm::vec3>> radiance;       // per mesh, per vertex
    std::vector<std::vector<VertexTransfer>> transfer;  // per mesh, per vertex
    std::vector<std::vector<glm::vec3>> albedo;         // per mesh, per vertex
    int64_t vertices = 0;                               // relit
    int64_t verticesWithoutNormal = 0;                  // left black (no triangle, zero area)
    int64_t verticesFlipped = 0;                        // normals turned by autoOrientation
    int64_t rays = 0;
    size_t transferValuesPerVertex = 0;  // SH: order^2; Haar: the mean nonzero count
    double transferSeconds = 0, relightSeconds = 0;
    bool materialsWithoutDiffuse = false;  // some mesh's material has no diffuse part (0.5 used)
    std::vector<glm::dvec3> lighting;      // the coefficients the radiance was lit with
    double lightingSeconds = 0;            // projecting the environment into them
};

// The parameters both PRT integrators take (the rows of their tables) and the options from them.
// pbrt-v2's diffuseprt: "integer lmax" (bands 0..lmax, so order lmax + 1) and "integer
// nsamples" (visibility rays per point: the hemicube resolution R is the smallest even one with
// 3 R^2 >= nsamples; "integer resolution" sets R itself).
std::vector<ParamSpec> relightParamSpecs();
RelightOptions relightOptions(const PluginParams& params);

// The first infinite light of the shading scene as an Environment (nullopt if none).
std::optional<Environment> environmentOf(const ShadingScene& shading);

RelightResult relightVertices(const Scene& scene, const ShadingScene& shading,
                              const Environment& environment, const RelightOptions& options);

// The lighting in the transfer's basis: the environment rotated by options.rotation, projected
// into spherical harmonics, or onto a cube map, Haar-transformed and cut to its largest
// options.wavelets coefficients.
std::vector<glm::dvec3> lightingCoefficients(const Environment& environment,
                                             const RelightOptions& options);
// Radiance of every vertex for new lighting coefficients (what a relit frame costs on the CPU:
// one sparse dot product per vertex).
void applyLighting(RelightResult& relit, const std::vector<glm::dvec3>& lighting);

// What both PRT integrators do before their first frame: the scene's infinite light (or
// black, with a warning), relightVertices, warnings for what the transfer leaves out (other
// lights, materials with no diffuse part, normals turned) naming `integrator`, and the
// figures in Stats (prt_vertices, prt_vertices_flipped, prt_transfer_values_per_vertex,
// prt_transfer_seconds, prt_lighting_projection_seconds).
struct RelitScene {
    RelightResult relit;
    Environment environment;  // as the scene has it
    Environment rotated;      // with the options' rotation: what escaping rays see
};
RelitScene relightScene(const Scene& scene, const ShadingScene& shading,
                        const RelightOptions& options, const std::string& integrator,
                        const SourceLocation& where, Diagnostics& diagnostics);

// The radiance at a surface point from the per-vertex radiance: barycentric interpolation on
// its triangle; for a hit on an exact sphere or disk, on the triangle of its tessellation that
// the ray crosses (or the nearest tessellation vertex).
glm::vec3 radianceAt(const RelightResult& relit, const Geometry& geometry, const SurfacePoint& hit,
                     const Ray& ray);

}  // namespace pbrt::prt
