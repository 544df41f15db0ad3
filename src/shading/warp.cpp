#include "shading/warp.h"

#include <algorithm>
#include <cmath>

namespace pbrt {

Distribution1D::Distribution1D(std::vector<float> values) : values_(std::move(values)) {
    const size_t n = values_.size();
    cdf_.assign(n + 1, 0.0f);
    double sum = 0;
    for (size_t i = 0; i < n; ++i) {
        sum += std::max(values_[i], 0.0f);
        cdf_[i + 1] = static_cast<float>(sum);
    }
    integral_ = n > 0 ? static_cast<float>(sum / static_cast<double>(n)) : 0.0f;
    if (sum > 0) {
        for (size_t i = 1; i <= n; ++i) cdf_[i] = static_cast<float>(cdf_[i] / sum);
    } else {
        for (size_t i = 1; i <= n; ++i) cdf_[i] = static_cast<float>(i) / static_cast<float>(n);
    }
    if (n > 0) cdf_[n] = 1.0f;
}

namespace {
int findPiece(const std::vector<float>& cdf, float u) {
    // Largest i with cdf[i] <= u, clamped to a valid piece.
    auto it = std::upper_bound(cdf.begin(), cdf.end(), u);
    int i = static_cast<int>(it - cdf.begin()) - 1;
    return std::clamp(i, 0, static_cast<int>(cdf.size()) - 2);
}
}  // namespace

float Distribution1D::sample(float u, float* pdf, int* offset) const {
    const int i = findPiece(cdf_, u);
    if (offset) *offset = i;
    const float width = cdf_[i + 1] - cdf_[i];
    float du = width > 0 ? (u - cdf_[i]) / width : 0.5f;
    const float n = static_cast<float>(count());
    if (pdf) *pdf = integral_ > 0 ? std::max(values_[i], 0.0f) / integral_ : 1.0f;
    float x = std::min((static_cast<float>(i) + du) / n, 0.99999994f);
    // Rounding can carry x into a neighbouring piece (as pdf() finds it: floor(x * n)), even
    // into one of value 0: keep it inside piece i, so that pdf(x) is the density returned.
    while (x > 0 && static_cast<int>(x * n) > i) x = std::nextafter(x, 0.0f);
    while (x < 0.99999994f && static_cast<int>(x * n) < i) x = std::nextafter(x, 1.0f);
    return x;
}

int Distribution1D::sampleDiscrete(float u, float* probability) const {
    const int i = findPiece(cdf_, u);
    if (probability) *probability = cdf_[i + 1] - cdf_[i];
    return i;
}

float Distribution1D::pdf(float x) const {
    if (values_.empty()) return 0;
    const int i = std::clamp(static_cast<int>(x * static_cast<float>(count())), 0, count() - 1);
    return integral_ > 0 ? std::max(values_[i], 0.0f) / integral_ : 1.0f;
}

Distribution2D::Distribution2D(const std::vector<float>& values, int nu, int nv) {
    std::vector<float> marginal(static_cast<size_t>(nv));
    rows_.reserve(static_cast<size_t>(nv));
    for (int v = 0; v < nv; ++v) {
        std::vector<float> row(values.begin() + static_cast<ptrdiff_t>(v) * nu,
                               values.begin() + static_cast<ptrdiff_t>(v + 1) * nu);
        rows_.emplace_back(std::move(row));
        marginal[static_cast<size_t>(v)] = rows_.back().integral();
    }
    marginal_ = Distribution1D(std::move(marginal));
}

glm::vec2 Distribution2D::sample(const glm::vec2& u, float* pdf) const {
    float pdfV = 0, pdfU = 0;
    int row = 0;
    const float v = marginal_.sample(u.y, &pdfV, &row);
    const float x = rows_[static_cast<size_t>(row)].sample(u.x, &pdfU, nullptr);
    if (pdf) *pdf = pdfU * pdfV;
    return {x, v};
}

float Distribution2D::pdf(const glm::vec2& p) const {
    const int nv = marginal_.count();
    const int row = std::clamp(static_cast<int>(p.y * static_cast<float>(nv)), 0, nv - 1);
    return rows_[static_cast<size_t>(row)].pdf(p.x) * marginal_.pdf(p.y);
}

}  // namespace pbrt
