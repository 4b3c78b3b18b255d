// Uniform sampling of the solid angle a rectangle subtends from a point (Urena, Fajardo
// and King 2013, "An area-preserving parametrization for spherical rectangles"). Used
// by quad lights and by environment-map portals.
#pragma once
#include "core/vector.h"

namespace musa {

class SphericalRectangle {
public:
    /// The rectangle corner + s ex + t ey (s, t in [0, 1]; ex, ey orthogonal) seen from
    /// ref. False if it is not a rectangle, or is seen so nearly edge-on or from so far
    /// that its solid angle loses precision; callers then fall back to area sampling.
    bool init(const Vec3f &ref, const Vec3f &corner, const Vec3f &ex, const Vec3f &ey);
    /// Solid angle (sr); valid after a successful init.
    double solidAngle() const { return S_; }
    /// The point of a uniformly distributed direction, as rectangle coordinates (s, t).
    Vec2f sample(Vec2f u) const;

private:
    double x0_, x1_, y0_, y1_, z0_;  // the rectangle in a frame at ref (z toward it, z0 < 0)
    double b0_, b1_, k_, S_ = 0;     // Urena et al.'s constants and the solid angle
};

}  // namespace musa
