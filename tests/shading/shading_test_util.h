// Helpers shared by the shading library's tests: seeded random numbers, parameter
// construction, a Diagnostics that collects its messages, and Monte Carlo accumulators whose
// tolerances come from the sample variance.
#pragma once

#include <cmath>
#include <string>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "core/plugin/sampling.h"
#include "core/runtime/error.h"
#include "core/scene/params.h"

namespace pbrt::test {

// A fixed-seed source of uniform numbers in [0, 1).
class Uniform {
  public:
    explicit Uniform(uint64_t seed, uint64_t stream = 7) : rng_(seed, stream) {}
    float next() { return rng_.nextFloat(); }
    glm::vec2 next2() {
        const float a = next();
        return {a, next()};
    }

  private:
    Rng rng_;
};

// Running mean and variance (Welford) of a Monte Carlo estimator.
class Estimate {
  public:
    void add(double x) {
        ++n_;
        const double d = x - mean_;
        mean_ += d / static_cast<double>(n_);
        m2_ += d * (x - mean_);
    }
    double mean() const { return mean_; }
    double variance() const { return n_ > 1 ? m2_ / static_cast<double>(n_ - 1) : 0.0; }
    // Standard error of the mean.
    double error() const { return n_ > 0 ? std::sqrt(variance() / static_cast<double>(n_)) : 0; }
    long count() const { return n_; }

  private:
    long n_ = 0;
    double mean_ = 0, m2_ = 0;
};

// Per-channel estimates of an RGB integral.
struct Estimate3 {
    Estimate c[3];
    void add(const glm::vec3& v) {
        for (int i = 0; i < 3; ++i) c[i].add(v[i]);
    }
};

// How many standard errors a Monte Carlo comparison allows. With fixed seeds every test is
// deterministic; 5 sigma keeps a correct implementation passing for any seed with
// probability ~1 - 6e-7 per comparison, while a wrong density (a biased estimate) shows
// as a deviation of many sigma at these sample counts.
constexpr double kSigmas = 5.0;

inline Param numberParam(ParamType type, const std::string& name, std::vector<double> numbers) {
    Param p;
    p.type = type;
    p.typeName = paramTypeName(type);
    p.name = name;
    p.numbers = std::move(numbers);
    return p;
}
inline Param floatParam(const std::string& name, double v) {
    return numberParam(ParamType::Float, name, {v});
}
inline Param intParam(const std::string& name, int v) {
    return numberParam(ParamType::Integer, name, {static_cast<double>(v)});
}
inline Param rgbParam(const std::string& name, double r, double g, double b) {
    return numberParam(ParamType::RGB, name, {r, g, b});
}
inline Param point3Param(const std::string& name, double x, double y, double z) {
    return numberParam(ParamType::Point3, name, {x, y, z});
}
inline Param stringParam(const std::string& name, const std::string& value,
                         ParamType type = ParamType::String) {
    Param p;
    p.type = type;
    p.typeName = paramTypeName(type);
    p.name = name;
    p.strings = {value};
    return p;
}
inline Param textureParam(const std::string& name, const std::string& texture) {
    return stringParam(name, texture, ParamType::Texture);
}
inline Param boolParam(const std::string& name, bool v) {
    Param p;
    p.type = ParamType::Bool;
    p.typeName = "bool";
    p.name = name;
    p.bools = {v};
    return p;
}

// A Diagnostics whose messages are kept (and not printed).
struct CollectedDiagnostics {
    std::vector<std::string> formatted;
    Diagnostics diagnostics{[this](const std::string& m) { formatted.push_back(m); }};
    size_t count() const { return formatted.size(); }
    bool anyContains(const std::string& text) const {
        for (const std::string& m : formatted)
            if (m.find(text) != std::string::npos) return true;
        return false;
    }
};

// A unit direction at polar angle theta (radians) from n, at azimuth phi about n.
inline glm::vec3 directionAround(const glm::vec3& n, float theta, float phi) {
    const glm::vec3 helper = std::abs(n.x) < 0.9f ? glm::vec3(1, 0, 0) : glm::vec3(0, 1, 0);
    const glm::vec3 s = glm::normalize(glm::cross(helper, n));
    const glm::vec3 t = glm::cross(n, s);
    return glm::normalize(std::sin(theta) * (std::cos(phi) * s + std::sin(phi) * t) +
                          std::cos(theta) * n);
}

inline float degrees(float d) {
    return d * 3.14159265358979323846f / 180.0f;
}

// |a - b| <= tolerance * max(|a|, |b|), or both tiny.
inline bool relativelyEqual(double a, double b, double tolerance, double tiny = 1e-12) {
    const double scale = std::max(std::abs(a), std::abs(b));
    return std::abs(a - b) <= tolerance * scale || scale <= tiny;
}

}  // namespace pbrt::test
