// Sampling an environment map through a rectangular portal (a window), after pbrt-v4's
// portal light: directions on one side of the portal are parametrised by the angles
// (alpha, beta) their projections make in the portal's two edge planes, u = alpha/pi + 1/2,
// v = beta/pi + 1/2. Seen from any point, the portal is then an axis-aligned rectangle
// in (u, v), so a summed-area table of the map's radiance in this parametrisation lets
// each shading point sample exactly the part of the sky it sees through the window,
// sun included when it shines in.
#pragma once
#include <functional>
#include <vector>
#include "core/vector.h"

namespace musa {

class PortalDistribution {
public:
    /// The portal corner + s ex + t ey (s, t in [0, 1], ex and ey orthogonal). The table
    /// covers directions into the half-space ex x ey points to (its negation if `flip`),
    /// seen from points on the other side. `luminance(worldDir)` is the map's; the table
    /// has n x n cells.
    PortalDistribution(const Vec3f &corner, const Vec3f &ex, const Vec3f &ey, bool flip,
                       const std::function<float(const Vec3f &)> &luminance, int n);

    /// What ref sees through the portal: its rectangle in (u, v), and the integral of
    /// the tabulated luminance over it (solid-angle measure). False if ref is on the
    /// wrong side or (nearly) in the portal's plane.
    struct Window {
        float u0, u1, v0, v1;
        double mass = 0;
    };
    bool window(const Vec3f &ref, Window &w) const;
    /// A direction through the window, with density proportional to the tabulated
    /// luminance (pdf() gives it).
    bool sample(const Window &w, Vec2f u, Vec3f &dir) const;
    /// Solid-angle density of sample() for `dir` (0 outside the window).
    float pdf(const Window &w, const Vec3f &dir) const;

private:
    double F(double u, double v) const;  ///< integral of the table over [0,u] x [0,v]
    double columnIntegral(int i, double v) const;  ///< integral over column i, [0, v]
    Vec3f toWorld(float u, float v) const;
    /// d omega / (du dv) at a direction in the portal's frame.
    static float jacobian(const Vec3f &local);

    Vec3f X_, Y_, Z_;    // the frame: edges along X and Y, Z into the light's half-space
    Vec3f origin_;       // the corner
    float x0_, x1_, y0_, y1_;  // the rectangle in frame coordinates (z = 0)
    int n_;
    std::vector<float> f_;      // n x n, column-major: luminance x jacobian per cell
    std::vector<double> sat_;   // (n+1) x (n+1), column-major: summed-area table
};

}  // namespace musa
