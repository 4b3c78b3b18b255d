// Statistical helpers for tests: chi-square goodness of fit of sampled directions
// against a density (pbrt-v4 and Mitsuba style), and the chi-square distribution.
#pragma once
#include <algorithm>
#include <cmath>
#include <functional>
#include <optional>
#include <sstream>
#include <string>
#include <vector>
#include "core/rng.h"
#include "core/vector.h"
#include "render/parallel.h"

namespace musa::test {

/// Regularised lower incomplete gamma P(a, x).
inline double gammaP(double a, double x) {
    if (x <= 0) return 0;
    double lg = std::lgamma(a);
    if (x < a + 1) {  // series
        double sum = 1 / a, term = sum;
        for (int n = 1; n < 10000; ++n) {
            term *= x / (a + n);
            sum += term;
            if (std::abs(term) < std::abs(sum) * 1e-15) break;
        }
        return sum * std::exp(-x + a * std::log(x) - lg);
    }
    // continued fraction for Q (modified Lentz)
    double b = x + 1 - a, c = 1e300, d = 1 / b, h = d;
    for (int i = 1; i < 10000; ++i) {
        double an = -i * (i - a);
        b += 2;
        d = an * d + b;
        if (std::abs(d) < 1e-300) d = 1e-300;
        c = b + an / c;
        if (std::abs(c) < 1e-300) c = 1e-300;
        d = 1 / d;
        double del = d * c;
        h *= del;
        if (std::abs(del - 1) < 1e-15) break;
    }
    return 1 - std::exp(-x + a * std::log(x) - lg) * h;
}

/// P(X >= chi2) for X ~ chi-square with dof degrees of freedom.
inline double chi2PValue(double chi2, int dof) { return 1 - gammaP(dof / 2.0, chi2 / 2.0); }

struct Chi2Result {
    bool passed = false;
    double pValue = 0;
    double integral = 0;  ///< integral of the pdf over the sphere
    double accepted = 0;  ///< fraction of sample() calls that returned a direction
    std::string message;
};

/// Chi-square of observed against expected counts: cells expecting fewer than 5 are
/// pooled (in order of expectation); a cell with samples where nothing is expected fails.
/// Passes if p >= significance (Sidak-corrected for `testCount` tests).
inline Chi2Result chi2FromCounts(const std::vector<double> &observed, const std::vector<double> &expected, int samples,
                                 double significance, int testCount) {
    // Sort cells by expected count and pool the small ones.
    std::vector<size_t> order(expected.size());
    for (size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::sort(order.begin(), order.end(), [&](size_t a, size_t b) { return expected[a] < expected[b]; });
    double chi2 = 0, pooledE = 0, pooledO = 0;
    int dof = 0;
    std::ostringstream msg;
    for (size_t idx : order) {
        double e = expected[idx], o = observed[idx];
        if (e == 0 && o > samples * 1e-3) {
            msg << "cell " << idx << " has " << o << " samples where the pdf is zero; ";
            Chi2Result r;
            r.message = msg.str();
            return r;
        }
        // A few samples in cells whose sub-grid misses a sliver of the support are
        // pooled with the low-expectation cells, where they count against expected 0.
        if (e < 5) {
            pooledE += e;
            pooledO += o;
            if (pooledE >= 5) {
                chi2 += (pooledO - pooledE) * (pooledO - pooledE) / pooledE;
                ++dof;
                pooledE = pooledO = 0;
            }
            continue;
        }
        chi2 += (o - e) * (o - e) / e;
        ++dof;
    }
    if (pooledE > 0) {
        chi2 += (pooledO - pooledE) * (pooledO - pooledE) / pooledE;
        ++dof;
    }
    dof -= 1;
    Chi2Result r;
    if (dof < 1) {
        r.message = "too few populated cells";
        return r;
    }
    r.pValue = chi2PValue(chi2, dof);
    double alpha = 1 - std::pow(1 - significance, 1.0 / testCount);  // Sidak correction
    r.passed = r.pValue >= alpha;
    msg << "chi2 = " << chi2 << ", dof = " << dof << ", p = " << r.pValue << " (threshold " << alpha << ")";
    r.message = msg.str();
    return r;
}

/// Draws `samples` directions with `sample` (nullopt = absorbed), bins them on a
/// cos(theta) x phi grid over the whole sphere, and compares with the counts the pdf
/// predicts (integrated per cell on a fine sub-grid). Cells expecting fewer than 5 are
/// pooled (sub x sub points per cell integrate the pdf). Passes if p >= significance (already corrected for `testCount` tests).
inline Chi2Result chi2Directions(const std::function<std::optional<Vec3f>(PCG32 &)> &sample,
                                 const std::function<double(const Vec3f &)> &pdf, int samples = 1000000,
                                 int zRes = 20, int phiRes = 40, double significance = 0.01, int testCount = 1,
                                 uint64_t seed = 1, int sub = 24, int refine = 1) {
    std::vector<double> observed(size_t(zRes * phiRes), 0), expected(size_t(zRes * phiRes), 0);
    PCG32 rng(seed, 7);
    double acceptedCount = 0;
    for (int i = 0; i < samples; ++i) {
        auto d = sample(rng);
        if (!d) continue;
        ++acceptedCount;
        Vec3f w = normalize(*d);
        double z = std::clamp(double(w.z), -1.0, 1.0);
        double phi = std::atan2(double(w.y), double(w.x));
        if (phi < 0) phi += 2 * M_PI;
        int zi = std::min(zRes - 1, int((z + 1) / 2 * zRes));
        int pi = std::min(phiRes - 1, int(phi / (2 * M_PI) * phiRes));
        observed[size_t(zi * phiRes + pi)] += 1;
    }
    // Cells are integrated in parallel (the pdf is a pure function of the direction); each
    // writes only its own expectation, and the integral is summed in cell order after, so
    // the result does not depend on the thread count.
    parallelFor<int>(size_t(zRes), 0, [] { return std::make_shared<int>(0); }, [&](size_t row, int &) {
        const int zi = int(row);
        for (int pi = 0; pi < phiRes; ++pi) {
            // Sub-samples uniform in theta within the cell (d omega = sin theta d theta d phi),
            // which resolves lobes peaked at the poles far better than steps in z.
            double zLo = -1 + 2.0 * zi / zRes, zHi = -1 + 2.0 * (zi + 1) / zRes;
            double thLo = std::acos(std::min(1.0, zHi)), thHi = std::acos(std::max(-1.0, zLo));
            auto integrate = [&](int n) {
                double sum = 0, dth = (thHi - thLo) / n, dphi = 2 * M_PI / phiRes / n;
                for (int a = 0; a < n; ++a)
                    for (int b = 0; b < n; ++b) {
                        double th = thLo + (a + 0.5) * dth;
                        double phi = (double(pi) * n + b + 0.5) * dphi;
                        double st = std::sin(th);
                        sum += pdf(Vec3f(float(st * std::cos(phi)), float(st * std::sin(phi)), float(std::cos(th)))) *
                               st * dth * dphi;
                    }
                return sum;
            };
            double sum = integrate(sub);
            // With `refine`, a cell where halving the sub-grid changes the integral by more
            // than 0.2% (a pdf that jumps inside it: a table's edges, a sun) is integrated
            // again on a grid `refine` times finer.
            if (refine > 1 && std::abs(integrate(sub / 2) - sum) > 2e-3 * sum) sum = integrate(sub * refine);
            expected[size_t(zi * phiRes + pi)] = sum * samples;
        }
    });
    double integral = 0;
    for (double e : expected) integral += e / samples;
    Chi2Result r = chi2FromCounts(observed, expected, samples, significance, testCount);
    r.integral = integral;
    r.accepted = acceptedCount / samples;
    r.message += ", pdf integral = " + std::to_string(integral);
    return r;
}

/// Draws `samples` values with `sample` (nullopt = none) on [0, tMax) (tMax may be
/// infinite), bins them in `bins` cells of equal width in x = t / tMax (or, for infinite
/// tMax, x = 2 atan(t / scale) / pi), and compares with the counts `pdf` predicts
/// (integrated over each cell with `sub` midpoints). Same pooling and threshold as above.
inline Chi2Result chi2Line(const std::function<std::optional<double>(PCG32 &)> &sample,
                           const std::function<double(double)> &pdf, double tMax, double scale = 1,
                           int samples = 1000000, int bins = 100, double significance = 0.01, int testCount = 1,
                           uint64_t seed = 1, int sub = 64) {
    const bool finite = std::isfinite(tMax);
    auto toX = [&](double t) { return finite ? t / tMax : 2 / M_PI * std::atan(t / scale); };
    auto toT = [&](double x) { return finite ? x * tMax : scale * std::tan(x * M_PI / 2); };
    std::vector<double> observed(size_t(bins), 0), expected(size_t(bins), 0);
    PCG32 rng(seed, 11);
    double acceptedCount = 0;
    for (int i = 0; i < samples; ++i) {
        auto t = sample(rng);
        if (!t) continue;
        ++acceptedCount;
        double x = toX(*t);
        if (!(x >= 0 && x < 1)) {
            Chi2Result r;
            r.message = "sample " + std::to_string(*t) + " outside [0, tMax)";
            return r;
        }
        observed[size_t(std::min(bins - 1, int(x * bins)))] += 1;
    }
    double integral = 0;
    for (int b = 0; b < bins; ++b) {
        double sum = 0;
        for (int k = 0; k < sub; ++k) {  // midpoint rule in t within the cell
            double t0 = toT(double(b * sub + k) / (bins * sub)), t1 = toT(double(b * sub + k + 1) / (bins * sub));
            if (std::isfinite(t1)) sum += pdf(0.5 * (t0 + t1)) * (t1 - t0);
        }
        expected[size_t(b)] = sum * samples;
        integral += sum;
    }
    Chi2Result r = chi2FromCounts(observed, expected, samples, significance, testCount);
    r.integral = integral;
    r.accepted = acceptedCount / samples;
    r.message += ", pdf integral = " + std::to_string(integral);
    return r;
}

}  // namespace musa::test
