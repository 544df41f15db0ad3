// Shared helpers of the PRT tests: quadratures over the sphere and small vismaps.
#pragma once

#include <cmath>
#include <functional>
#include <random>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/vec3.hpp>

namespace pbrt::prt::test {

constexpr double kPi = 3.14159265358979323846;

// Gauss-Legendre nodes and weights on [-1, 1] (Newton on P_n), exact for polynomials of degree
// 2n - 1.
inline void gaussLegendre(int n, std::vector<double>* nodes, std::vector<double>* weights) {
    nodes->resize(n);
    weights->resize(n);
    for (int i = 0; i < n; ++i) {
        double x = std::cos(kPi * (i + 0.75) / (n + 0.5));
        double dp = 0;
        for (int iteration = 0; iteration < 100; ++iteration) {
            double p0 = 1, p1 = x;
            for (int k = 2; k <= n; ++k) {
                const double p2 = ((2 * k - 1) * x * p1 - (k - 1) * p0) / k;
                p0 = p1;
                p1 = p2;
            }
            dp = n * (x * p1 - p0) / (x * x - 1);
            const double step = p1 / dp;
            x -= step;
            if (std::abs(step) < 1e-16) break;
        }
        (*nodes)[i] = x;
        (*weights)[i] = 2 / ((1 - x * x) * dp * dp);
    }
}

struct SphereSample {
    glm::dvec3 direction;
    double weight;
};

// A product quadrature over the sphere: n Gauss-Legendre nodes in cos theta times 2 n uniform
// angles in phi; exact for spherical polynomials of degree up to 2 n - 1.
inline std::vector<SphereSample> sphereQuadrature(int n) {
    std::vector<double> z, w;
    gaussLegendre(n, &z, &w);
    std::vector<SphereSample> out;
    const int m = 2 * n;
    for (int i = 0; i < n; ++i) {
        const double s = std::sqrt(1 - z[i] * z[i]);
        for (int j = 0; j < m; ++j) {
            const double phi = 2 * kPi * (j + 0.5) / m;
            out.push_back({{s * std::cos(phi), s * std::sin(phi), z[i]}, w[i] * 2 * kPi / m});
        }
    }
    return out;
}

inline glm::dvec3 randomDirection(std::mt19937_64& rng) {
    std::normal_distribution<double> normal;
    for (;;) {
        glm::dvec3 v(normal(rng), normal(rng), normal(rng));
        const double l = glm::length(v);
        if (l > 1e-6) return v / l;
    }
}

inline double relativeError(double a, double b) {
    return std::abs(a - b) / std::max(std::abs(b), 1e-300);
}

}  // namespace pbrt::prt::test
