#include "core/distribution.h"
#include <algorithm>

namespace musa {

Distribution1D::Distribution1D(const std::vector<float> &w) : func_(w), cdf_(w.size() + 1, 0.0) {
    size_t n = w.size();
    for (size_t i = 0; i < n; ++i) cdf_[i + 1] = cdf_[i] + double(std::max(0.0f, func_[i])) / double(n);
    integral_ = cdf_[n];
    if (integral_ > 0) {
        for (size_t i = 1; i <= n; ++i) cdf_[i] /= integral_;
    } else {
        for (size_t i = 1; i <= n; ++i) cdf_[i] = double(i) / double(n);
    }
    cdf_[n] = 1;
}

size_t Distribution1D::sampleDiscrete(float u, float *pmfOut, float *uRemapped) const {
    size_t n = func_.size();
    // Largest i with cdf[i] <= u, skipping zero-probability entries.
    size_t i = size_t(std::upper_bound(cdf_.begin(), cdf_.end(), double(u)) - cdf_.begin());
    i = std::min(n - 1, i == 0 ? 0 : i - 1);
    while (i + 1 < n && cdf_[i + 1] == cdf_[i]) ++i;
    double width = cdf_[i + 1] - cdf_[i];
    if (pmfOut) *pmfOut = float(width);
    if (uRemapped) *uRemapped = width > 0 ? std::min(float((u - cdf_[i]) / width), 0x1.fffffep-1f) : 0;
    return i;
}

float Distribution1D::pmf(size_t i) const { return i < func_.size() ? float(cdf_[i + 1] - cdf_[i]) : 0; }

float Distribution1D::sampleContinuous(float u, float *pdfOut, size_t *index) const {
    float remapped;
    size_t i = sampleDiscrete(u, nullptr, &remapped);
    size_t n = func_.size();
    if (pdfOut) *pdfOut = integral_ > 0 ? float(func_[i] / integral_) : 1.0f;
    if (index) *index = i;
    return std::min((float(i) + remapped) / float(n), 0x1.fffffep-1f);
}

float Distribution1D::pdfContinuous(float x) const {
    size_t n = func_.size();
    if (n == 0 || !(x >= 0 && x < 1)) return 0;
    size_t i = std::min(n - 1, size_t(x * float(n)));
    return integral_ > 0 ? float(func_[i] / integral_) : 1.0f;
}

Distribution2D::Distribution2D(const std::vector<float> &weights, int width, int height) : h_(height) {
    std::vector<float> rowSums(static_cast<size_t>(height));
    conditional_.reserve(size_t(height));
    for (int y = 0; y < height; ++y) {
        std::vector<float> row(weights.begin() + size_t(y) * width, weights.begin() + size_t(y + 1) * width);
        conditional_.emplace_back(row);
        rowSums[size_t(y)] = float(conditional_.back().integral());
    }
    marginal_ = Distribution1D(rowSums);
}

Vec2f Distribution2D::sample(Vec2f u, float *pdfOut) const {
    float pdfV, pdfU;
    size_t row;
    float v = marginal_.sampleContinuous(u.y, &pdfV, &row);
    float x = conditional_[row].sampleContinuous(u.x, &pdfU);
    if (pdfOut) *pdfOut = pdfU * pdfV;
    return {x, v};
}

float Distribution2D::pdf(Vec2f uv) const {
    if (!(uv.x >= 0 && uv.x < 1 && uv.y >= 0 && uv.y < 1)) return 0;
    size_t row = std::min(size_t(h_ - 1), size_t(uv.y * float(h_)));
    return marginal_.pdfContinuous(uv.y) * conditional_[row].pdfContinuous(uv.x);
}

}  // namespace musa
