// Distributions sampled by inverting their CDFs: piecewise constant in 1D, bilinear in 2D.
#pragma once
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

/// A continuous distribution on [0,1]^2 whose density is the bilinear interpolation of
/// non-negative values at the vertices of a grid: `nx` columns evenly spaced from x = 0 to
/// x = 1, and rows at the heights `rowY` (increasing, from 0 to 1). Sampling inverts the
/// marginal in y (piecewise linear between the rows' integrals), then the conditional in x
/// at the drawn y (piecewise linear too: the two neighbouring rows blended), so the drawn
/// points follow the interpolated values exactly, not a step function of them. Each row's
/// cdf is stored in float in one flat array, with two sparser copies (every 16th value, and
/// every 256th), so the search in a pair of rows reads six cache lines. An interval lighter
/// than float resolution of its row's total is never drawn, though its pdf is not 0.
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

    /// Where a sample falls: between rows j, j + 1 and columns i, i + 1, at ty of the way
    /// from row j to row j + 1, and the uniform that picks x within the cell.
    struct Cell {
        size_t j = 0, i = 0;
        float ty = 0, ux = 0;
    };
    bool locate(Vec2f u, Cell &c) const;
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
    size_t searchRows(size_t row, float alpha, float u) const;
    void cellValues(size_t j, size_t i, float v[4]) const;

    size_t nx_ = 0;
    std::vector<float> values_, rowY_;
    std::vector<float> rowIntegral_;   // integral over x of each row's interpolation
    size_t n0_ = 0, n1_ = 0, n2_ = 0;  // per-row lengths of the three levels
    std::vector<float> level0_;        // per row: the nx cdf values from 0 to 1, padded with 2
    std::vector<float> level1_, level2_;  // every 16th value of the level below
    Distribution1D marginal_;             // over the intervals between rows
    double integral_ = 0;
    double invIntegral_ = 0;  // densities are values times this (a product, not a division)
};

}  // namespace musa
