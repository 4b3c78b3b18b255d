#include "core/spherical_rectangle.h"
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>

namespace musa {

namespace {
// (Not std::complex: without -ffast-math its product tests for NaN and then calls
// __muldc3 to recover infinities, which none of these finite values need.)
struct Complex {
    double re, im;
    Complex operator*(const Complex &o) const { return {re * o.re - im * o.im, re * o.im + im * o.re}; }
};
/// A power of two within a factor of 4 of 1 / m^2 (m > 0 and finite), from m's exponent:
/// an exact scale, without a division.
double inverseSquareScale(double m) {
    uint64_t bits;
    std::memcpy(&bits, &m, sizeof bits);
    uint64_t e = (bits >> 52) & 0x7ff;  // m in [2^(e - 1023), 2^(e - 1022))
    uint64_t sb = (2046 - e) << 52;     // 2^(1023 - e), within a factor 2 of 1 / m
    double s;
    std::memcpy(&s, &sb, sizeof s);
    return s * s;
}
}  // namespace

bool SphericalRectangle::rectangle(const Vec3f &corner, const Vec3f &ex, const Vec3f &ey, Rectangle &r) {
    double exl = length(ex), eyl = length(ey);
    if (!(exl > 0 && eyl > 0) || std::abs(dot(ex, ey)) > 1e-4 * exl * eyl) return false;  // not a rectangle
    r.corner = corner;
    r.x = ex / float(exl);
    r.y = ey / float(eyl);
    r.z = cross(r.x, r.y);
    r.lengthX = exl;
    r.lengthY = eyl;
    r.invLengthX = 1 / exl;
    r.invLengthY = 1 / eyl;
    return true;
}

double SphericalRectangle::subtended(double x0, double x1, double y0, double y1, double z0, double *e23Out) {
    // The unit normals of the planes through ref and each edge, v00 x v10, v10 x v11,
    // v11 x v01 and v01 x v00 (v_ij the corners), are (0, z0, -y0) / l0, (-z0, 0, x1) / l1,
    // (0, -z0, y1) / l2 and (z0, 0, -x0) / l3: the paper's form, without cross products.
    // The interior angle g at each corner, between two of those planes, as the complex
    // number cos g + i sin g times a positive factor (l_i l_(i+1), dropped): the cosine
    // -n_i . n_(i+1), and the sine |n_i x n_(i+1)|, which is |z0| times the corner's
    // distance from ref. The angles then add as their product's argument, so the solid
    // angle S = g0 + g1 + g2 + g3 - 2 pi takes one atan2, not four acos. (Scaled by
    // about 1 / m^2, m the largest coordinate, against overflow in the product of four.)
    double zz = z0 * z0;
    double inv = inverseSquareScale(std::max({std::abs(x0), std::abs(x1), std::abs(y0), std::abs(y1), -z0}));
    double az = -z0 * inv;
    auto corner = [&](double x, double y) { return std::sqrt(x * x + y * y + zz); };
    Complex e0{y0 * x1 * inv, az * corner(x1, y0)}, e1{-x1 * y1 * inv, az * corner(x1, y1)},
        e2{x0 * y1 * inv, az * corner(x0, y1)}, e3{-x0 * y0 * inv, az * corner(x0, y0)};
    Complex e23 = e2 * e3, all = e0 * e1 * e23;
    if (e23Out) {
        e23Out[0] = e23.re;
        e23Out[1] = e23.im;
    }
    // S is in (0, 2 pi); atan2 gives it less 2 pi where it is above pi. Near 0 (a far
    // rectangle) rounding can make the argument slightly negative: that is no S near 2 pi,
    // which needs ref close above the rectangle, excluded by init (2 pi - S > ~1e-3 there).
    double S = std::atan2(all.im, all.re);
    if (S < 0) S = S < -1e-6 ? S + 2 * 3.14159265358979323846 : 0;  // (in double: kPi is a float)
    return S;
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
    double zz = z0_ * z0_;
    double l0 = std::sqrt(zz + y0_ * y0_), l2 = std::sqrt(zz + y1_ * y1_);
    double e23[2];
    double S = subtended(x0_, x1_, y0_, y1_, z0_, e23);
    b0_ = -y0_ / l0;
    c0_ = zz / (l0 * l0);
    invLengthX_ = r.invLengthX;
    invLengthY_ = r.invLengthY;
    b1_ = y1_ / l2;
    // The paper's k = 2 pi - g2 - g3, kept as cos k + i sin k: the conjugate of e2 e3's
    // direction.
    double n23 = e23[0] * e23[0] + e23[1] * e23[1], rn = 1 / std::sqrt(n23);
    cosK_ = e23[0] * rn;
    sinK_ = -e23[1] * rn;
    // Far away, S is tiny: keep it only while it is accurate (its absolute error is
    // ~1e-15, as the angles' product rounds).
    if (!(S > 1e-9 && std::isfinite(S) && n23 > 0)) return false;
    S_ = S;
    return true;
}

Vec2f SphericalRectangle::sample(Vec2f u) const {
    // x: the azimuth that cuts off the fraction u.x of the solid angle, then the point on
    // the rectangle's x range in that direction. With cu = sign(fu) / sqrt(fu^2 + b0^2) the
    // paper's x = -cu z0 / sqrt(1 - cu^2) is -sign(fu) z0 / sqrt(fu^2 - (1 - b0^2)), and
    // 1 - b0^2 is z0^2 / (z0^2 + y0^2) from the geometry, without the cancellation.
    // The paper's angle au = u.x S + k, as cos au + i sin au = (cos k + i sin k)(cos x +
    // i sin x) with x = u.x S. (In double: float's sine and cosine here moved a few
    // samples in a million by up to 1e-4 of the rectangle's side, where the map from au
    // to x is steep.)
    double x = u.x * S_, cx = std::cos(x), sx = std::sin(x);
    double cosAu = cosK_ * cx - sinK_ * sx, sinAu = sinK_ * cx + cosK_ * sx;
    double fu = (cosAu * b0_ - b1_) / sinAu;
    double xu = std::clamp((fu > 0 ? -z0_ : z0_) / std::sqrt(std::max(1e-24, fu * fu - c0_)), x0_, x1_);
    // y: uniform in the sine of the elevation along that line.
    double d2 = xu * xu + z0_ * z0_;
    double h0 = y0_ / std::sqrt(d2 + y0_ * y0_), h1 = y1_ / std::sqrt(d2 + y1_ * y1_);
    double hv = h0 + u.y * (h1 - h0), hv2 = hv * hv;
    double yv = hv2 < 1 - 1e-12 ? std::clamp(hv * std::sqrt(d2 / (1 - hv2)), y0_, y1_) : y1_;
    return Vec2f(float((xu - x0_) * invLengthX_), float((yv - y0_) * invLengthY_));
}

Vec2f SphericalRectangle::invert(Vec2f st) const {
    // u.x: the share of the solid angle left of the point's x; u.y: where the sine of its
    // elevation lies between the ends of its vertical line.
    double x = x0_ + double(st.x) / invLengthX_, y = y0_ + double(st.y) / invLengthY_;
    double ux = S_ > 0 ? subtended(x0_, x, y0_, y1_, z0_) / S_ : 0;
    double d2 = x * x + z0_ * z0_;
    double h0 = y0_ / std::sqrt(d2 + y0_ * y0_), h1 = y1_ / std::sqrt(d2 + y1_ * y1_), h = y / std::sqrt(d2 + y * y);
    double uy = h1 > h0 ? (h - h0) / (h1 - h0) : 0;
    return Vec2f(float(std::clamp(ux, 0.0, 1.0)), float(std::clamp(uy, 0.0, 1.0)));
}

}  // namespace musa
