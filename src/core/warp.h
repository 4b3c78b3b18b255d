// Warps from the unit square to common domains, each with the density it produces
// (with respect to area for 2D domains, solid angle for directions, volume for the ball).
#pragma once
#include <algorithm>
#include "core/vector.h"

namespace musa::warp {

/// Concentric (Shirley-Chiu) map onto the unit disk; pdf 1/pi.
Vec2f squareToUniformDisk(Vec2f u);
inline float squareToUniformDiskPdf(Vec2f p) { return (p.x * p.x + p.y * p.y) <= 1 ? kInvPi : 0; }

/// Uniform direction on the unit sphere; pdf 1/(4 pi).
Vec3f squareToUniformSphere(Vec2f u);
inline float squareToUniformSpherePdf(const Vec3f &) { return kInv4Pi; }

/// Uniform direction on the +z hemisphere; pdf 1/(2 pi).
Vec3f squareToUniformHemisphere(Vec2f u);
inline float squareToUniformHemispherePdf(const Vec3f &v) { return v.z > 0 ? kInv2Pi : 0; }

/// Cosine-weighted direction on the +z hemisphere; pdf cos(theta)/pi.
Vec3f squareToCosineHemisphere(Vec2f u);
inline float squareToCosineHemispherePdf(const Vec3f &v) { return v.z > 0 ? v.z * kInvPi : 0; }

/// Uniform direction in the cone around +z with cos(half-angle) = cosMax.
Vec3f squareToUniformCone(Vec2f u, float cosMax);
float squareToUniformConePdf(const Vec3f &v, float cosMax);

/// Uniform point in the unit ball from three uniform numbers; pdf 3/(4 pi).
Vec3f cubeToUniformBall(Vec2f u, float u3);

/// Direction around +z with density (n+1)/(2 pi) cos^n(theta) (the Phong lobe).
Vec3f squareToCosinePowerHemisphere(Vec2f u, float exponent);
float squareToCosinePowerHemispherePdf(const Vec3f &v, float exponent);

/// Uniform barycentric coordinates (b1, b2) on a triangle; pdf 2 over the (b1,b2) domain.
Vec2f squareToUniformTriangle(Vec2f u);

/// t in [0, 1] where the integral of the linear density from a (at 0) to b (at 1)
/// reaches the fraction u of its total: the root of (b - a) t^2 / 2 + a t = u (a + b) / 2,
/// in the form without cancellation (a = b gives t = u).
inline float invertLinear(float a, float b, float u) {
    float d = a + safeSqrt(a * a + u * (b * b - a * a));
    return d > 0 ? std::min(u * (a + b) / d, 1.0f) : 0;
}

/// A point of the unit square whose density is the bilinear interpolation of the weights
/// w at its corners (0, 0), (1, 0), (0, 1), (1, 1), normalised (pbrt-v4's SampleBilinear):
/// y from the linear marginal, then x from the linear conditional at y. Weights must be
/// non-negative, not all 0. The map is continuous and monotonic in each uniform.
Vec2f squareToBilinear(Vec2f u, const float w[4]);
float squareToBilinearPdf(Vec2f p, const float w[4]);

}  // namespace musa::warp
