// What a plugin offers its partners, as a type: a plugin's table lists the capabilities it
// provides and those it requires of the other categories, and plugins ask which their partners
// provide (CreateContext::partnerProvides) to adapt, e.g. a vismap film writes a global map when
// the camera provides HemicubeGlobal. An enum, not free text, so that a misspelt capability is a
// compile error and cannot silently change which frame type a film writes; capabilityName is
// the one spelling shown in messages, `pbrt --describe` and docs/plugins.md.
#pragma once

#include <cstdint>
#include <optional>
#include <string_view>

namespace pbrt {

enum class Capability : uint8_t {
    // Cameras.
    ImageRays,         // rays through the pixels of an image film
    HemicubeRays,      // rays through the texels of hemicube faces
    HemicubeLocal,     // a local hemicube (the five faces above the camera's view)
    HemicubeGlobal,    // a cube map in world axes (all six faces)
    AxisView,          // looks around its view (+z): a frame's normal is the view
    AxisUp,            // looks around its up (+y): a frame's normal is the up
    Hemisphere,        // the seed's hemisphere parameterization
    HemisphereGlobal,  // the same about world +y
    // Samplers.
    PixelSamples,    // samples spread over every pixel of an image film
    LowDiscrepancy,  // a low-discrepancy sequence over the pixel's samples
    HemicubeFaces,   // one block per hemicube face
    // Films.
    CubeFaces,     // takes blocks of hemicube faces
    ImageOutput,   // writes an image of pixels
    VismapOutput,  // writes vismaps
    NoOutput,      // writes nothing (film_noop)
    BeamSamples,   // takes beam samples: texel values over whole faces (FilmFrame::addBeam)
    // Surface integrators.
    Visibility,        // computes visibility (1 sky, 0 blocked)
    Gl,                // renders with OpenGL
    Exact,             // exact, beam-traced visibility
    Shading,           // shades: lights, materials and textures are built
    Prt,               // precomputed radiance transfer
    Opengl,            // draws its image with OpenGL
    AmbientOcclusion,  // ambient occlusion
    WholeFaces,        // renders whole faces as beam samples: no sampler, no rays per texel
    CoverageValues,    // its texel values are visible fractions: films write coverage maps
    OutputSettings,    // carries the seed's filename and resolution, for use with film_noop
    // Accelerators.
    RayQueries,     // answers occlusion and closest-hit queries
    ExactQuadrics,  // intersects spheres and disks exactly
    FlatList,       // no hierarchy: every primitive tested
    // Renderers.
    Still,     // one frame
    Sequence,  // a sequence of frames (--frames, --shard, --resume, --manifest)
    // Used only by the test modules (tests/plugins/modules) to check the compatibility check.
    TestSpecial,
};

// "hemicube-global", ... (kebab case, as docs and messages write it).
const char* capabilityName(Capability capability);
// The inverse of capabilityName; nullopt for any other text.
std::optional<Capability> parseCapability(std::string_view name);

}  // namespace pbrt
