#include "core/plugin/filter.h"

#include <algorithm>
#include <cmath>

#include "core/plugin/loader.h"
#include "core/runtime/suggest.h"

namespace pbrt {

PixelFilter::~PixelFilter() = default;

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kMaxRadius = 64;  // pixels; a film keeps (16 + 2 radius)^2 pixels per block

// The radius rows every table has: pbrt-v2/v3 "xwidth" (half the extent) and pbrt-v4 "xradius"
// (the same quantity).
std::vector<ParamSpec> radiusParams(const char* width) {
    const std::string w = width;
    return {
        {"float", "xwidth", w,
         "radius in x in pixels (pbrt-v2/v3 call it the width: half the extent), 0 to 64"},
        {"float", "ywidth", w, "radius in y in pixels"},
        {"float", "xradius", "", "pbrt-v4 spelling of xwidth (the same quantity); wins if given"},
        {"float", "yradius", "", "pbrt-v4 spelling of ywidth"}};
}

PluginInfo filterInfo(const char* name, const char* summary, const char* width,
                      std::vector<ParamSpec> extra, const char* details = "") {
    std::vector<ParamSpec> params = radiusParams(width);
    params.insert(params.end(), extra.begin(), extra.end());
    PluginInfo info{PluginCategory::Film, name, summary, std::move(params), {}, {}, details};
    info.noun = "pixel filter";
    return info;
}

const PluginInfo& boxInfo() {
    static const PluginInfo kInfo =
        filterInfo("box",
                   "Equal weight within the radius; the default box of radius 0.5 averages each "
                   "pixel's own samples (the default filter).",
                   "0.5", {});
    return kInfo;
}

const PluginInfo& triangleInfo() {
    static const PluginInfo kInfo = filterInfo(
        "triangle", "A tent: weight (xwidth - |dx|) (ywidth - |dy|), falling to 0 at the radius.",
        "2", {});
    return kInfo;
}

const PluginInfo& gaussianInfo() {
    static const PluginInfo kInfo = filterInfo(
        "gaussian",
        "A Gaussian shifted to reach 0 at the radius: per axis exp(-alpha d^2) - "
        "exp(-alpha width^2).",
        "2",
        {{"float", "alpha", "2", "falloff rate (pbrt-v2/v3); larger is narrower"},
         {"float", "sigma", "0.5",
          "pbrt-v4 standard deviation in pixels; when given, alpha = 1 / (2 sigma^2) (the "
          "default 0.5 is alpha 2)"}},
        "Unknown filter names fall back to this filter with its defaults (and a warning). "
        "pbrt-v4's default radius is 1.5; write \"float xradius\" 1.5 \"float yradius\" 1.5 for "
        "its default look.");
    return kInfo;
}

const PluginInfo& mitchellInfo() {
    static const PluginInfo kInfo = filterInfo(
        "mitchell",
        "The Mitchell-Netravali cubic over [-width, width] per axis (negative lobes: sharper "
        "than the gaussian, slight ringing).",
        "2",
        {{"float", "B", "0.333333", "B of the cubic family (1/3)"},
         {"float", "C", "0.333333",
          "C of the cubic family (1/3); B + 2C = 1 avoids most "
          "artifacts"}});
    return kInfo;
}

const PluginInfo& sincInfo() {
    static const PluginInfo kInfo =
        filterInfo("sinc",
                   "Lanczos-windowed sinc (pbrt-v3/v4): per axis sinc(d) sinc(d / tau) within "
                   "the radius (negative lobes).",
                   "4", {{"float", "tau", "3", "cycles of the sinc inside the window"}});
    return kInfo;
}

class BoxFilter final : public PixelFilter {
  public:
    using PixelFilter::PixelFilter;

  protected:
    float profile(float, int) const override { return 1.0f; }
};

class TriangleFilter final : public PixelFilter {
  public:
    using PixelFilter::PixelFilter;

  protected:
    float profile(float d, int axis) const override {
        return std::max(0.0f, radius(axis) - std::abs(d));
    }
};

class GaussianFilter final : public PixelFilter {
  public:
    GaussianFilter(float xr, float yr, float alpha)
        : PixelFilter("gaussian", xr, yr),
          alpha_(alpha),
          edge_{std::exp(-alpha * xr * xr), std::exp(-alpha * yr * yr)} {}

  protected:
    float profile(float d, int axis) const override {
        return std::max(0.0f, std::exp(-alpha_ * d * d) - edge_[axis]);
    }

  private:
    float alpha_;
    float edge_[2];
};

class MitchellFilter final : public PixelFilter {
  public:
    MitchellFilter(float xr, float yr, float b, float c)
        : PixelFilter("mitchell", xr, yr), b_(b), c_(c) {}

  protected:
    // Mitchell and Netravali's cubic on [-2, 2], of t = 2 d / radius.
    float profile(float d, int axis) const override {
        const float t = std::abs(2.0f * d / radius(axis));
        const float b = b_, c = c_;
        if (t > 2.0f) return 0.0f;
        if (t > 1.0f)
            return ((-b - 6 * c) * t * t * t + (6 * b + 30 * c) * t * t + (-12 * b - 48 * c) * t +
                    (8 * b + 24 * c)) *
                   (1.0f / 6.0f);
        return ((12 - 9 * b - 6 * c) * t * t * t + (-18 + 12 * b + 6 * c) * t * t + (6 - 2 * b)) *
               (1.0f / 6.0f);
    }

  private:
    float b_, c_;
};

class SincFilter final : public PixelFilter {
  public:
    SincFilter(float xr, float yr, float tau) : PixelFilter("sinc", xr, yr), tau_(tau) {}

  protected:
    float profile(float d, int) const override { return sinc(d) * sinc(d / tau_); }

  private:
    static float sinc(float x) {
        const double px = kPi * x;
        return std::abs(px) < 1e-5 ? 1.0f : static_cast<float>(std::sin(px) / px);
    }
    float tau_;
};

double positiveParam(const PluginParams& params, const char* name, double max) {
    const double v = params.getFloat(name);
    if (!(v > 0 && v <= max))
        params.fail(name, std::string("pixel filter '") + params.info().name + "': 'float " + name +
                              "' must be greater than 0 and at most " +
                              std::to_string(static_cast<int>(max)) + ", got " + std::to_string(v));
    return v;
}

// The radius of one axis: the v4 spelling if given, else the v2/v3 one.
float radiusParam(const PluginParams& params, const char* radius, const char* width) {
    const bool v4 = params.has(radius);
    params.raw().markUsed(v4 ? width : radius);
    return static_cast<float>(positiveParam(params, v4 ? radius : width, kMaxRadius));
}

std::unique_ptr<PixelFilter> makeFilter(const std::string& name, const PluginParams& params,
                                        Diagnostics& diagnostics) {
    const float xr = radiusParam(params, "xradius", "xwidth");
    const float yr = radiusParam(params, "yradius", "ywidth");
    if (name == "box") return std::make_unique<BoxFilter>("box", xr, yr);
    if (name == "triangle") return std::make_unique<TriangleFilter>("triangle", xr, yr);
    if (name == "mitchell")
        return std::make_unique<MitchellFilter>(xr, yr, static_cast<float>(params.getFloat("B")),
                                                static_cast<float>(params.getFloat("C")));
    if (name == "sinc")
        return std::make_unique<SincFilter>(xr, yr,
                                            static_cast<float>(positiveParam(params, "tau", 1e6)));
    // gaussian
    double alpha = positiveParam(params, "alpha", 1e6);
    if (params.has("sigma")) {
        const double sigma = positiveParam(params, "sigma", 1e6);
        if (params.has("alpha"))
            diagnostics.warning(params.locationOf("alpha"),
                                "pixel filter 'gaussian' is given both 'float alpha' and 'float "
                                "sigma'; using sigma");
        alpha = 1.0 / (2.0 * sigma * sigma);
    }
    return std::make_unique<GaussianFilter>(xr, yr, static_cast<float>(alpha));
}

}  // namespace

const std::vector<const PluginInfo*>& pixelFilterTables() {
    static const std::vector<const PluginInfo*> kTables = {
        &boxInfo(), &gaussianInfo(), &mitchellInfo(), &sincInfo(), &triangleInfo()};
    return kTables;
}

const PluginInfo* findPixelFilterTable(const std::string& name) {
    for (const PluginInfo* info : pixelFilterTables())
        if (info->name == name) return info;
    return nullptr;
}

std::unique_ptr<PixelFilter> createPixelFilter(const PluginSpec& spec, Diagnostics& diagnostics) {
    if (!spec.given()) return std::make_unique<BoxFilter>("box", 0.5f, 0.5f);
    const PluginInfo* info = findPixelFilterTable(spec.name);
    if (!info) {
        std::vector<std::string> known;
        for (const PluginInfo* t : pixelFilterTables()) known.push_back(t->name);
        std::string message =
            "pixel filter '" + spec.name + "' is not in this build; using 'gaussian' in its place";
        std::vector<std::string> close = closestNames(spec.name, known);
        if (!close.empty()) message += " (did you mean " + quotedList(close) + "?)";
        diagnostics.warning(spec.location, message);
        spec.params.markAllUsed();  // they belong to the unknown filter
        static const ParamSet kEmpty;
        PluginParams defaults(kEmpty, gaussianInfo(), spec.location);
        return makeFilter("gaussian", defaults, diagnostics);
    }
    checkParameters(spec.params, *info, spec.location, diagnostics);
    PluginParams params(spec.params, *info, spec.location);
    return makeFilter(info->name, params, diagnostics);
}

}  // namespace pbrt
