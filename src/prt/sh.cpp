#include "prt/sh.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace pbrt::prt {

int shCoefficientCount(int order) {
    if (order < 1 || order > kMaxShOrder)
        throw std::invalid_argument("spherical harmonics order " + std::to_string(order) +
                                    " is outside 1.." + std::to_string(kMaxShOrder));
    return order * order;
}

void shEvaluate(int order, const glm::dvec3& d, double* out) {
    shCoefficientCount(order);
    const double x = d.x, y = d.y, z = d.z;
    constexpr double kInvFourPi = 0.079577471545947667884;  // 1 / (4 pi)
    const double sqrt2 = std::sqrt(2.0);
    // c = Re (x + i y)^m, s = Im (x + i y)^m; nmm = N_mm (the normalized P_m^m without its
    // sin^m(theta), which lives in c and s).
    double c = 1, s = 0;
    double nmm = std::sqrt(kInvFourPi);
    for (int m = 0; m < order; ++m) {
        if (m > 0) {
            const double c1 = x * c - y * s;
            s = x * s + y * c;
            c = c1;
            nmm *= std::sqrt((2.0 * m + 1) / (2.0 * m));
        }
        // N_lm for l = m, m + 1, ... by the normalized three-term recurrence.
        double prev = 0, cur = nmm;
        for (int l = m; l < order; ++l) {
            if (l == m + 1) {
                prev = cur;
                cur = std::sqrt(2.0 * m + 3) * z * nmm;
            } else if (l > m + 1) {
                const double l2 = static_cast<double>(l) * l, m2 = static_cast<double>(m) * m;
                const double a = std::sqrt((4 * l2 - 1) / (l2 - m2));
                const double lm1 = l - 1.0;
                const double b = std::sqrt((lm1 * lm1 - m2) / (4 * lm1 * lm1 - 1));
                const double next = a * (z * cur - b * prev);
                prev = cur;
                cur = next;
            }
            const int centre = l * (l + 1);
            if (m == 0) {
                out[centre] = cur;
            } else {
                out[centre + m] = sqrt2 * cur * c;
                out[centre - m] = sqrt2 * cur * s;
            }
        }
    }
}

}  // namespace pbrt::prt
