// Uniform sampling of the solid angle a rectangle subtends from a point (Urena, Fajardo
// and King 2013, "An area-preserving parametrization for spherical rectangles"). Used
// by quad lights.
#pragma once
#include "core/vector.h"

namespace musa {

class SphericalRectangle {
public:
    /// A rectangle corner + s ex + t ey (s, t in [0, 1]), with the unit frame of its
    /// edges: what does not depend on the point it is seen from, for shapes to keep.
    struct Rectangle {
        Vec3f corner, x, y, z;  // z = x cross y
        double lengthX = 0, lengthY = 0, invLengthX = 0, invLengthY = 0;
    };
    /// False if ex and ey are not orthogonal (or one is zero).
    static bool rectangle(const Vec3f &corner, const Vec3f &ex, const Vec3f &ey, Rectangle &r);
    /// The rectangle seen from ref. False if it is seen so nearly edge-on or from so far
    /// that its solid angle loses precision; callers then fall back to area sampling.
    bool init(const Vec3f &ref, const Rectangle &r);
    /// Solid angle (sr); valid after a successful init.
    double solidAngle() const { return S_; }
    /// The point of a uniformly distributed direction, as rectangle coordinates (s, t).
    /// The corners of the square map to the same corners of the rectangle.
    Vec2f sample(Vec2f u) const;
    /// The u that sample() maps to the rectangle coordinates st.
    Vec2f invert(Vec2f st) const;

private:
    /// The solid angle of [x0, x1] x [y0, y1] at height z0 < 0, and (through e23, if not
    /// null) the paper's angles at the corners (x0, y1) and (x0, y0) together, as a complex
    /// number {re, im} of that argument.
    static double subtended(double x0, double x1, double y0, double y1, double z0, double *e23 = nullptr);
    double x0_, x1_, y0_, y1_, z0_;  // the rectangle in a frame at ref (z toward it, z0 < 0)
    double b0_, b1_, S_ = 0;         // Urena et al.'s constants and the solid angle
    double cosK_, sinK_;             // and their k, as its cosine and sine
    double c0_;                      // 1 - b0^2
    double invLengthX_, invLengthY_;
};

}  // namespace musa
