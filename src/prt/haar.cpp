#include "prt/haar.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <string>

namespace pbrt::prt {

namespace {

void checkResolution(int resolution) {
    if (!isPowerOfTwo(resolution))
        throw std::invalid_argument("Haar transform: resolution " + std::to_string(resolution) +
                                    " is not a power of two");
}

}  // namespace

void haar2D(double* square, int resolution) {
    checkResolution(resolution);
    const size_t r = static_cast<size_t>(resolution);
    std::vector<double> level(r * r);
    for (size_t size = r; size >= 2; size /= 2) {
        const size_t half = size / 2;
        for (size_t j = 0; j < half; ++j)
            for (size_t i = 0; i < half; ++i) {
                const double a = square[(2 * j) * r + 2 * i];
                const double b = square[(2 * j) * r + 2 * i + 1];
                const double c = square[(2 * j + 1) * r + 2 * i];
                const double d = square[(2 * j + 1) * r + 2 * i + 1];
                level[j * r + i] = 0.5 * (a + b + c + d);
                level[j * r + i + half] = 0.5 * (a - b + c - d);
                level[(j + half) * r + i] = 0.5 * (a + b - c - d);
                level[(j + half) * r + i + half] = 0.5 * (a - b - c + d);
            }
        for (size_t j = 0; j < size; ++j)
            std::copy(level.begin() + j * r, level.begin() + j * r + size, square + j * r);
    }
}

void inverseHaar2D(double* square, int resolution) {
    checkResolution(resolution);
    const size_t r = static_cast<size_t>(resolution);
    std::vector<double> level(r * r);
    for (size_t size = 2; size <= r; size *= 2) {
        const size_t half = size / 2;
        for (size_t j = 0; j < half; ++j)
            for (size_t i = 0; i < half; ++i) {
                const double avg = square[j * r + i];
                const double h = square[j * r + i + half];
                const double v = square[(j + half) * r + i];
                const double g = square[(j + half) * r + i + half];
                level[(2 * j) * r + 2 * i] = 0.5 * (avg + h + v + g);
                level[(2 * j) * r + 2 * i + 1] = 0.5 * (avg - h + v - g);
                level[(2 * j + 1) * r + 2 * i] = 0.5 * (avg + h - v - g);
                level[(2 * j + 1) * r + 2 * i + 1] = 0.5 * (avg - h - v + g);
            }
        for (size_t j = 0; j < size; ++j)
            std::copy(level.begin() + j * r, level.begin() + j * r + size, square + j * r);
    }
}

std::vector<uint32_t> largestCoefficients(const std::vector<double>& magnitudes, size_t n) {
    std::vector<uint32_t> order(magnitudes.size());
    std::iota(order.begin(), order.end(), 0u);
    n = std::min(n, order.size());
    // NaN counts as smallest, so that the ordering stays a strict weak one.
    auto magnitude = [&](uint32_t k) {
        return std::isnan(magnitudes[k]) ? -1.0 : std::abs(magnitudes[k]);
    };
    auto larger = [&](uint32_t a, uint32_t b) {
        const double ma = magnitude(a), mb = magnitude(b);
        if (ma != mb) return ma > mb;
        return a < b;
    };
    std::partial_sort(order.begin(), order.begin() + static_cast<std::ptrdiff_t>(n), order.end(),
                      larger);
    order.resize(n);
    return order;
}

}  // namespace pbrt::prt
