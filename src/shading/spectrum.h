// Colours: pbrt's spectra approximated in linear RGB (Rec. 709 primaries).
//
// rgb/color values are taken as they are; xyz is converted with the Rec. 709 matrix; blackbody
// and sampled spectra (inline wavelength-value pairs or pbrt-v2 .spd files) are reduced to RGB
// by averaging over three bands (blue 400-500 nm, green 500-600 nm, red 600-700 nm). That is an
// approximation, stated in docs/shading.md: only RGB is simulated.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include "core/runtime/error.h"
#include "core/scene/params.h"

namespace pbrt {

using RGB = glm::vec3;

inline float luminance(const RGB& c) {
    return 0.2126f * c.r + 0.7152f * c.g + 0.0722f * c.b;
}
inline float maxComponent(const RGB& c) {
    return std::max(c.r, std::max(c.g, c.b));
}
inline bool isBlack(const RGB& c) {
    return c.r == 0 && c.g == 0 && c.b == 0;
}

// Average over [lambda0, lambda1] nm of a piecewise-linear spectrum given as sorted samples.
double bandAverage(const std::vector<double>& lambda, const std::vector<double>& value,
                   double lambda0, double lambda1);
RGB sampledSpectrumToRGB(const std::vector<double>& lambda, const std::vector<double>& value);

// pbrt-v4 named spectra for common metals and glasses ("metal-Cu-eta", "glass-BK7", ...).
std::optional<RGB> namedSpectrum(const std::string& name);

// One spectral parameter (rgb, xyz, blackbody, spectrum) as RGB. File names are relative to
// baseDirectory; files read are recorded in Stats. Throws SceneError at the parameter.
RGB spectrumParameter(const Param& param, const std::string& baseDirectory);

}  // namespace pbrt
