#include "core/distribution.h"
#include <algorithm>
#include <cmath>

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

namespace {
/// (i + t) / n in float, nudged so that it maps back to cell i (pdf lookups multiply by
/// n and truncate; rounding could otherwise land on a neighbour with another density).
float cellPoint(size_t i, float t, size_t n) {
    float x = std::min((float(i) + t) / float(n), 0x1.fffffep-1f);
    while (x > 0 && size_t(x * float(n)) > i) x = std::nextafter(x, 0.0f);
    while (x < 0x1.fffffep-1f && size_t(x * float(n)) < i) x = std::nextafter(x, 1.0f);
    return x;
}

/// Largest i in [0, n) with cdf[i] <= u, for cdf[0] <= u: a binary search without
/// branches on the data (they would be mispredicted half the time).
template <typename T, typename U>
size_t lastNotAbove(const T *cdf, size_t n, U u) {
    const T *base = cdf;
    while (n > 1) {
        size_t half = n / 2;
        base = base[half] <= u ? base + half : base;
        n -= half;
    }
    return size_t(base - cdf);
}
}  // namespace

size_t Distribution1D::sampleDiscrete(float u, float *pmfOut, float *uRemapped) const {
    size_t n = func_.size();
    // cdf[i + 1] > u >= cdf[i]: a zero-probability entry (cdf[i + 1] == cdf[i]) is never picked.
    size_t i = lastNotAbove(cdf_.data(), n, double(u));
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
    return cellPoint(i, remapped, n);
}

float Distribution1D::pdfContinuous(float x) const {
    size_t n = func_.size();
    if (n == 0 || !(x >= 0 && x < 1)) return 0;
    size_t i = std::min(n - 1, size_t(x * float(n)));
    return integral_ > 0 ? float(func_[i] / integral_) : 1.0f;
}

namespace {
constexpr size_t kFan = 16;  // floats per cache line: one line per level of the row search
size_t roundUp(size_t n, size_t m) { return (n + m - 1) / m * m; }
/// How many of the `n` values from p are <= u (a loop the compiler vectorises).
inline size_t countNotAbove(const float *p, size_t n, float u) {
    size_t c = 0;
    for (size_t k = 0; k < n; ++k) c += p[k] <= u;
    return c;
}
}  // namespace

Distribution2D::Distribution2D(const std::vector<float> &weights, int width, int height) : w_(width), h_(height) {
    // Each row's cdf in float (pdfs are computed from the same values, so sampling and
    // pdf agree exactly), in one flat array, padded with 2 (above every u) to whole cache
    // lines. Two sparser copies (every 16th value, and every 256th) make the search in a
    // row three cache lines instead of a binary search's dozen: rows are picked at
    // random, so every line is a cache miss.
    const size_t w = size_t(width);
    n0_ = roundUp(w + 1, kFan);
    n1_ = roundUp(n0_ / kFan, kFan);
    n2_ = n1_ / kFan;
    level0_.assign(n0_ * size_t(height), 2.0f);
    level1_.assign(n1_ * size_t(height), 2.0f);
    level2_.assign(n2_ * size_t(height), 2.0f);
    std::vector<float> rowSums(static_cast<size_t>(height));
    std::vector<double> acc(w + 1);
    for (int y = 0; y < height; ++y) {
        const float *row = &weights[size_t(y) * w];
        acc[0] = 0;
        for (size_t x = 0; x < w; ++x) acc[x + 1] = acc[x] + double(std::max(0.0f, row[x]));
        rowSums[size_t(y)] = float(acc[w] / double(w));
        float *cdf = &level0_[size_t(y) * n0_];
        for (size_t x = 0; x <= w; ++x) cdf[x] = acc[w] > 0 ? float(acc[x] / acc[w]) : float(double(x) / double(w));
        cdf[w] = 1;
        for (size_t k = 0; k * kFan < n0_; ++k) level1_[size_t(y) * n1_ + k] = cdf[k * kFan];
        for (size_t k = 0; k * kFan < n1_; ++k) level2_[size_t(y) * n2_ + k] = level1_[size_t(y) * n1_ + k * kFan];
    }
    marginal_ = Distribution1D(rowSums);
}

size_t Distribution2D::searchRow(size_t row, float u) const {
    // The largest i with cdf[i] <= u (cdf[0] = 0 <= u): at each level, count the values
    // <= u in the one line the level above points to.
    const float *l2 = &level2_[row * n2_], *l1 = &level1_[row * n1_], *l0 = &level0_[row * n0_];
    size_t j2 = countNotAbove(l2, n2_, u) - 1;
    size_t j1 = j2 * kFan + countNotAbove(l1 + j2 * kFan, kFan, u) - 1;
    size_t i = j1 * kFan + countNotAbove(l0 + j1 * kFan, kFan, u) - 1;
    return std::min(i, size_t(w_) - 1);
}

Vec2f Distribution2D::sample(Vec2f u, float *pdfOut) const {
    float pdfV;
    size_t row;
    float v = marginal_.sampleContinuous(u.y, &pdfV, &row);
    const float *cdf = &level0_[row * n0_];
    size_t i = searchRow(row, u.x);
    float width = cdf[i + 1] - cdf[i];
    float t = width > 0 ? std::min((u.x - cdf[i]) / width, 0x1.fffffep-1f) : 0;
    if (pdfOut) *pdfOut = pdfV * width * float(w_);
    return {cellPoint(i, t, size_t(w_)), v};
}

float Distribution2D::pdf(Vec2f uv) const {
    if (!(uv.x >= 0 && uv.x < 1 && uv.y >= 0 && uv.y < 1)) return 0;
    size_t row = std::min(size_t(h_ - 1), size_t(uv.y * float(h_)));
    size_t i = std::min(size_t(w_ - 1), size_t(uv.x * float(w_)));
    const float *cdf = &level0_[row * n0_];
    return marginal_.pdfContinuous(uv.y) * (cdf[i + 1] - cdf[i]) * float(w_);
}

}  // namespace musa
