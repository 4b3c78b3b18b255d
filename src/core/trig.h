// atan2, acos, and sine and cosine, as short polynomials (the range reductions and minimax
// coefficients of Moshier's Cephes library, as Mitsuba 3's Dr.Jit uses): within a few
// float ulps of the correctly rounded result, and inlined. Direction-to-(u, v) mappings
// (the environment map, sphere coordinates) call them for every escaped ray and every hit,
// and direction sampling (the concentric disk, phi = 2 pi u) for every bounce; glibc's
// atan2f, acosf and sincosf cost several times more. atan2 and acos have no branches on
// the data.
#pragma once
#include <cmath>
#include <cstdint>
#include <cstring>
#include "core/vector.h"

namespace musa {

namespace detail {
/// c ? a : b by bit masks: the compiler keeps it free of branches, which on directions
/// drawn at random would be mispredicted half the time.
inline float select(bool c, float a, float b) {
    uint32_t m = 0u - uint32_t(c), ua, ub;
    std::memcpy(&ua, &a, sizeof a);
    std::memcpy(&ub, &b, sizeof b);
    uint32_t r = (ua & m) | (ub & ~m);
    float f;
    std::memcpy(&f, &r, sizeof f);
    return f;
}
/// atan(z) for |z| <= tan(pi / 8).
inline float atanSmall(float z) {
    float z2 = z * z;
    return (((8.05374449538e-2f * z2 - 1.38776856032e-1f) * z2 + 1.99777106478e-1f) * z2 - 3.33329491539e-1f) * z2 * z + z;
}
/// asin(z) for |z| <= 0.5.
inline float asinSmall(float z) {
    float z2 = z * z;
    return ((((4.2163199048e-2f * z2 + 2.4181311049e-2f) * z2 + 4.5470025998e-2f) * z2 + 7.4953002686e-2f) * z2 +
            1.6666752422e-1f) * z2 * z + z;
}
}  // namespace detail

/// atan2(y, x) in [-pi, pi], with std::atan2's signs of zero (atan2(+-0, -0) = +-pi).
inline float atan2Poly(float y, float x) {
    float ax = std::abs(x), ay = std::abs(y);
    // Reduce to |z| <= tan(pi / 8): atan(t) = pi/2 + atan(-1/t) above tan(3 pi / 8), and
    // pi/4 + atan((t - 1) / (t + 1)) between, with t = ay / ax (one division in each case).
    bool high = ay > 2.414213562373095f * ax, mid = ay > 0.4142135623730950f * ax;
    using detail::select;
    float num = select(high, -ax, select(mid, ay - ax, ay));
    float den = select(high, ay, select(mid, ay + ax, ax));
    float base = select(high, 0.5f * kPi, select(mid, 0.25f * kPi, 0.0f));
    float r = base + detail::atanSmall(select(den > 0, num, 0.0f) / select(den > 0, den, 1.0f));
    r = select(std::signbit(x), kPi - r, r);
    return std::copysign(r, y);
}

/// acos(x) in [0, pi], x clamped to [-1, 1].
inline float acosPoly(float x) {
    using detail::select;
    float a = std::min(std::abs(x), 1.0f);
    // acos(a) = 2 asin(sqrt((1 - a) / 2)) above a = 1/2, pi/2 - asin(a) below; and
    // acos(x) = pi - acos(|x|) for x < 0.
    bool outer = a > 0.5f;
    float s = detail::asinSmall(select(outer, std::sqrt(0.5f * (1 - a)), a));
    float r = select(outer, 2 * s, 0.5f * kPi - s);
    return select(std::signbit(x), kPi - r, r);
}

/// sin(x) and cos(x) for |x| <= pi / 4 (no range reduction: the concentric disk's angles).
inline void sinCosSmall(float x, float &s, float &c) {
    float x2 = x * x;
    s = ((-1.9515295891e-4f * x2 + 8.3321608736e-3f) * x2 - 1.6666654611e-1f) * x2 * x + x;
    c = ((2.443315711809948e-5f * x2 - 1.388731625493765e-3f) * x2 + 4.166664568298827e-2f) * x2 * x2 - 0.5f * x2 + 1;
}

/// sin(2 pi t) and cos(2 pi t) for t in turns (sampling's phi = 2 pi u, and the
/// environment map's angles): t less its nearest quarter turn is exact in float, so the
/// reduction adds no error, and the polynomials above do the rest. t must be finite.
inline void sinCos2Pi(float t, float &s, float &c) {
    float q = std::nearbyint(4 * t);
    float ss, cc;
    sinCosSmall(2 * kPi * (t - 0.25f * q), ss, cc);
    int k = int(int64_t(q) & 3);
    s = k == 0 ? ss : k == 1 ? cc : k == 2 ? -ss : -cc;
    c = k == 0 ? cc : k == 1 ? -ss : k == 2 ? -cc : ss;
}

}  // namespace musa
