// Pixel reconstruction filters, applied by importance sampling (pbrt-v4's way): each camera
// sample's film position is drawn about its pixel's centre from the filter's own
// distribution and counts for that pixel alone. A pixel's expected value is then the
// filter-weighted average of the image around its centre, its samples stay its own (so the
// per-pixel variance, the denoiser's input and a resumed render are unchanged), and
// neighbouring pixels' noise stays independent. Mitsuba 3 instead splats each sample into
// every pixel the filter reaches, which correlates neighbours.
//
// A filter without negative lobes (box, tent, gaussian) is its own sample density, and each
// sample has weight 1. One with negative lobes (Mitchell, Lanczos) is drawn from its
// absolute value, and a sample where the filter is negative has weight -1: the film divides
// each pixel's signed sum by its signed count, as pbrt-v4's film divides by its weight sum,
// so a flat region stays exactly flat. The 2D filter is the product of one profile in x and
// the same in y, as pbrt-v4's and Mitsuba 3's are.
#pragma once
#include <memory>
#include <string>
#include "core/distribution.h"
#include "core/vector.h"

namespace musa {

class PixelFilter {
public:
    enum class Type { Box, Tent, Gaussian, Mitchell, LanczosSinc };
    /// The box of one pixel (radius 0.5): each sample uniform over its pixel, as darts.
    PixelFilter() = default;
    static PixelFilter box(float radius);
    /// 1 - |x| / radius per axis: pbrt-v4's "triangle" (radius 2) and Mitsuba 3's "tent" (1).
    static PixelFilter tent(float radius);
    /// exp(-x^2 / (2 sigma^2)) - exp(-radius^2 / (2 sigma^2)) per axis (0 at the radius), as
    /// pbrt-v4's and Mitsuba 3's. Sampled from its profile tabulated across the diameter at
    /// points sigma / 64 apart (at least 257, at most 16385) and linearly interpolated: the
    /// 2D filter within 1e-4 of its peak (up to a radius of 128 sigma).
    static PixelFilter gaussian(float sigma, float radius);
    /// Mitchell and Netravali's cubic with parameters B and C over [-radius, radius] per
    /// axis, as pbrt-v4's (its default: radius 2, B = C = 1/3; Mitsuba 3's "catmullrom" is
    /// B = 0, C = 1/2). Negative in its outer part: beyond 0.57 of the radius for B = C = 1/3.
    static PixelFilter mitchell(float radius, float b, float c);
    /// sinc(x) sinc(x / tau) for |x| <= radius, pbrt-v4's "sinc" (radius 4, tau 3) and
    /// Mitsuba 3's "lanczos" (radius = tau = its lobes, 3). Negative in alternate lobes.
    static PixelFilter lanczosSinc(float radius, float tau);
    // (Both are sampled from their absolute value, tabulated as the gaussian's profile is,
    // at points 1/256 pixel apart, at most 16385.)

    /// Whether the filter is negative somewhere: its samples then carry a sign.
    bool hasNegativeLobes() const { return type_ == Type::Mitchell || type_ == Type::LanczosSinc; }

    /// The film position (pixels, (0, 0) the top-left corner) of a sample of pixel (x, y)
    /// drawn with the uniforms u.
    Vec2f filmPosition(int x, int y, Vec2f u) const {
        if (type_ == Type::Box) {  // (x + 0.5 - r) + 2 r u: for r = 0.5 exactly x + u
            float start = 0.5f - radius_, width = 2 * radius_;
            return Vec2f(float(x) + start + width * u.x, float(y) + start + width * u.y);
        }
        Vec2f o = sampleOffset(u);
        return Vec2f(float(x) + 0.5f + o.x, float(y) + 0.5f + o.y);
    }
    /// filmPosition(), and whether the filter is negative at the drawn offset: the sample's
    /// weight is then -1, else 1.
    Vec2f filmPosition(int x, int y, Vec2f u, bool &negative) const {
        negative = false;
        if (!hasNegativeLobes()) return filmPosition(x, y, u);
        Vec2f o = sampleOffset(u);
        negative = evaluate(o) < 0;
        return Vec2f(float(x) + 0.5f + o.x, float(y) + 0.5f + o.y);
    }
    /// A sample's offset from its pixel's centre, in [-radius, radius]^2.
    Vec2f sampleOffset(Vec2f u) const;
    /// The filter at an offset from the pixel's centre (1 at the centre of a box or tent).
    float evaluate(Vec2f offset) const { return profile(offset.x) * profile(offset.y); }
    /// The density of sampleOffset's offsets: the filter's absolute value normalised to
    /// integrate to 1.
    float pdf(Vec2f offset) const;
    float radius() const { return radius_; }
    Type type() const { return type_; }
    /// The type's name with the parameters ("gaussian (sigma 0.5, radius 1.5)"), for the
    /// render log.
    std::string describe() const;

private:
    /// The filter along one axis, at x pixels from the centre.
    float profile(float x) const;
    /// Sets profile_ from the profile at n points.
    void tabulateProfile(int n);
    Type type_ = Type::Box;
    float radius_ = 0.5f, sigma_ = 0.5f;  // sigma: the gaussian's, or the sinc window's tau
    float b_ = 1.0f / 3, c_ = 1.0f / 3;   // Mitchell's
    std::shared_ptr<const PiecewiseLinear1D> profile_;  // |profile| over [-radius, radius] mapped to [0, 1]
};

}  // namespace musa
