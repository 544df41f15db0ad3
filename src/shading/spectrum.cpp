#include "shading/spectrum.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/runtime/stats.h"

namespace pbrt {

double bandAverage(const std::vector<double>& lambda, const std::vector<double>& value,
                   double lambda0, double lambda1) {
    const size_t n = lambda.size();
    if (n == 0) return 0;
    if (n == 1) return value[0];
    auto at = [&](double l) {
        if (l <= lambda.front()) return value.front();
        if (l >= lambda.back()) return value.back();
        size_t i =
            static_cast<size_t>(std::upper_bound(lambda.begin(), lambda.end(), l) - lambda.begin());
        double t = (l - lambda[i - 1]) / (lambda[i] - lambda[i - 1]);
        return value[i - 1] * (1 - t) + value[i] * t;
    };
    // Trapezoids over the band, split at every sample inside it: exact for the linear pieces.
    std::vector<double> points = {lambda0};
    for (double l : lambda)
        if (l > lambda0 && l < lambda1) points.push_back(l);
    points.push_back(lambda1);
    double sum = 0;
    for (size_t i = 1; i < points.size(); ++i)
        sum += 0.5 * (at(points[i - 1]) + at(points[i])) * (points[i] - points[i - 1]);
    return sum / (lambda1 - lambda0);
}

RGB sampledSpectrumToRGB(const std::vector<double>& lambda, const std::vector<double>& value) {
    return RGB(static_cast<float>(bandAverage(lambda, value, 600, 700)),
               static_cast<float>(bandAverage(lambda, value, 500, 600)),
               static_cast<float>(bandAverage(lambda, value, 400, 500)));
}

std::optional<RGB> namedSpectrum(const std::string& name) {
    // RGB fits of measured indices of refraction (the usual values for these metals).
    struct Named {
        const char* name;
        RGB value;
    };
    static const Named kNamed[] = {
        {"metal-Cu-eta", {0.200438f, 0.924033f, 1.10221f}},
        {"metal-Cu-k", {3.91295f, 2.45285f, 2.14219f}},
        {"metal-Au-eta", {0.143119f, 0.374957f, 1.44248f}},
        {"metal-Au-k", {3.98316f, 2.38572f, 1.60322f}},
        {"metal-Ag-eta", {0.155265f, 0.116723f, 0.138342f}},
        {"metal-Ag-k", {4.82835f, 3.12225f, 2.14696f}},
        {"metal-Al-eta", {1.65746f, 0.880369f, 0.521229f}},
        {"metal-Al-k", {9.22387f, 6.26952f, 4.837f}},
        {"glass-BK7", {1.5168f, 1.5168f, 1.5168f}},
        {"glass-BAF10", {1.67f, 1.67f, 1.67f}},
        {"glass-F11", {1.62f, 1.62f, 1.62f}},
        {"glass-F5", {1.6034f, 1.6034f, 1.6034f}},
        {"stdillum-D65", {1.0f, 1.0f, 1.0f}},
        {"illum-acesD60", {1.0f, 1.0f, 1.0f}},
    };
    for (const Named& n : kNamed)
        if (name == n.name) return n.value;
    return std::nullopt;
}

namespace {

// Planck's law, normalized as pbrt does: pbrt-v2/v3 divide by the spectrum's peak (Wien's
// displacement law), pbrt-v4 scales to luminance 1.
RGB blackbodyRGB(double kelvin, bool unitLuminance) {
    auto planck = [&](double nm) {
        const double c = 299792458.0, h = 6.62606957e-34, kb = 1.3806488e-23;
        const double l = nm * 1e-9;
        return (2 * h * c * c) / (std::pow(l, 5) * (std::exp((h * c) / (l * kb * kelvin)) - 1));
    };
    std::vector<double> lambda, value;
    for (double l = 400; l <= 700; l += 5) {
        lambda.push_back(l);
        value.push_back(planck(l));
    }
    RGB c = sampledSpectrumToRGB(lambda, value);
    if (unitLuminance) {
        const float y = luminance(c);
        return y > 0 ? c / y : RGB(0.0f);
    }
    const double peak = planck(2.8977721e-3 / kelvin * 1e9);
    return peak > 0 ? c / static_cast<float>(peak) : RGB(0.0f);
}

RGB readSpectrumFile(const Param& param, const std::string& file, const std::string& baseDir) {
    std::filesystem::path path(file);
    if (path.is_relative() && !baseDir.empty()) path = std::filesystem::path(baseDir) / path;
    std::ifstream in(path);
    if (!in)
        throwSceneError(param.location, "cannot open spectrum file '" + path.string() + "' for '" +
                                            param.declaration() + "'");
    Stats::instance().addFileRead(path.string());
    std::vector<double> lambda, value;
    std::string line;
    while (std::getline(in, line)) {
        line = line.substr(0, line.find('#'));
        std::istringstream fields(line);
        double l, v;
        while (fields >> l >> v) {
            lambda.push_back(l);
            value.push_back(v);
        }
    }
    bool sorted = std::is_sorted(lambda.begin(), lambda.end());
    if (lambda.empty() || !sorted)
        throwSceneError(param.location, "spectrum file '" + path.string() +
                                            "' holds no increasing wavelength-value pairs");
    return sampledSpectrumToRGB(lambda, value);
}

}  // namespace

RGB spectrumParameter(const Param& param, const std::string& baseDirectory) {
    param.used = true;
    const std::vector<double>& v = param.numbers;
    auto finite = [&](const RGB& c) {
        if (!std::isfinite(c.r) || !std::isfinite(c.g) || !std::isfinite(c.b))
            throwSceneError(param.location, "'" + param.declaration() + "' is not finite");
        return c;
    };
    switch (param.type) {
        case ParamType::RGB:
            if (v.size() != 3)
                throwSceneError(param.location, "'" + param.declaration() +
                                                    "' needs 3 values, got " +
                                                    std::to_string(v.size()));
            return finite(RGB(v[0], v[1], v[2]));
        case ParamType::XYZ: {
            if (v.size() != 3)
                throwSceneError(param.location, "'" + param.declaration() +
                                                    "' needs 3 values, got " +
                                                    std::to_string(v.size()));
            const double x = v[0], y = v[1], z = v[2];
            return finite(RGB(3.2404542 * x - 1.5371385 * y - 0.4985314 * z,
                              -0.9692660 * x + 1.8760108 * y + 0.0415560 * z,
                              0.0556434 * x - 0.2040259 * y + 1.0572252 * z));
        }
        case ParamType::Blackbody: {
            // pbrt-v2/v3: pairs (temperature, scale); pbrt-v4: one temperature, normalized.
            if (v.empty() || v.size() > 2 || !(v[0] > 0))
                throwSceneError(param.location, "'" + param.declaration() +
                                                    "' needs a positive temperature in kelvin "
                                                    "(and, pbrt-v2/v3, a scale)");
            if (v.size() == 2) return finite(blackbodyRGB(v[0], false) * static_cast<float>(v[1]));
            return finite(blackbodyRGB(v[0], true));
        }
        case ParamType::Spectrum: {
            if (!param.strings.empty()) {
                if (std::optional<RGB> named = namedSpectrum(param.strings[0])) return *named;
                return readSpectrumFile(param, param.strings[0], baseDirectory);
            }
            if (v.size() < 2 || v.size() % 2 != 0)
                throwSceneError(param.location,
                                "'" + param.declaration() + "' needs wavelength-value pairs");
            std::vector<double> lambda, value;
            for (size_t i = 0; i + 1 < v.size(); i += 2) {
                lambda.push_back(v[i]);
                value.push_back(v[i + 1]);
            }
            if (!std::is_sorted(lambda.begin(), lambda.end()))
                throwSceneError(param.location,
                                "'" + param.declaration() + "': wavelengths must increase");
            return finite(sampledSpectrumToRGB(lambda, value));
        }
        case ParamType::Float:
        case ParamType::Integer:
            // A grey value (pbrt-v4 writes scales as floats).
            if (v.size() != 1)
                throwSceneError(
                    param.location,
                    "'" + param.declaration() + "' needs 1 value, got " + std::to_string(v.size()));
            return finite(RGB(static_cast<float>(v[0])));
        default:
            throwSceneError(param.location,
                            "'" + param.declaration() + "' is not a colour or spectrum");
    }
}

}  // namespace pbrt
