// Equiangular distance sampling (Kulla and Fajardo 2012, "Importance Sampling Techniques
// for Path Tracing in Participating Media"): a distance t along a ray o + t d (d unit),
// in [0, tMax), with density proportional to 1 / |o + t d - c|^2, the falloff of light
// from a point c. It puts the points of a medium segment where a small light near the
// ray lights them, which transmittance-proportional sampling leaves to chance: the glow
// of haze around a bulb.
#pragma once
#include "core/vector.h"

namespace musa {

class Equiangular {
public:
    /// The distribution along ray (o, d) toward point c, on [0, tMax) (tMax may be infinite).
    Equiangular(const Vec3f &o, const Vec3f &d, const Vec3f &c, float tMax);
    /// False if the segment is empty (nothing to sample).
    bool valid() const { return valid_; }
    /// A distance with density pdf(t); false if it fell outside [0, tMax) in floating point.
    bool sample(float u, float &t, float &pdf) const;
    /// Density at t (0 outside [0, tMax)).
    float pdf(float t) const;

private:
    float tMax_, delta_ = 0, D_ = 0, thetaA_ = 0, thetaB_ = 0;
    bool valid_ = false;
};

}  // namespace musa
