#include "core/spherical_triangle.h"
#include <algorithm>
#include <cmath>

namespace musa {

namespace {
using V = SphericalTriangle::D3;
V operator-(V a, V b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
V operator+(V a, V b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
V operator*(double s, V a) { return {s * a.x, s * a.y, s * a.z}; }
double dot(V a, V b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
V cross(V a, V b) { return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x}; }
double norm(V a) { return std::sqrt(dot(a, a)); }
/// a / |a|; false where a is 0 (or not finite).
bool unit(V a, V &out) {
    double l = norm(a);
    if (!(l > 0 && std::isfinite(l))) return false;
    out = (1 / l) * a;
    return true;
}
}  // namespace

bool SphericalTriangle::init(const Vec3f &ref, const Vec3f &p0, const Vec3f &p1, const Vec3f &p2) {
    Vec3f centroid = (p0 + p1 + p2) * (1.0f / 3);
    float r2 = std::max({lengthSquared(p0 - centroid), lengthSquared(p1 - centroid), lengthSquared(p2 - centroid)});
    Vec3f v = centroid - ref;
    float d2 = lengthSquared(v);
    if (!(r2 > kMinRadiusRatio * kMinRadiusRatio * d2)) return false;
    // Nor one seen so nearly edge-on that its solid angle, as the area's projection at the
    // centroid (|N . v| / 2 over |v|^3, N the doubled area's normal), is below the least.
    float nv = dot(cross(p1 - p0, p2 - p0), v);
    if (!(double(nv) * nv > 4 * kMinSolidAngle * kMinSolidAngle * double(d2) * d2 * d2)) return false;
    V o{ref.x, ref.y, ref.z}, a{}, b{}, c{};
    if (!unit(V{p0.x, p0.y, p0.z} - o, a) || !unit(V{p1.x, p1.y, p1.z} - o, b) || !unit(V{p2.x, p2.y, p2.z} - o, c))
        return false;
    // The solid angle by Van Oosterom and Strackee's formula, accurate for small triangles
    // (where the sum of the angles less pi cancels).
    double triple = std::abs(dot(a, cross(b, c))), ab = dot(a, b), bc = dot(b, c), ca = dot(c, a);
    area_ = 2 * std::atan2(triple, 1 + ab + bc + ca);
    if (!(area_ >= kMinSolidAngle && area_ <= kMaxSolidAngle)) return false;
    // The angle at a between the arcs toward b and toward c is that between the normals
    // a x b and a x c of their planes, whose cross product is (a . (b x c)) a and whose dot
    // product is b . c - (a . b)(c . a): no normalisation needed.
    double y = bc - ab * ca, h = std::sqrt(triple * triple + y * y);
    if (!(h > 0) || !unit(c - ca * a, cPerp_)) return false;
    cosAlpha_ = y / h;
    sinAlpha_ = triple / h;
    cosC_ = ab;
    a_ = a;
    b_ = b;
    return sinAlpha_ > 0;
}

Vec3f SphericalTriangle::sample(Vec2f u) const {
    const V &a = a_, &b = b_, &cPerp = cPerp_;
    // The sub-triangle a b c' of area u.x times the whole, c' on the arc from a to c: the
    // cosine q of the arc from a to c' follows from the area, by Arvo's relation between a
    // spherical triangle's area, its angle at a and its side a b.
    // (s, t: the sine and cosine of u.x area - alpha, by the difference formulas.)
    double cosA = cosAlpha_, sinA = sinAlpha_, su = std::sin(u.x * area_), cu = std::cos(u.x * area_);
    double s = su * cosA - cu * sinA, t = cu * cosA + su * sinA;
    double uu = t - cosA, vv = s + sinA * cosC_;
    double q = ((vv * t - uu * s) * cosA - vv) / ((vv * s + uu * t) * sinA);
    q = std::isfinite(q) ? std::clamp(q, -1.0, 1.0) : 1.0;
    V cp = q * a + std::sqrt(std::max(0.0, 1 - q * q)) * cPerp;
    // The direction on the arc from b to c', with the cosine of its arc from b uniform
    // between 1 and that of b c': uniform in area over the sub-triangle's cross-sections.
    double z = 1 - double(u.y) * (1 - dot(cp, b));
    V w, perp;
    if (unit(cp - dot(cp, b) * b, perp))
        w = z * b + std::sqrt(std::max(0.0, 1 - z * z)) * perp;
    else
        w = b;
    return Vec3f(float(w.x), float(w.y), float(w.z));
}

Vec2f SphericalTriangle::invert(const Vec3f &wf) const {
    const V &a = a_, &b = b_, &cPerp = cPerp_;
    V w{wf.x, wf.y, wf.z};
    // c' is where the great circle through b and w meets the arc from a to c (the side
    // of it with a positive component along cPerp).
    V cp;
    if (!unit(cross(cross(b, w), cross(a, cPerp)), cp)) return {0, 0};  // (w is b)
    if (dot(cp, cPerp) < 0) cp = -1.0 * cp;
    double sub = 2 * std::atan2(std::abs(dot(a, cross(b, cp))), 1 + dot(a, b) + dot(b, cp) + dot(cp, a));
    // (1 - cos of an arc as half the squared chord, without the cancellation)
    V wb = w - b, cb = cp - b;
    double ux = area_ > 0 ? sub / area_ : 0, den = dot(cb, cb);
    double uy = den > 0 ? dot(wb, wb) / den : 0;
    return Vec2f(float(std::clamp(ux, 0.0, 1.0)), float(std::clamp(uy, 0.0, 1.0)));
}

}  // namespace musa
