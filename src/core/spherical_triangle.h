// Uniform sampling of the solid angle a triangle subtends from a point (Arvo 1995,
// "Stratified sampling of spherical triangles"): the directions toward the triangle form a
// spherical triangle, whose area is its solid angle; a first uniform picks the sub-triangle
// of a given share of that area (by where its third vertex lies on one edge), a second the
// direction in it. The map from the two uniforms to directions is continuous, so
// stratified uniforms stay stratified. Used by triangle-mesh lights.
#pragma once
#include "core/vector.h"

namespace musa {

class SphericalTriangle {
public:
    /// A direction in double (the arcs' arithmetic needs it for small triangles).
    struct D3 {
        double x, y, z;
    };
    /// Triangles that look small from the point are left to area sampling: those whose
    /// bounding sphere (about their centroid) has a radius under kMinRadiusRatio of the
    /// distance to the centroid. Area sampling is nearly uniform in solid angle there (seen
    /// head-on from two radii away, its density varies by under 30% across the triangle),
    /// and costs a fraction as much. (Measured: at a ratio of 0.25 the Cornell box of the
    /// benchmark renders 25% slower for the same RMSE; at 0.5 as fast.) So are triangles
    /// whose solid angle is outside [kMinSolidAngle, kMaxSolidAngle]: slivers seen edge-on,
    /// and triangles that all but surround the point, where the arcs lose precision.
    static constexpr float kMinRadiusRatio = 0.5f;
    static constexpr double kMinSolidAngle = 1e-4, kMaxSolidAngle = 6.22;

    /// The triangle p0 p1 p2 seen from ref. False where it is left to area sampling (above),
    /// or a vertex is ref.
    bool init(const Vec3f &ref, const Vec3f &p0, const Vec3f &p1, const Vec3f &p2);
    /// Solid angle (sr); valid after a successful init.
    double solidAngle() const { return area_; }
    /// A unit direction from ref, uniformly distributed over the triangle's solid angle.
    /// The corners of the square map to the vertices: (0, 1) to p0, (0, 0) and (1, 0) to
    /// p1, (1, 1) to p2.
    Vec3f sample(Vec2f u) const;
    /// The u that sample() maps to the unit direction w (one inside the triangle).
    Vec2f invert(const Vec3f &w) const;

private:
    D3 a_{}, b_{};                       // unit directions toward the first two vertices
    D3 cPerp_{};                         // unit, orthogonal to a, in the plane of a and the third
    double area_ = 0;                    // the area (solid angle)
    double cosAlpha_ = 1, sinAlpha_ = 0;  // of the angle at a
    double cosC_ = 0;                    // cosine of the arc from a to b
};

}  // namespace musa
