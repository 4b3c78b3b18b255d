// Pixel reconstruction filters, applied by importance sampling (pbrt-v4's way): each camera
// sample's film position is drawn about its pixel's centre from the filter's own
// distribution and counts for that pixel alone, with weight 1. A pixel's expected value is
// then the filter-weighted average of the image around its centre, its samples stay its
// own (so the per-pixel variance, the denoiser's input and a resumed render are unchanged),
// and neighbouring pixels' noise stays independent. Mitsuba 3 instead splats each sample
// into every pixel the filter reaches, which correlates neighbours.
//
// Only filters without negative lobes are offered: with weight 1 per sample, a filter's
// value is its density. The 2D filter is the product of one profile in x and the same in y,
// as pbrt-v4's and Mitsuba 3's are.
#pragma once
#include <memory>
#include <string>
#include "core/distribution.h"
#include "core/vector.h"

namespace musa {

class PixelFilter {
public:
    enum class Type { Box, Tent, Gaussian };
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
    /// A sample's offset from its pixel's centre, in [-radius, radius]^2.
    Vec2f sampleOffset(Vec2f u) const;
    /// The filter at an offset from the pixel's centre (1 at the centre of a box or tent).
    float evaluate(Vec2f offset) const { return profile(offset.x) * profile(offset.y); }
    /// The density of sampleOffset's offsets (the filter normalised to integrate to 1).
    float pdf(Vec2f offset) const;
    float radius() const { return radius_; }
    Type type() const { return type_; }
    /// "box", "tent" or "gaussian" with the parameters ("gaussian (sigma 0.5, radius 1.5)"),
    /// for the render log.
    std::string describe() const;

private:
    /// The filter along one axis, at x pixels from the centre.
    float profile(float x) const;
    Type type_ = Type::Box;
    float radius_ = 0.5f, sigma_ = 0.5f;
    std::shared_ptr<const PiecewiseLinear1D> profile_;  // over [-radius, radius] mapped to [0, 1]
};

}  // namespace musa
