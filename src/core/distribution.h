// Piecewise-constant distributions in 1D and 2D, sampled by inverting their CDFs.
#pragma once
#include <vector>
#include "core/vector.h"

namespace musa {

class Distribution1D {
public:
    Distribution1D() = default;
    /// Weights must be non-negative and finite; all zero gives a uniform distribution
    /// with integral() == 0.
    explicit Distribution1D(const std::vector<float> &weights);

    size_t size() const { return func_.size(); }
    /// Sum of weights / n: the integral of the step function over [0, 1].
    double integral() const { return integral_; }
    double sum() const { return integral_ * double(func_.size()); }
    /// Discrete index with probability w_i / sum; pmf and the remapped uniform in [0,1).
    size_t sampleDiscrete(float u, float *pmf = nullptr, float *uRemapped = nullptr) const;
    float pmf(size_t i) const;
    /// Continuous position in [0, 1) with density f(x) / integral.
    float sampleContinuous(float u, float *pdf = nullptr, size_t *index = nullptr) const;
    float pdfContinuous(float x) const;

private:
    std::vector<float> func_;
    std::vector<double> cdf_;  // size n+1
    double integral_ = 0;
};

/// 2D distribution on [0,1]^2 from a grid of weights (rows = v, columns = u):
/// a marginal over rows and one conditional per row. The conditionals' cdfs are stored
/// in float in one flat array (the environment map's grid has millions of cells); a cell
/// whose weight is below float resolution of its row's total has probability 0, and
/// pdf() says so too.
class Distribution2D {
public:
    Distribution2D() = default;
    Distribution2D(const std::vector<float> &weights, int width, int height);
    /// (u, v) with density pdf (w.r.t. du dv).
    Vec2f sample(Vec2f u, float *pdf) const;
    float pdf(Vec2f uv) const;
    double integral() const { return marginal_.integral(); }

private:
    size_t searchRow(size_t row, float u) const;

    int w_ = 0, h_ = 0;
    size_t n0_ = 0, n1_ = 0, n2_ = 0;  // per-row lengths of the three levels
    std::vector<float> level0_;        // per row: the w + 1 cdf values from 0 to 1, padded
    std::vector<float> level1_, level2_;  // every 16th value of the level below
    Distribution1D marginal_;
};

}  // namespace musa
