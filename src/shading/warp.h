// Mappings from uniform samples in [0,1)^2 to directions and points, with their densities, and
// piecewise-constant distributions (1D and 2D) for importance sampling tabulated functions.
#pragma once

#include <algorithm>
#include <cmath>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

namespace pbrt {

constexpr float kPi = 3.14159265358979323846f;
constexpr float kInvPi = 0.31830988618379067154f;

// An orthonormal frame whose z axis is n (n must be unit length).
struct ShadingFrame {
    glm::vec3 s, t, n;
    ShadingFrame() : s(1, 0, 0), t(0, 1, 0), n(0, 0, 1) {}
    explicit ShadingFrame(const glm::vec3& normal) : n(normal) {
        // Duff et al. 2017 (branchless orthonormal basis).
        const float sign = std::copysign(1.0f, n.z);
        const float a = -1.0f / (sign + n.z);
        const float b = n.x * n.y * a;
        s = glm::vec3(1.0f + sign * n.x * n.x * a, sign * b, -sign * n.x);
        t = glm::vec3(b, sign + n.y * n.y * a, -n.y);
    }
    glm::vec3 toLocal(const glm::vec3& v) const {
        return {glm::dot(v, s), glm::dot(v, t), glm::dot(v, n)};
    }
    glm::vec3 toWorld(const glm::vec3& v) const { return s * v.x + t * v.y + n * v.z; }
};

inline glm::vec2 concentricDisk(const glm::vec2& u) {
    const float x = 2 * u.x - 1, y = 2 * u.y - 1;
    if (x == 0 && y == 0) return {0, 0};
    float r, theta;
    if (std::abs(x) > std::abs(y)) {
        r = x;
        theta = (kPi / 4) * (y / x);
    } else {
        r = y;
        theta = kPi / 2 - (kPi / 4) * (x / y);
    }
    return {r * std::cos(theta), r * std::sin(theta)};
}

// Cosine-weighted about +z; density cos(theta) / pi.
inline glm::vec3 cosineHemisphere(const glm::vec2& u) {
    const glm::vec2 d = concentricDisk(u);
    const float z = std::sqrt(std::max(0.0f, 1 - d.x * d.x - d.y * d.y));
    return {d.x, d.y, z};
}

inline glm::vec3 uniformSphere(const glm::vec2& u) {
    const float z = 1 - 2 * u.x;
    const float r = std::sqrt(std::max(0.0f, 1 - z * z));
    const float phi = 2 * kPi * u.y;
    return {r * std::cos(phi), r * std::sin(phi), z};
}
constexpr float kUniformSpherePdf = 1.0f / (4 * kPi);

inline glm::vec3 uniformHemisphere(const glm::vec2& u) {
    const float z = u.x;
    const float r = std::sqrt(std::max(0.0f, 1 - z * z));
    const float phi = 2 * kPi * u.y;
    return {r * std::cos(phi), r * std::sin(phi), z};
}
constexpr float kUniformHemispherePdf = 1.0f / (2 * kPi);

// Uniform in the cone of directions within acos(cosMax) of +z; density 1 / (2 pi (1 - cosMax)).
inline glm::vec3 uniformCone(const glm::vec2& u, double cosMax) {
    const double cosTheta = 1 - u.x * (1 - cosMax);
    const double sinTheta = std::sqrt(std::max(0.0, 1 - cosTheta * cosTheta));
    const double phi = 2 * M_PI * u.y;
    return glm::vec3(glm::dvec3(std::cos(phi) * sinTheta, std::sin(phi) * sinTheta, cosTheta));
}

// Barycentrics (b0, b1) uniform over a triangle.
inline glm::vec2 uniformTriangle(const glm::vec2& u) {
    const float s = std::sqrt(u.x);
    return {1 - s, u.y * s};
}

// Veach's power heuristic (beta = 2) for one sample from each of two strategies.
inline float powerHeuristic(float pdfA, float pdfB) {
    const float a = pdfA * pdfA, b = pdfB * pdfB;
    if (std::isinf(a)) return std::isinf(b) ? 0.5f : 1.0f;  // a density past 1.8e19
    return a + b > 0 ? a / (a + b) : 0.0f;
}

// Piecewise-constant density over [0,1) proportional to the values (all >= 0).
class Distribution1D {
  public:
    Distribution1D() = default;
    explicit Distribution1D(std::vector<float> values);
    // Continuous sample in [0,1) and its density; *offset = the piece.
    float sample(float u, float* pdf, int* offset) const;
    int sampleDiscrete(float u, float* probability) const;
    float pdf(float x) const;  // density at x in [0,1)
    // The chance sampleDiscrete() picks piece i (uniform when every value is 0).
    float discreteProbability(int i) const {
        const float v = std::max(values_[static_cast<size_t>(i)], 0.0f);
        return integral_ > 0 ? v / (integral_ * static_cast<float>(count()))
                             : 1.0f / static_cast<float>(count());
    }
    float cdf(int i) const { return cdf_[static_cast<size_t>(i)]; }  // probability of pieces < i
    int count() const { return static_cast<int>(values_.size()); }
    float integral() const { return integral_; }  // mean of the values

  private:
    std::vector<float> values_, cdf_;
    float integral_ = 0;
};

// Piecewise-constant density over [0,1)^2 from a row-major table (nu columns, nv rows).
class Distribution2D {
  public:
    Distribution2D() = default;
    Distribution2D(const std::vector<float>& values, int nu, int nv);
    glm::vec2 sample(const glm::vec2& u, float* pdf) const;
    float pdf(const glm::vec2& p) const;

  private:
    std::vector<Distribution1D> rows_;
    Distribution1D marginal_;
};

}  // namespace pbrt
