// Distributions sampled by inverting their CDFs: piecewise constant and piecewise linear in
// 1D, bilinear in 2D.
#pragma once
#include <algorithm>
#include <cstdint>
#include <vector>
#include "core/vector.h"

namespace musa {

class Distribution1D {
public:
    Distribution1D() = default;
    /// Weights must be non-negative and finite; all zero gives a uniform distribution
    /// with integral() == 0.
    explicit Distribution1D(const std::vector<float> &weights);

    size_t size() const { return cdf_.empty() ? 0 : cdf_.size() - 1; }
    /// Sum of weights / n: the integral of the step function over [0, 1].
    double integral() const { return integral_; }
    double sum() const { return integral_ * double(size()); }
    /// Discrete index with probability w_i / sum (the i with cdf(i) <= u < cdf(i + 1)); pmf
    /// and the remapped uniform in [0,1). A guide table (the cutpoint method of Chen and
    /// Asau) narrows the search to the entries between u's two neighbouring multiples of
    /// 1/G, so a draw reads one or two cache lines of the cdf instead of log2(n). Up to
    /// kDirectSearch entries are searched directly.
    size_t sampleDiscrete(float u, float *pmf = nullptr, float *uRemapped = nullptr) const;
    float pmf(size_t i) const;
    /// The sum of the first i weights over the total (cdf(0) = 0, cdf(size()) = 1).
    double cdf(size_t i) const { return cdf_[i]; }
    static constexpr size_t kDirectSearch = 32;

private:
    std::vector<double> cdf_;      // size n+1
    std::vector<uint32_t> guide_;  // G + 1 entries: guide_[k] is the draw for u = k / G
    double guideScale_ = 0;        // G, a power of two
    double integral_ = 0;
};

/// A continuous distribution on [0,1] whose density is the linear interpolation of
/// non-negative values at n >= 2 evenly spaced points (the first at 0, the last at 1).
/// Sampling picks a segment by its cdf, then the point in it from the segment's own linear
/// density, so the drawn points follow the interpolated values exactly. The mapping from
/// u to the point is monotonic, so stratified uniforms stay stratified.
class PiecewiseLinear1D {
public:
    PiecewiseLinear1D() = default;
    /// Values must be finite (negative ones are read as 0); all zero gives a distribution
    /// that never samples (integral() == 0).
    explicit PiecewiseLinear1D(std::vector<float> values);
    /// A point in [0, 1) and its density; false where the density is 0.
    bool sample(float u, float &x, float &pdf) const;
    float pdf(float x) const;
    /// Integral of the interpolated values over [0, 1].
    double integral() const { return integral_; }

private:
    std::vector<float> values_;
    std::vector<double> cdf_;  // values_.size() entries, 0 to 1: the mass below each point
    double integral_ = 0;
    float invIntegral_ = 0;
};

/// A continuous distribution on [0,1]^2 whose density is the bilinear interpolation of
/// non-negative values at the vertices of a grid: `nx` columns evenly spaced from x = 0 to
/// x = 1, and rows at the heights `rowY` (increasing, from 0 to 1). Sampling picks a cell
/// in proportion to its integral (the band between two rows by a marginal, then the cell
/// in the band by the band's cdf over its cells, with the uniforms remapped), then the point
/// in the cell from the bilinear patch's own density (its marginal in y, linear between the
/// cell's two edges, and the conditional in x at that y, linear too). So the drawn points
/// follow the interpolated values exactly, not a step function of them. Each band's cdf is
/// stored in float in one flat array, with two sparser copies (every 16th value, and every
/// 256th), so the search in a band reads three cache lines. A cell lighter than float
/// resolution of its band's total is never drawn, though its pdf is not 0.
///
/// Sampling is two steps, so that an owner holding the vertex values in another form (the
/// environment map's texels) can supply them and the distribution need not keep a copy:
/// locate() finds the cell, place() the point in it from the cell's four vertex values.
class BilinearDistribution2D {
public:
    BilinearDistribution2D() = default;
    /// `values` holds rowY.size() rows of nx values (nx >= 2, at least two rows). Without
    /// keepValues, only locate() and place() may be used (sample() and pdf() need them).
    BilinearDistribution2D(std::vector<float> values, int nx, std::vector<float> rowY, bool keepValues = true);
    /// A point in [0,1)^2 and its density (w.r.t. dx dy); false where the density is 0.
    bool sample(Vec2f u, Vec2f &p, float &pdf) const;
    float pdf(Vec2f p) const;

    /// Where a sample falls: the cell between rows j, j + 1 and columns i, i + 1, and the
    /// two uniforms, remapped to [0, 1), that place the point within it.
    struct Cell {
        size_t j = 0, i = 0;
        float uy = 0, ux = 0;
    };
    bool locate(Vec2f u, Cell &c) const {
        return locate(u, c, [](size_t, size_t) {});
    }
    /// locate(), calling onBlock(band, column) as soon as the search knows that the cell
    /// is one of the kFan cells from `column` on in the band, before it reads their cdf
    /// (the last of its three reads): an owner that will read the cell's vertex values can
    /// prefetch those cells' meanwhile, so that the two memory reads overlap.
    template <typename OnBlock>
    bool locate(Vec2f u, Cell &c, OnBlock &&onBlock) const;
    static constexpr size_t kFan = 16;  // floats per cache line: one line per level of the search
    /// The point and its density, given the cell's vertex values at (j, i), (j, i + 1),
    /// (j + 1, i), (j + 1, i + 1): the values the distribution was built from.
    bool place(const Cell &c, const float v[4], Vec2f &p, float &pdf) const;
    /// The density at p, in the cell between rows j, j + 1 and columns i, i + 1, whose
    /// vertex values v are as in place().
    float densityAt(size_t j, size_t i, const float v[4], Vec2f p) const;
    /// Integral of the interpolated values over the unit square.
    double integral() const { return integral_; }
    /// The rows' heights, as given.
    const std::vector<float> &rowY() const { return rowY_; }

private:
    /// How many of the `n` values a[k] are <= u (a loop the compiler vectorises).
    static size_t countNotAbove(const float *a, size_t n, float u) {
        size_t c = 0;
        for (size_t k = 0; k < n; ++k) c += a[k] <= u;
        return c;
    }
    void cellValues(size_t j, size_t i, float v[4]) const;

    size_t nx_ = 0;
    std::vector<float> values_, rowY_;
    size_t n0_ = 0, n1_ = 0, n2_ = 0;  // per-band lengths of the three levels
    std::vector<float> level0_;  // per band (between two rows): the nx cdf values over its cells, 0 to 1, padded with 2
    std::vector<float> level1_, level2_;  // every 16th value of the level below
    Distribution1D marginal_;             // over the bands
    double integral_ = 0;
    double invIntegral_ = 0;  // densities are values times this (a product, not a division)
};

template <typename OnBlock>
bool BilinearDistribution2D::locate(Vec2f u, Cell &c, OnBlock &&onBlock) const {
    if (!(integral_ > 0)) return false;
    // The band, then the cell in it, each with its uniform remapped to place the point in
    // the cell. (A cell of mass 0 has a cdf step of width 0, which no u falls in.) In the
    // band, the largest i with cdf(i) <= u.x (cdf(0) = 0): at each level, count the
    // values <= u.x in the one line the level above points to.
    c.j = marginal_.sampleDiscrete(u.y, nullptr, &c.uy);
    const float *a2 = &level2_[c.j * n2_], *a1 = &level1_[c.j * n1_], *a0 = &level0_[c.j * n0_];
    size_t j2 = countNotAbove(a2, n2_, u.x) - 1;
    size_t j1 = j2 * kFan + countNotAbove(a1 + j2 * kFan, kFan, u.x) - 1;
    onBlock(c.j, j1 * kFan);
    c.i = std::min(j1 * kFan + countNotAbove(a0 + j1 * kFan, kFan, u.x) - 1, nx_ - 2);
    float lo = a0[c.i], hi = a0[c.i + 1];
    c.ux = hi > lo ? std::min((u.x - lo) / (hi - lo), 0x1.fffffep-1f) : 0;
    return true;
}

}  // namespace musa
