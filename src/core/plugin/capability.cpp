#include "core/plugin/capability.h"

#include <iterator>

namespace pbrt {

namespace {

struct Named {
    Capability capability;
    const char* name;
};

constexpr Named kNames[] = {
    {Capability::ImageRays, "image-rays"},
    {Capability::HemicubeRays, "hemicube-rays"},
    {Capability::HemicubeLocal, "hemicube-local"},
    {Capability::HemicubeGlobal, "hemicube-global"},
    {Capability::AxisView, "axis-view"},
    {Capability::AxisUp, "axis-up"},
    {Capability::Hemisphere, "hemisphere"},
    {Capability::HemisphereGlobal, "hemisphere-global"},
    {Capability::PixelSamples, "pixel-samples"},
    {Capability::LowDiscrepancy, "low-discrepancy"},
    {Capability::HemicubeFaces, "hemicube-faces"},
    {Capability::CubeFaces, "cube-faces"},
    {Capability::ImageOutput, "image-output"},
    {Capability::VismapOutput, "vismap-output"},
    {Capability::NoOutput, "no-output"},
    {Capability::BeamSamples, "beam-samples"},
    {Capability::Visibility, "visibility"},
    {Capability::Gl, "gl"},
    {Capability::Exact, "exact"},
    {Capability::Shading, "shading"},
    {Capability::Prt, "prt"},
    {Capability::Opengl, "opengl"},
    {Capability::AmbientOcclusion, "ambient-occlusion"},
    {Capability::WholeFaces, "whole-faces"},
    {Capability::CoverageValues, "coverage-values"},
    {Capability::OutputSettings, "output-settings"},
    {Capability::RayQueries, "ray-queries"},
    {Capability::ExactQuadrics, "exact-quadrics"},
    {Capability::FlatList, "flat-list"},
    {Capability::Still, "still"},
    {Capability::Sequence, "sequence"},
    {Capability::TestSpecial, "test-special"},
};
static_assert(std::size(kNames) == static_cast<size_t>(Capability::TestSpecial) + 1,
              "every capability has a name");

}  // namespace

const char* capabilityName(Capability capability) {
    for (const Named& n : kNames)
        if (n.capability == capability) return n.name;
    return "?";
}

std::optional<Capability> parseCapability(std::string_view name) {
    for (const Named& n : kNames)
        if (name == n.name) return n.capability;
    return std::nullopt;
}

}  // namespace pbrt
