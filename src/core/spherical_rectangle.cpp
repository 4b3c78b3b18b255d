#include "core/spherical_rectangle.h"
#include <algorithm>
#include <cmath>

namespace musa {

bool SphericalRectangle::rectangle(const Vec3f &corner, const Vec3f &ex, const Vec3f &ey, Rectangle &r) {
    double exl = length(ex), eyl = length(ey);
    if (!(exl > 0 && eyl > 0) || std::abs(dot(ex, ey)) > 1e-4 * exl * eyl) return false;  // not a rectangle
    r.corner = corner;
    r.x = ex / float(exl);
    r.y = ey / float(eyl);
    r.z = cross(r.x, r.y);
    r.lengthX = exl;
    r.lengthY = eyl;
    return true;
}

bool SphericalRectangle::init(const Vec3f &ref, const Rectangle &r) {
    S_ = 0;
    Vec3f d = r.corner - ref;
    x0_ = dot(d, r.x);
    y0_ = dot(d, r.y);
    z0_ = dot(d, r.z);
    if (z0_ > 0) z0_ = -z0_;  // look at it from the side with z toward the rectangle
    x1_ = x0_ + r.lengthX;
    y1_ = y0_ + r.lengthY;
    if (std::abs(z0_) < 1e-3 * std::max(r.lengthX, r.lengthY)) return false;  // (nearly) in its plane
    // The unit normals of the planes through ref and each edge, v00 x v10, v10 x v11,
    // v11 x v01 and v01 x v00 (v_ij the corners), are (0, z0, -y0) / l0, (-z0, 0, x1) / l1,
    // (0, -z0, y1) / l2 and (z0, 0, -x0) / l3: the paper's form, without cross products.
    double zz = z0_ * z0_;
    double l0 = std::sqrt(zz + y0_ * y0_), l1 = std::sqrt(zz + x1_ * x1_), l2 = std::sqrt(zz + y1_ * y1_),
           l3 = std::sqrt(zz + x0_ * x0_);
    // The interior angles, acos(-n_i . n_(i+1)).
    auto angle = [](double c) { return std::acos(std::clamp(c, -1.0, 1.0)); };
    double g0 = angle(y0_ * x1_ / (l0 * l1)), g1 = angle(-x1_ * y1_ / (l1 * l2)), g2 = angle(x0_ * y1_ / (l2 * l3)),
           g3 = angle(-x0_ * y0_ / (l3 * l0));
    b0_ = -y0_ / l0;
    c0_ = zz / (l0 * l0);
    invLengthX_ = 1 / r.lengthX;
    invLengthY_ = 1 / r.lengthY;
    b1_ = y1_ / l2;
    k_ = 2 * 3.14159265358979323846 - g2 - g3;  // (in double: kPi is a float)
    double S = g0 + g1 - k_;
    // Far away, S is a small difference of angles near 2 pi: keep it only while it is
    // accurate (relative error of ~1e-16 * 2 pi / S).
    if (!(S > 1e-9 && std::isfinite(S))) return false;
    S_ = S;
    return true;
}

Vec2f SphericalRectangle::sample(Vec2f u) const {
    // x: the azimuth that cuts off the fraction u.x of the solid angle, then the point on
    // the rectangle's x range in that direction. With cu = sign(fu) / sqrt(fu^2 + b0^2) the
    // paper's x = -cu z0 / sqrt(1 - cu^2) is -sign(fu) z0 / sqrt(fu^2 - (1 - b0^2)), and
    // 1 - b0^2 is z0^2 / (z0^2 + y0^2) from the geometry, without the cancellation.
    double au = u.x * S_ + k_;
    double fu = (std::cos(au) * b0_ - b1_) / std::sin(au);
    double xu = std::clamp((fu > 0 ? -z0_ : z0_) / std::sqrt(std::max(1e-24, fu * fu - c0_)), x0_, x1_);
    // y: uniform in the sine of the elevation along that line.
    double d2 = xu * xu + z0_ * z0_;
    double h0 = y0_ / std::sqrt(d2 + y0_ * y0_), h1 = y1_ / std::sqrt(d2 + y1_ * y1_);
    double hv = h0 + u.y * (h1 - h0), hv2 = hv * hv;
    double yv = hv2 < 1 - 1e-12 ? std::clamp(hv * std::sqrt(d2 / (1 - hv2)), y0_, y1_) : y1_;
    return Vec2f(float((xu - x0_) * invLengthX_), float((yv - y0_) * invLengthY_));
}

}  // namespace musa
