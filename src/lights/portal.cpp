#include "lights/portal.h"
#include <algorithm>
#include <cmath>
#include "core/parallel_table.h"

namespace musa {

PortalDistribution::PortalDistribution(const Vec3f &corner, const Vec3f &ex, const Vec3f &ey, bool flip,
                                       const std::function<float(const Vec3f &)> &luminance, int n)
    : origin_(corner), n_(n) {
    X_ = normalize(ex);
    Y_ = normalize(ey);
    Z_ = cross(X_, Y_);
    x0_ = 0, x1_ = length(ex), y0_ = 0, y1_ = length(ey);
    if (flip) {  // the other side: Y and Z negated keep the frame right-handed
        Y_ = -Y_, Z_ = -Z_;
        y0_ = -y1_, y1_ = 0;
    }
    // Each cell holds the average of luminance x jacobian over it (2x2 points), so that a
    // sun smaller than a cell is neither missed nor overweighted.
    const int sub = 2;
    f_.assign(size_t(n) * n, 0);
    parallelTable(n, [&](int i) {
        for (int j = 0; j < n; ++j) {
            double sum = 0;
            for (int a = 0; a < sub; ++a)
                for (int b = 0; b < sub; ++b) {
                    float u = (i + (a + 0.5f) / sub) / n, v = (j + (b + 0.5f) / sub) / n;
                    Vec3f w = toWorld(u, v);
                    Vec3f local(dot(w, X_), dot(w, Y_), dot(w, Z_));
                    float l = luminance(w) * jacobian(local);
                    if (std::isfinite(l) && l > 0) sum += l;
                }
            f_[size_t(i) * n + j] = float(sum / (sub * sub));
        }
    });
    // sat(i, j) = integral over [0, i/n] x [0, j/n], in (u, v) measure.
    sat_.assign(size_t(n + 1) * (n + 1), 0);
    double cell = 1.0 / (double(n) * n);
    for (int i = 0; i < n; ++i) {
        double column = 0;
        for (int j = 0; j < n; ++j) {
            column += f_[size_t(i) * n + j] * cell;
            sat_[size_t(i + 1) * (n + 1) + j + 1] = sat_[size_t(i) * (n + 1) + j + 1] + column;
        }
    }
}

float PortalDistribution::jacobian(const Vec3f &w) {
    // omega = normalize(tan alpha, tan beta, 1) with alpha = pi (u - 1/2), beta = pi (v - 1/2).
    return kPi * kPi * (1 - w.x * w.x) * (1 - w.y * w.y) / w.z;
}

Vec3f PortalDistribution::toWorld(float u, float v) const {
    Vec3f local(std::tan(kPi * (u - 0.5f)), std::tan(kPi * (v - 0.5f)), 1);
    local = normalize(local);
    return X_ * local.x + Y_ * local.y + Z_ * local.z;
}

double PortalDistribution::F(double u, double v) const {
    double x = std::clamp(u, 0.0, 1.0) * n_, y = std::clamp(v, 0.0, 1.0) * n_;
    int i = std::min(int(x), n_ - 1), j = std::min(int(y), n_ - 1);
    double tx = x - i, ty = y - j;
    size_t s = size_t(n_) + 1;
    const double *c0 = &sat_[size_t(i) * s + j], *c1 = c0 + s;
    return (1 - tx) * ((1 - ty) * c0[0] + ty * c0[1]) + tx * ((1 - ty) * c1[0] + ty * c1[1]);
}

double PortalDistribution::columnIntegral(int i, double v) const {
    double y = std::clamp(v, 0.0, 1.0) * n_;
    int j = std::min(int(y), n_ - 1);
    double ty = y - j;
    size_t s = size_t(n_) + 1;
    const double *c0 = &sat_[size_t(i) * s + j], *c1 = c0 + s;
    return (1 - ty) * (c1[0] - c0[0]) + ty * (c1[1] - c0[1]);
}

bool PortalDistribution::window(const Vec3f &ref, Window &w) const {
    Vec3f d = ref - origin_;
    float px = dot(d, X_), py = dot(d, Y_), depth = -dot(d, Z_);
    if (!(depth > 1e-4f * std::max(x1_ - x0_, y1_ - y0_))) return false;  // wrong side, or in the plane
    w.u0 = std::atan((x0_ - px) / depth) * kInvPi + 0.5f;
    w.u1 = std::atan((x1_ - px) / depth) * kInvPi + 0.5f;
    w.v0 = std::atan((y0_ - py) / depth) * kInvPi + 0.5f;
    w.v1 = std::atan((y1_ - py) / depth) * kInvPi + 0.5f;
    if (!(w.u1 > w.u0 && w.v1 > w.v0)) return false;
    w.mass = F(w.u1, w.v1) - F(w.u0, w.v1) - F(w.u1, w.v0) + F(w.u0, w.v0);
    return w.mass > 0;
}

bool PortalDistribution::sample(const Window &w, Vec2f xi, Vec3f &dir) const {
    // u: invert M(u) = integral over [u0, u] x [v0, v1], linear within each column. At a
    // column boundary k / n, M needs two values of one SAT column.
    size_t s = size_t(n_) + 1;
    double y0 = double(w.v0) * n_, y1 = double(w.v1) * n_;
    int j0 = std::min(int(y0), n_ - 1), j1 = std::min(int(y1), n_ - 1);
    double t0 = y0 - j0, t1 = y1 - j1, start = F(w.u0, w.v1) - F(w.u0, w.v0);
    auto atBoundary = [&](int k) {
        const double *c = &sat_[size_t(k) * s];
        return (1 - t1) * c[j1] + t1 * c[j1 + 1] - (1 - t0) * c[j0] - t0 * c[j0 + 1] - start;
    };
    auto M = [&](double u) { return F(u, w.v1) - F(u, w.v0) - start; };
    double target = xi.x * w.mass;
    int lo = int(std::floor(double(w.u0) * n_)) + 1, hi = int(std::ceil(double(w.u1) * n_)) - 1;
    // The first column boundary k/n inside the window with M(k/n) > target, else none.
    int first = hi + 1;
    while (lo <= hi) {
        int mid = (lo + hi) / 2;
        if (atBoundary(mid) > target) first = mid, hi = mid - 1;
        else lo = mid + 1;
    }
    double ua = std::max(double(w.u0), double(first - 1) / n_), ub = std::min(double(w.u1), double(first) / n_);
    double Ma = M(ua), Mb = M(ub);
    if (!(Mb > Ma)) return false;
    double u = std::clamp(ua + (target - Ma) / (Mb - Ma) * (ub - ua), ua, ub);
    int col = std::clamp(first - 1, 0, n_ - 1);  // the column [ua, ub] lies in
    // v: invert the column's integral from v0.
    double base = columnIntegral(col, w.v0), total = columnIntegral(col, w.v1) - base;
    if (!(total > 0)) return false;
    double t = xi.y * total;
    lo = int(std::floor(double(w.v0) * n_)) + 1, hi = int(std::ceil(double(w.v1) * n_)) - 1;
    first = hi + 1;
    while (lo <= hi) {
        int mid = (lo + hi) / 2;
        if (columnIntegral(col, double(mid) / n_) - base > t) first = mid, hi = mid - 1;
        else lo = mid + 1;
    }
    double va = std::max(double(w.v0), double(first - 1) / n_), vb = std::min(double(w.v1), double(first) / n_);
    double Ga = columnIntegral(col, va) - base, Gb = columnIntegral(col, vb) - base;
    if (!(Gb > Ga)) return false;
    double v = std::clamp(va + (t - Ga) / (Gb - Ga) * (vb - va), va, vb);
    dir = toWorld(float(u), float(v));
    return true;
}

float PortalDistribution::pdf(const Window &w, const Vec3f &dir) const {
    Vec3f local(dot(dir, X_), dot(dir, Y_), dot(dir, Z_));
    if (!(local.z > 0)) return 0;
    float u = std::atan2(local.x, local.z) * kInvPi + 0.5f, v = std::atan2(local.y, local.z) * kInvPi + 0.5f;
    if (!(u >= w.u0 && u <= w.u1 && v >= w.v0 && v <= w.v1)) return 0;
    int i = std::clamp(int(u * n_), 0, n_ - 1), j = std::clamp(int(v * n_), 0, n_ - 1);
    return float(f_[size_t(i) * n_ + j] / (w.mass * jacobian(local)));
}

}  // namespace musa
