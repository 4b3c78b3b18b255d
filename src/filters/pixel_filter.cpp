#include "filters/pixel_filter.h"
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

namespace musa {

void PixelFilter::tabulateProfile(int n) {
    // |profile| at n points across [-radius, radius], for PiecewiseLinear1D (the absolute
    // value: filters with negative lobes are drawn from it).
    std::vector<float> v(static_cast<size_t>(n));
    for (int i = 0; i < n; ++i) v[size_t(i)] = std::abs(profile(radius_ * (2 * float(i) / float(n - 1) - 1)));
    profile_ = std::make_shared<const PiecewiseLinear1D>(std::move(v));
}

PixelFilter PixelFilter::box(float radius) {
    PixelFilter f;
    f.radius_ = radius;
    return f;
}

PixelFilter PixelFilter::tent(float radius) {
    PixelFilter f;
    f.type_ = Type::Tent;
    f.radius_ = radius;
    // Linear on either side of the centre: three points describe it exactly.
    f.tabulateProfile(3);
    return f;
}

PixelFilter PixelFilter::gaussian(float sigma, float radius) {
    PixelFilter f;
    f.type_ = Type::Gaussian;
    f.radius_ = radius;
    f.sigma_ = sigma;
    // Linear interpolation errs by at most step^2 / 8 times the profile's largest second
    // derivative, 1 / sigma^2 (at the centre): with a step of sigma / 64 (385 points for a
    // radius of 3 sigma) that is 3.1e-5 of the peak along each axis, and twice that for
    // their product.
    double ratio = double(radius) / double(sigma);
    int n = int(std::clamp(std::ceil(ratio * 128.0) + 1, 257.0, 16385.0));
    f.tabulateProfile(n);
    return f;
}

namespace {
/// Points 1/256 pixel apart across the diameter, for profiles with detail at the pixel's
/// scale (Mitchell's cubic pieces, the sinc's lobes; their kinks in |profile| where it
/// changes sign fall within one step).
int finePoints(float radius) { return int(std::clamp(std::ceil(double(radius) * 512.0) + 1, 257.0, 16385.0)); }
}  // namespace

PixelFilter PixelFilter::mitchell(float radius, float b, float c) {
    PixelFilter f;
    f.type_ = Type::Mitchell;
    f.radius_ = radius;
    f.b_ = b;
    f.c_ = c;
    f.tabulateProfile(finePoints(radius));
    return f;
}

PixelFilter PixelFilter::lanczosSinc(float radius, float tau) {
    PixelFilter f;
    f.type_ = Type::LanczosSinc;
    f.radius_ = radius;
    f.sigma_ = tau;
    f.tabulateProfile(finePoints(radius));
    return f;
}

float PixelFilter::profile(float x) const {
    float a = std::abs(x);
    if (!(a <= radius_)) return 0;
    switch (type_) {
        case Type::Box: return 1;
        case Type::Tent: return std::max(0.0f, 1 - a / radius_);
        case Type::Gaussian: {
            float k = -0.5f / (sigma_ * sigma_);
            return std::max(0.0f, std::exp(k * a * a) - std::exp(k * radius_ * radius_));
        }
        case Type::Mitchell: {  // the cubic on [0, 2], stretched to the radius
            float t = 2 * a / radius_, b = b_, c = c_;
            if (t > 1)
                return (((-b - 6 * c) * t + (6 * b + 30 * c)) * t + (-12 * b - 48 * c)) * t * (1.0f / 6) +
                       (8 * b + 24 * c) * (1.0f / 6);
            return ((12 - 9 * b - 6 * c) * t * t * t + (-18 + 12 * b + 6 * c) * t * t + (6 - 2 * b)) * (1.0f / 6);
        }
        case Type::LanczosSinc: {
            auto sinc = [](float v) {
                float pv = kPi * v;
                return std::abs(v) < 1e-4f ? 1 - pv * pv * (1.0f / 6) : std::sin(pv) / pv;
            };
            return sinc(a) * sinc(a / sigma_);
        }
    }
    return 0;
}

Vec2f PixelFilter::sampleOffset(Vec2f u) const {
    if (type_ == Type::Box) return Vec2f(radius_ * (2 * u.x - 1), radius_ * (2 * u.y - 1));
    // Separable (|f| is a product too): each axis from its own uniform, by the tabulated profile's inverse cdf.
    float x = 0.5f, y = 0.5f, pdf;
    profile_->sample(u.x, x, pdf);
    profile_->sample(u.y, y, pdf);
    return Vec2f(radius_ * (2 * x - 1), radius_ * (2 * y - 1));
}

float PixelFilter::pdf(Vec2f o) const {
    if (!(std::abs(o.x) <= radius_ && std::abs(o.y) <= radius_)) return 0;
    float scale = 1 / (2 * radius_);  // from [0, 1] to [-radius, radius]
    if (type_ == Type::Box) return scale * scale;
    auto axis = [&](float v) { return profile_->pdf(0.5f + v * scale) * scale; };
    return axis(o.x) * axis(o.y);
}

std::string PixelFilter::describe() const {
    char buf[96] = "";
    switch (type_) {
        case Type::Box: std::snprintf(buf, sizeof buf, "box (radius %g)", double(radius_)); break;
        case Type::Tent: std::snprintf(buf, sizeof buf, "tent (radius %g)", double(radius_)); break;
        case Type::Gaussian:
            std::snprintf(buf, sizeof buf, "gaussian (sigma %g, radius %g)", double(sigma_), double(radius_));
            break;
        case Type::Mitchell:
            std::snprintf(buf, sizeof buf, "mitchell (B %g, C %g, radius %g)", double(b_), double(c_), double(radius_));
            break;
        case Type::LanczosSinc:
            std::snprintf(buf, sizeof buf, "lanczos sinc (radius %g, tau %g)", double(radius_), double(sigma_));
            break;
    }
    return buf;
}

}  // namespace musa
