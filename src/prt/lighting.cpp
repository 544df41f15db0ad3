#include "prt/lighting.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include <glm/geometric.hpp>
#include <glm/matrix.hpp>

#include "core/geometry/transform.h"
#include "core/hemicube/hemicube.h"
#include "prt/haar.h"
#include "prt/sh.h"

namespace pbrt::prt {

namespace {

constexpr double kPiD = 3.14159265358979323846;

// The lookup of an environment with its inverse computed once.
class Lookup {
  public:
    explicit Lookup(const Environment& env)
        : env_(env), worldToLight_(glm::inverse(env.lightToWorld)) {}

    bool constant() const { return env_.latlong.pixels.empty(); }

    glm::dvec3 world(const glm::dvec3& w) const { return local(worldToLight_ * w); }

    // s = phi / 2 pi, t = theta / pi of a light-space direction (light.cpp's directionToLatLong
    // in double precision).
    static void latLong(const glm::dvec3& w, double* s, double* t) {
        const double theta = std::atan2(std::sqrt(w.x * w.x + w.y * w.y), w.z);
        double phi = std::atan2(w.y, w.x);
        if (phi < 0) phi += 2 * kPiD;
        *s = phi / (2 * kPiD);
        *t = theta / kPiD;
    }

    glm::dvec3 local(const glm::dvec3& w) const {
        if (constant()) return env_.scale;
        double s, t;
        latLong(w, &s, &t);
        return atLatLong(s, t);
    }

    // Bilinear, wrapping in phi and clamping in theta, as the infinite light.
    glm::dvec3 atLatLong(double s, double t) const {
        if (constant()) return env_.scale;
        const RGBImage& image = env_.latlong;
        const int width = image.width, height = image.height;
        const double x = s * width - 0.5, y = t * height - 0.5;
        const double fx = std::floor(x), fy = std::floor(y);
        const double ax = x - fx, ay = y - fy;
        const int x0 = static_cast<int>(fx), y0 = static_cast<int>(fy);
        auto texel = [&](int i, int j) {
            i = ((i % width) + width) % width;
            j = std::clamp(j, 0, height - 1);
            const glm::vec3& c = image.pixels[static_cast<size_t>(j) * width + i];
            auto clean = [](float v) { return std::isfinite(v) && v > 0 ? double(v) : 0.0; };
            return glm::dvec3(clean(c.r), clean(c.g), clean(c.b));
        };
        return env_.scale *
               ((1 - ax) * (1 - ay) * texel(x0, y0) + ax * (1 - ay) * texel(x0 + 1, y0) +
                (1 - ax) * ay * texel(x0, y0 + 1) + ax * ay * texel(x0 + 1, y0 + 1));
    }

  private:
    const Environment& env_;
    glm::dmat3 worldToLight_;
};

void checkImage(const Environment& env) {
    const RGBImage& image = env.latlong;
    if (image.pixels.empty()) return;
    if (image.width < 1 || image.height < 1 ||
        image.pixels.size() != static_cast<size_t>(image.width) * image.height)
        throw std::invalid_argument("environment: the image is " + std::to_string(image.width) +
                                    " x " + std::to_string(image.height) + " with " +
                                    std::to_string(image.pixels.size()) + " pixels");
}

void checkSupersample(int supersample) {
    if (supersample < 1 || supersample > 64)
        throw std::invalid_argument("environment projection: supersample " +
                                    std::to_string(supersample) + " is outside 1..64");
}

}  // namespace

glm::dvec3 environmentRadiance(const Environment& env, const glm::dvec3& w) {
    checkImage(env);
    return Lookup(env).world(w);
}

std::vector<glm::dvec3> shProjectEnvironment(const Environment& env, int order, int supersample) {
    const int count = shCoefficientCount(order);
    checkSupersample(supersample);
    checkImage(env);
    std::vector<glm::dvec3> out(count, glm::dvec3(0.0));
    if (env.latlong.pixels.empty()) {
        out[0] = env.scale * std::sqrt(4 * kPiD);
        return out;
    }
    const Lookup lookup(env);
    const int width = env.latlong.width * supersample, height = env.latlong.height * supersample;
    const double dPhi = 2 * kPiD / width;
    std::vector<double> y(count);
    // Row by row (constant theta), so each row's sum is accumulated separately.
    std::vector<glm::dvec3> row(count);
    for (int v = 0; v < height; ++v) {
        const double theta0 = kPiD * v / height, theta1 = kPiD * (v + 1) / height;
        const double solid = dPhi * (std::cos(theta0) - std::cos(theta1));
        const double t = (v + 0.5) / height;
        const double theta = kPiD * t, sinTheta = std::sin(theta), cosTheta = std::cos(theta);
        std::fill(row.begin(), row.end(), glm::dvec3(0.0));
        for (int u = 0; u < width; ++u) {
            const double s = (u + 0.5) / width, phi = 2 * kPiD * s;
            const glm::dvec3 radiance = lookup.atLatLong(s, t);
            if (radiance == glm::dvec3(0.0)) continue;
            const glm::dvec3 local(sinTheta * std::cos(phi), sinTheta * std::sin(phi), cosTheta);
            shEvaluate(order, glm::normalize(env.lightToWorld * local), y.data());
            for (int k = 0; k < count; ++k) row[k] += radiance * y[k];
        }
        for (int k = 0; k < count; ++k) out[k] += row[k] * solid;
    }
    return out;
}

std::vector<glm::dvec3> haarProjectEnvironment(const Environment& env, int resolution,
                                               int supersample) {
    if (!isPowerOfTwo(resolution) || resolution > kMaxHemicubeResolution)
        throw std::invalid_argument("Haar lighting: cube map resolution " +
                                    std::to_string(resolution) + " is not a power of two up to " +
                                    std::to_string(kMaxHemicubeResolution));
    checkSupersample(supersample);
    checkImage(env);
    const Lookup lookup(env);
    const size_t perFace = static_cast<size_t>(resolution) * resolution;
    std::vector<glm::dvec3> out(kCubeFaceCount * perFace);
    std::vector<double> channel(perFace);
    const int cells = resolution * supersample;
    for (int f = 0; f < kCubeFaceCount; ++f) {
        const CubeFace face = *cubeFaceFromIndex(f);
        glm::dvec3* block = out.data() + f * perFace;
        for (int j = 0; j < resolution; ++j)
            for (int i = 0; i < resolution; ++i) {
                glm::dvec3 sum(0.0);
                double weight = 0;
                for (int b = 0; b < supersample; ++b)
                    for (int a = 0; a < supersample; ++a) {
                        const double s = (i * supersample + a + 0.5) / cells;
                        const double t = (j * supersample + b + 0.5) / cells;
                        const glm::dvec3 d = cubeFaceDirection(face, s, t);
                        // Solid angle per unit face area: (1 + sc^2 + tc^2)^(-3/2).
                        const double length2 = glm::dot(d, d);
                        const double w = 1 / (length2 * std::sqrt(length2));
                        sum += w * lookup.world(d / std::sqrt(length2));
                        weight += w;
                    }
                block[texelIndex(i, j, resolution)] = sum / weight;
            }
        for (int c = 0; c < 3; ++c) {
            for (size_t t = 0; t < perFace; ++t) channel[t] = block[t][c];
            haar2D(channel.data(), resolution);
            for (size_t t = 0; t < perFace; ++t) block[t][c] = channel[t];
        }
    }
    return out;
}

void keepLargest(std::vector<glm::dvec3>& coefficients, size_t n) {
    if (n >= coefficients.size()) return;
    std::vector<double> magnitudes(coefficients.size());
    for (size_t k = 0; k < coefficients.size(); ++k) {
        const glm::dvec3& c = coefficients[k];
        magnitudes[k] = std::abs(0.2126 * c.r + 0.7152 * c.g + 0.0722 * c.b);
    }
    std::vector<uint32_t> keep = largestCoefficients(magnitudes, n);
    std::vector<glm::dvec3> kept(coefficients.size(), glm::dvec3(0.0));
    for (uint32_t k : keep) kept[k] = coefficients[k];
    coefficients.swap(kept);
}

glm::dmat3 rotationMatrix(double degrees, const glm::dvec3& axis) {
    return glm::dmat3(rotateMatrix(degrees, axis));
}

}  // namespace pbrt::prt
