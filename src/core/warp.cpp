#include "core/warp.h"
#include "core/trig.h"

namespace musa::warp {

namespace {
/// Shirley and Chiu's concentric map: the point, and its signed radius r (|r| is its
/// distance from the centre), which the cosine-weighted hemisphere needs before the angle.
Vec2f concentricDisk(Vec2f u, float &r) {
    // The angle is pi/4 (b/a) within the wedges around the x axis, pi/2 - pi/4 (a/b) within
    // those around y, so its sine and cosine come from those of an angle within pi/4 of 0.
    // The wedge is chosen by selects, not a branch: which one a sample falls in is a coin
    // toss that mispredicts half the time.
    float a = 2 * u.x - 1, b = 2 * u.y - 1;
    bool xMajor = std::abs(a) > std::abs(b);
    r = selectBranchless(xMajor, a, b);
    float q = selectBranchless(xMajor, b, a);
    if (r == 0) return {0, 0};  // a = b = 0
    float s, c;
    sinCosSmall((kPi / 4) * (q / r), s, c);
    return {r * selectBranchless(xMajor, c, s), r * selectBranchless(xMajor, s, c)};
}
}  // namespace

Vec2f squareToUniformDisk(Vec2f u) {
    float r;
    return concentricDisk(u, r);
}

Vec3f squareToUniformSphere(Vec2f u) {
    float z = 1 - 2 * u.x;
    float r = safeSqrt(1 - z * z);
    float sp, cp;
    sinCos2Pi(u.y, sp, cp);
    return {r * cp, r * sp, z};
}

Vec3f squareToUniformHemisphere(Vec2f u) {
    float z = u.x;
    float r = safeSqrt(1 - z * z);
    float sp, cp;
    sinCos2Pi(u.y, sp, cp);
    return {r * cp, r * sp, z};
}

Vec3f squareToCosineHemisphere(Vec2f u) {
    // z from the radius (z^2 = 1 - r^2), not from the point: the square root then runs
    // beside the angle's division and polynomials instead of after them.
    float r;
    Vec2f d = concentricDisk(u, r);
    return {d.x, d.y, safeSqrt(1 - r * r)};
}

Vec3f squareToUniformCone(Vec2f u, float cosMax) {
    float z = lerp(u.x, 1.0f, cosMax);
    float r = safeSqrt(1 - z * z);
    float sp, cp;
    sinCos2Pi(u.y, sp, cp);
    return {r * cp, r * sp, z};
}

float squareToUniformConePdf(const Vec3f &v, float cosMax) {
    if (v.z < cosMax) return 0;
    return 1 / (2 * kPi * (1 - cosMax));
}

Vec3f cubeToUniformBall(Vec2f u, float u3) {
    return squareToUniformSphere(u) * std::cbrt(u3);
}

Vec3f squareToCosinePowerHemisphere(Vec2f u, float n) {
    float z = std::pow(u.x, 1 / (n + 1));
    float r = safeSqrt(1 - z * z);
    float sp, cp;
    sinCos2Pi(u.y, sp, cp);
    return {r * cp, r * sp, z};
}

float squareToCosinePowerHemispherePdf(const Vec3f &v, float n) {
    if (v.z <= 0) return 0;
    return (n + 1) * kInv2Pi * std::pow(v.z, n);
}

Vec2f squareToUniformTriangle(Vec2f u) {
    // Heitz 2019: area-preserving map without the square root fold.
    float b0, b1;
    if (u.x < u.y) {
        b0 = u.x / 2;
        b1 = u.y - b0;
    } else {
        b1 = u.y / 2;
        b0 = u.x - b1;
    }
    return {b0, b1};
}

Vec2f squareToBilinear(Vec2f u, const float w[4]) {
    float y = invertLinear(w[0] + w[1], w[2] + w[3], u.y);
    float x = invertLinear((1 - y) * w[0] + y * w[2], (1 - y) * w[1] + y * w[3], u.x);
    return {x, y};
}

float squareToBilinearPdf(Vec2f p, const float w[4]) {
    if (!(p.x >= 0 && p.x <= 1 && p.y >= 0 && p.y <= 1)) return 0;
    float sum = w[0] + w[1] + w[2] + w[3];
    if (!(sum > 0)) return 0;
    float v = (1 - p.y) * ((1 - p.x) * w[0] + p.x * w[1]) + p.y * ((1 - p.x) * w[2] + p.x * w[3]);
    return 4 * v / sum;
}

}  // namespace musa::warp
