#include "core/distribution.h"
#include <algorithm>
#include <cmath>
#include "core/warp.h"

namespace musa {

Distribution1D::Distribution1D(const std::vector<float> &w) : cdf_(w.size() + 1, 0.0) {
    size_t n = w.size();
    for (size_t i = 0; i < n; ++i) cdf_[i + 1] = cdf_[i] + double(std::max(0.0f, w[i])) / double(n);
    integral_ = cdf_[n];
    if (integral_ > 0) {
        for (size_t i = 1; i <= n; ++i) cdf_[i] /= integral_;
    } else {
        for (size_t i = 1; i <= n; ++i) cdf_[i] = double(i) / double(n);
    }
    cdf_[n] = 1;
    // A few entries are searched directly: the table would cost more than it saves.
    if (n <= kDirectSearch) return;
    // G a power of two (so u * G and k / G are exact), about n, at most 2^16 entries.
    size_t g = 1;
    while (g < n && g < (size_t(1) << 16)) g *= 2;
    guideScale_ = double(g);
    guide_.resize(g + 1);
    size_t i = 0;
    for (size_t k = 0; k < g; ++k) {  // the largest i < n with cdf[i] <= k / G
        while (i + 1 < n && cdf_[i + 1] <= double(k) / double(g)) ++i;
        guide_[k] = uint32_t(i);
    }
    guide_[g] = uint32_t(n - 1);
}

namespace {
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
    // cdf[i + 1] > u >= cdf[i]: a zero-probability entry (cdf[i + 1] == cdf[i]) is never
    // picked. With k / G <= u < (k + 1) / G, that i lies between guide[k] and guide[k + 1].
    size_t n = size();
    if (n == 0) {
        if (pmfOut) *pmfOut = 0;
        if (uRemapped) *uRemapped = 0;
        return 0;
    }
    if (n == 1) {  // (one light, say): no search
        if (pmfOut) *pmfOut = 1;
        if (uRemapped) *uRemapped = std::min(u, 0x1.fffffep-1f);
        return 0;
    }
    size_t lo = 0, hi = n - 1;
    if (!guide_.empty()) {
        size_t k = std::min(size_t(std::max(double(u), 0.0) * guideScale_), guide_.size() - 2);
        lo = guide_[k];
        hi = guide_[k + 1];
    }
    size_t i = lo + lastNotAbove(cdf_.data() + lo, hi - lo + 1, double(u));
    double width = cdf_[i + 1] - cdf_[i];
    if (pmfOut) *pmfOut = float(width);
    if (uRemapped) *uRemapped = width > 0 ? std::min(float((u - cdf_[i]) / width), 0x1.fffffep-1f) : 0;
    return i;
}

float Distribution1D::pmf(size_t i) const { return i < size() ? float(cdf_[i + 1] - cdf_[i]) : 0; }

namespace {
size_t roundUp(size_t n, size_t m) { return (n + m - 1) / m * m; }

/// lo + t (hi - lo) in float, kept in [lo, hi) (and below 1) so that it maps back to the
/// same interval.
inline float pointIn(float lo, float hi, float t) {
    float x = std::min(lo + t * (hi - lo), 0x1.fffffep-1f);
    if (x >= hi) x = std::nextafter(hi, 0.0f);
    return std::max(x, lo);
}
}  // namespace

PiecewiseLinear1D::PiecewiseLinear1D(std::vector<float> values) : values_(std::move(values)) {
    const size_t n = values_.size();
    for (float &v : values_) v = std::isfinite(v) ? std::max(0.0f, v) : 0;
    if (n < 2) {
        values_.assign(2, 0.0f);
        cdf_.assign(2, 0.0);
        return;
    }
    cdf_.assign(n, 0.0);
    for (size_t i = 0; i + 1 < n; ++i) cdf_[i + 1] = cdf_[i] + 0.5 * (double(values_[i]) + double(values_[i + 1]));
    double total = cdf_[n - 1];
    integral_ = total / double(n - 1);
    if (!(total > 0)) return;
    for (double &c : cdf_) c /= total;
    cdf_[n - 1] = 1;
    invIntegral_ = float(1 / integral_);
}

bool PiecewiseLinear1D::sample(float u, float &x, float &pdfOut) const {
    x = 0;
    pdfOut = 0;
    if (!(integral_ > 0)) return false;
    const size_t segments = values_.size() - 1;
    // The segment with cdf(i) <= u < cdf(i + 1): one of mass 0 is never drawn.
    size_t i = std::min(lastNotAbove(cdf_.data(), segments + 1, double(u)), segments - 1);
    double lo = cdf_[i], width = cdf_[i + 1] - lo;
    float t = warp::invertLinear(values_[i], values_[i + 1],
                           width > 0 ? std::min(float((double(u) - lo) / width), 0x1.fffffep-1f) : 0);
    float step = 1.0f / float(segments);
    x = pointIn(float(i) * step, i + 1 == segments ? 1.0f : float(i + 1) * step, t);
    pdfOut = pdf(x);  // at the point as rounded
    return pdfOut > 0;
}

float PiecewiseLinear1D::pdf(float x) const {
    if (!(x >= 0 && x <= 1) || !(integral_ > 0)) return 0;
    const size_t segments = values_.size() - 1;
    float s = x * float(segments);
    size_t i = std::min(size_t(s), segments - 1);
    float t = clamp(s - float(i), 0, 1);
    return ((1 - t) * values_[i] + t * values_[i + 1]) * invIntegral_;
}

BilinearDistribution2D::BilinearDistribution2D(std::vector<float> values, int nx, std::vector<float> rowY,
                                               bool keepValues)
    : nx_(size_t(nx)), values_(std::move(values)), rowY_(std::move(rowY)) {
    const size_t ny = rowY_.size(), n = nx_, bands = ny - 1;
    for (float &v : values_) v = std::isfinite(v) ? std::max(0.0f, v) : 0;
    n0_ = roundUp(n, kFan);
    n1_ = roundUp(n0_ / kFan, kFan);
    n2_ = n1_ / kFan;
    level0_.assign(n0_ * bands, 2.0f);
    level1_.assign(n1_ * bands, 2.0f);
    level2_.assign(n2_ * bands, 2.0f);
    std::vector<double> acc(n);
    std::vector<float> mass(bands);
    for (size_t y = 0; y < bands; ++y) {
        const float *r0 = &values_[y * n], *r1 = r0 + n;
        acc[0] = 0;  // the cells' integrals: the mean of their corners, in units of one cell's area
        for (size_t x = 0; x + 1 < n; ++x)
            acc[x + 1] = acc[x] + 0.25 * ((double(r0[x]) + double(r0[x + 1])) + (double(r1[x]) + double(r1[x + 1])));
        double total = acc[n - 1];
        float *cdf = &level0_[y * n0_];
        for (size_t x = 0; x < n; ++x) cdf[x] = total > 0 ? float(acc[x] / total) : float(double(x) / double(n - 1));
        cdf[n - 1] = 1;
        for (size_t k = 0; k * kFan < n0_; ++k) level1_[y * n1_ + k] = cdf[k * kFan];
        for (size_t k = 0; k * kFan < n1_; ++k) level2_[y * n2_ + k] = level1_[y * n1_ + k * kFan];
        double m = total / double(n - 1) * (double(rowY_[y + 1]) - double(rowY_[y]));
        mass[y] = float(m);
        integral_ += m;
    }
    marginal_ = Distribution1D(mass);
    invIntegral_ = integral_ > 0 ? 1 / integral_ : 0;
    if (!keepValues) std::vector<float>().swap(values_);
}

void BilinearDistribution2D::cellValues(size_t j, size_t i, float v[4]) const {
    const float *r0 = &values_[j * nx_ + i], *r1 = r0 + nx_;
    v[0] = r0[0];
    v[1] = r0[1];
    v[2] = r1[0];
    v[3] = r1[1];
}

float BilinearDistribution2D::densityAt(size_t j, size_t i, const float v[4], Vec2f p) const {
    float ty = clamp((p.y - rowY_[j]) / (rowY_[j + 1] - rowY_[j]), 0, 1);
    float tx = clamp(p.x * float(nx_ - 1) - float(i), 0, 1);
    float a = (1 - ty) * v[0] + ty * v[2], b = (1 - ty) * v[1] + ty * v[3];
    return float(double((1 - tx) * a + tx * b) * invIntegral_);
}

bool BilinearDistribution2D::place(const Cell &c, const float v[4], Vec2f &p, float &pdfOut) const {
    // The patch's marginal in y is linear between its two edges' sums; at the drawn y,
    // the conditional in x is linear between the blended vertex values.
    float ty = warp::invertLinear(v[0] + v[1], v[2] + v[3], c.uy);
    float a = (1 - ty) * v[0] + ty * v[2], b = (1 - ty) * v[1] + ty * v[3];
    float tx = warp::invertLinear(a, b, c.ux);
    float step = 1.0f / float(nx_ - 1);
    p = Vec2f(pointIn(float(c.i) * step, c.i + 2 == nx_ ? 1.0f : float(c.i + 1) * step, tx),
              pointIn(rowY_[c.j], rowY_[c.j + 1], ty));
    pdfOut = densityAt(c.j, c.i, v, p);  // at the point as rounded, exactly as pdf() computes it
    return pdfOut > 0;
}

bool BilinearDistribution2D::sample(Vec2f u, Vec2f &p, float &pdfOut) const {
    pdfOut = 0;
    Cell c;
    if (!locate(u, c)) return false;
    float v[4];
    cellValues(c.j, c.i, v);
    return place(c, v, p, pdfOut);
}

float BilinearDistribution2D::pdf(Vec2f p) const {
    if (!(p.x >= 0 && p.x < 1 && p.y >= 0 && p.y < 1) || !(integral_ > 0)) return 0;
    size_t j = lastNotAbove(rowY_.data(), rowY_.size() - 1, p.y);
    size_t i = std::min(size_t(p.x * float(nx_ - 1)), nx_ - 2);
    float v[4];
    cellValues(j, i, v);
    return densityAt(j, i, v, p);
}

}  // namespace musa
