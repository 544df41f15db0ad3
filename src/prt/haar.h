// The orthonormal 2D Haar wavelet transform of a square (the non-standard decomposition), for
// all-frequency relighting with cube maps (Ng, Ramamoorthi and Hanrahan 2003).
//
// Level by level, from the full R x R square down to 1 x 1, each 2 x 2 block of the current
// s x s average square (a = (2i, 2j), b = (2i+1, 2j), c = (2i, 2j+1), d = (2i+1, 2j+1)) becomes
//     (i, j)           (a + b + c + d) / 2     average (kept for the next level)
//     (i + s/2, j)     (a - b + c - d) / 2     horizontal detail
//     (i, j + s/2)     (a + b - c - d) / 2     vertical detail
//     (i + s/2, j + s/2) (a - b - c + d) / 2   diagonal detail
// The factor 1/2 makes every step orthonormal: sums of squares and inner products are kept,
// and the final (0, 0) entry is the sum over the square divided by R. Squares are row-major,
// (i, j) at j * R + i, like the hemicube faces.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace pbrt::prt {

// Whether n is a power of two (1, 2, 4, ...).
constexpr bool isPowerOfTwo(int64_t n) {
    return n > 0 && (n & (n - 1)) == 0;
}

// In place. Throws std::invalid_argument unless resolution is a power of two.
void haar2D(double* square, int resolution);
void inverseHaar2D(double* square, int resolution);

// Indices of the n entries of largest |value| (ties go to the smaller index), ordered by
// decreasing |value|; all indices when n >= magnitudes.size(). For approximating lighting.
std::vector<uint32_t> largestCoefficients(const std::vector<double>& magnitudes, size_t n);

}  // namespace pbrt::prt
