#include "core/spherical_rectangle.h"
#include <algorithm>
#include <cmath>

namespace musa {

namespace {
void unitCross(double ax, double ay, double az, double bx, double by, double bz, double out[3]) {
    out[0] = ay * bz - az * by, out[1] = az * bx - ax * bz, out[2] = ax * by - ay * bx;
    double l = std::sqrt(out[0] * out[0] + out[1] * out[1] + out[2] * out[2]);
    for (int i = 0; i < 3; ++i) out[i] /= l;
}
double interiorAngle(const double a[3], const double b[3]) {
    return std::acos(std::clamp(-(a[0] * b[0] + a[1] * b[1] + a[2] * b[2]), -1.0, 1.0));
}
}  // namespace

bool SphericalRectangle::init(const Vec3f &ref, const Vec3f &corner, const Vec3f &ex, const Vec3f &ey) {
    S_ = 0;
    double exl = length(ex), eyl = length(ey);
    if (!(exl > 0 && eyl > 0) || std::abs(dot(ex, ey)) > 1e-4 * exl * eyl) return false;  // not a rectangle
    Vec3f x = ex / float(exl), y = ey / float(eyl), z = cross(x, y);
    Vec3f d = corner - ref;
    x0_ = dot(d, x);
    y0_ = dot(d, y);
    z0_ = dot(d, z);
    if (z0_ > 0) z0_ = -z0_;  // look at it from the side with z toward the rectangle
    x1_ = x0_ + exl;
    y1_ = y0_ + eyl;
    if (std::abs(z0_) < 1e-3 * std::max(exl, eyl)) return false;  // (nearly) in its plane
    double n0[3], n1[3], n2[3], n3[3];
    unitCross(x0_, y0_, z0_, x1_, y0_, z0_, n0);  // v00 x v10
    unitCross(x1_, y0_, z0_, x1_, y1_, z0_, n1);  // v10 x v11
    unitCross(x1_, y1_, z0_, x0_, y1_, z0_, n2);  // v11 x v01
    unitCross(x0_, y1_, z0_, x0_, y0_, z0_, n3);  // v01 x v00
    double g0 = interiorAngle(n0, n1), g1 = interiorAngle(n1, n2), g2 = interiorAngle(n2, n3),
           g3 = interiorAngle(n3, n0);
    b0_ = n0[2];
    b1_ = n2[2];
    k_ = 2 * 3.14159265358979323846 - g2 - g3;  // (in double: kPi is a float)
    double S = g0 + g1 - k_;
    // Far away, S is a small difference of angles near 2 pi: keep it only while it is
    // accurate (relative error of ~1e-16 * 2 pi / S).
    if (!(S > 1e-9 && std::isfinite(S))) return false;
    S_ = S;
    return true;
}

Vec2f SphericalRectangle::sample(Vec2f u) const {
    double au = u.x * S_ + k_;
    double fu = (std::cos(au) * b0_ - b1_) / std::sin(au);
    double cu = std::clamp((fu > 0 ? 1.0 : -1.0) / std::sqrt(fu * fu + b0_ * b0_), -1.0, 1.0);
    double xu = std::clamp(-(cu * z0_) / std::max(1e-12, std::sqrt(1 - cu * cu)), x0_, x1_);
    double d = std::sqrt(xu * xu + z0_ * z0_);
    double h0 = y0_ / std::sqrt(d * d + y0_ * y0_), h1 = y1_ / std::sqrt(d * d + y1_ * y1_);
    double hv = h0 + u.y * (h1 - h0), hv2 = hv * hv;
    double yv = hv2 < 1 - 1e-12 ? std::clamp(hv * d / std::sqrt(1 - hv2), y0_, y1_) : y1_;
    return Vec2f(float((xu - x0_) / (x1_ - x0_)), float((yv - y0_) / (y1_ - y0_)));
}

}  // namespace musa
