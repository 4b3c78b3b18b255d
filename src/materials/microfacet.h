// Microfacet distributions with visible-normal sampling, isotropic or anisotropic: GGX
// (Trowbridge-Reitz; Heitz 2018's sampling), musa's and pbrt-v4's default, and Beckmann
// (Mitsuba 3's default; sampled by Heitz and d'Eon 2014's visible slopes). Local frame:
// z = macro normal. Masking-shadowing is Smith's: height-correlated (pbrt-v4's, musa's
// default), or separable, G1(wo) G1(wi) (Mitsuba 3's; a little darker at grazing angles).
#pragma once
#include <algorithm>
#include <cmath>
#include "core/trig.h"
#include "core/vector.h"

namespace musa {

enum class MicrofacetKind { GGX, Beckmann };
enum class Masking { HeightCorrelated, Separable };

/// The inverse error function (Giles 2010's single-precision approximation, refined by a
/// Newton step), for x in (-1, 1).
inline float erfInv(float x) {
    float w = -std::log((1 - x) * (1 + x)), p;
    if (w < 5) {
        w -= 2.5f;
        p = 2.81022636e-08f;
        p = 3.43273939e-07f + p * w;
        p = -3.5233877e-06f + p * w;
        p = -4.39150654e-06f + p * w;
        p = 0.00021858087f + p * w;
        p = -0.00125372503f + p * w;
        p = -0.00417768164f + p * w;
        p = 0.246640727f + p * w;
        p = 1.50140941f + p * w;
    } else {
        w = std::sqrt(w) - 3;
        p = -0.000200214257f;
        p = 0.000100950558f + p * w;
        p = 0.00134934322f + p * w;
        p = -0.00367342844f + p * w;
        p = 0.00573950773f + p * w;
        p = -0.0076224613f + p * w;
        p = 0.00943887047f + p * w;
        p = 1.00167406f + p * w;
        p = 2.83297682f + p * w;
    }
    float y = p * x;
    // One Newton step on erf(y) = x: erf'(y) = 2 / sqrt(pi) exp(-y^2).
    float d = 1.1283791671f * std::exp(-y * y);
    return d > 0 ? y - (std::erf(y) - x) / d : y;
}

class Microfacet {
public:
    Microfacet(float alphaX, float alphaY, MicrofacetKind kind = MicrofacetKind::GGX,
               Masking masking = Masking::HeightCorrelated)
        : ax_(std::max(alphaX, 1e-4f)), ay_(std::max(alphaY, 1e-4f)), kind_(kind), masking_(masking) {}

    /// Path regularisation (pbrt-v4's rule): an alpha below 0.3 becomes
    /// clamp(2 alpha, 0.1, 0.3), so that near-specular lobes reached after a diffuse
    /// bounce are wide enough for light and BSDF sampling to find the lights they reflect.
    Microfacet regularized() const {
        auto widen = [](float a) { return a < 0.3f ? std::min(std::max(2 * a, 0.1f), 0.3f) : a; };
        return Microfacet(widen(ax_), widen(ay_), kind_, masking_);
    }
    /// This distribution, regularised when the hit asks for it (SurfaceHit::regularize).
    Microfacet at(bool regularize) const { return regularize ? regularized() : *this; }
    float alphaX() const { return ax_; }
    float alphaY() const { return ay_; }
    MicrofacetKind kind() const { return kind_; }
    Masking masking() const { return masking_; }

    /// Normal distribution D(m).
    float D(const Vec3f &m) const {
        if (m.z <= 0) return 0;
        float x = m.x / ax_, y = m.y / ay_, z2 = m.z * m.z;
        if (kind_ == MicrofacetKind::Beckmann) return std::exp(-(x * x + y * y) / z2) / (kPi * ax_ * ay_ * z2 * z2);
        float t = x * x + y * y + z2;
        return 1 / (kPi * ax_ * ay_ * t * t);
    }
    /// Smith's Lambda for direction w.
    float Lambda(const Vec3f &w) const {
        float z2 = w.z * w.z;
        if (z2 <= 0) return INFINITY;
        float a2t2 = (sqr(ax_ * w.x) + sqr(ay_ * w.y)) / z2;
        if (kind_ == MicrofacetKind::Beckmann) {
            if (!(a2t2 > 0)) return 0;
            float a = 1 / std::sqrt(a2t2);
            return 0.5f * (std::erf(a) - 1) + 0.28209479177f * std::exp(-a * a) / a;  // 1 / (2 sqrt(pi))
        }
        return 0.5f * (-1 + std::sqrt(1 + a2t2));
    }
    float G1(const Vec3f &w) const { return 1 / (1 + Lambda(w)); }
    /// Masking-shadowing, height-correlated or separable.
    float G(const Vec3f &wo, const Vec3f &wi) const {
        if (masking_ == Masking::Separable) return G1(wo) * G1(wi);
        return 1 / (1 + Lambda(wo) + Lambda(wi));
    }

    /// Visible normal seen from wo (wo.z > 0), density pdfVisible().
    Vec3f sampleVisible(const Vec3f &wo, Vec2f u) const {
        Vec3f vh = normalize(Vec3f(ax_ * wo.x, ay_ * wo.y, wo.z));
        if (kind_ == MicrofacetKind::Beckmann) return sampleVisibleBeckmann(vh, u);
        float lensq = vh.x * vh.x + vh.y * vh.y;
        Vec3f t1 = lensq > 0 ? Vec3f(-vh.y, vh.x, 0) / std::sqrt(lensq) : Vec3f(1, 0, 0);
        Vec3f t2 = cross(vh, t1);
        float r = std::sqrt(u.x), sp, cp;
        sinCos2Pi(u.y, sp, cp);
        float p1 = r * cp, p2 = r * sp;
        float s = 0.5f * (1 + vh.z);
        p2 = (1 - s) * safeSqrt(1 - p1 * p1) + s * p2;
        Vec3f nh = t1 * p1 + t2 * p2 + vh * safeSqrt(1 - p1 * p1 - p2 * p2);
        return normalize(Vec3f(ax_ * nh.x, ay_ * nh.y, std::max(1e-6f, nh.z)));
    }
    /// D_wo(m) = G1(wo) max(0, wo.m) D(m) / wo.z
    float pdfVisible(const Vec3f &wo, const Vec3f &m) const {
        if (wo.z <= 0) return 0;
        return G1(wo) * std::max(0.0f, dot(wo, m)) * D(m) / wo.z;
    }

private:
    /// Beckmann: the slopes of the visible normals of the unit-roughness distribution seen
    /// from the stretched direction vh, turned to vh's azimuth and stretched back. Along
    /// vh's azimuth the visible slope s has density (1 - tan(theta) s) exp(-s^2) / sqrt(pi)
    /// for s < cot(theta): its cdf, in b = erf(s), is proportional to
    /// 1 + b + tan(theta) exp(-s^2) / sqrt(pi), inverted by Newton's method kept inside a
    /// shrinking bracket. Across it the slope is a plain gaussian.
    Vec3f sampleVisibleBeckmann(const Vec3f &vh, Vec2f u) const {
        float sx, sy;
        float ux = clamp(u.x, 1e-6f, 1 - 1e-6f), uy = clamp(u.y, 1e-6f, 1 - 1e-6f);
        if (vh.z > 0.9999f) {
            float r = std::sqrt(-std::log(1 - ux)), sp, cp;
            sinCos2Pi(uy, sp, cp);
            sx = r * cp;
            sy = r * sp;
        } else {
            float sinT = safeSqrt(1 - vh.z * vh.z), tanT = sinT / vh.z, cotT = vh.z / sinT;
            constexpr float kInvSqrtPi = 0.56418958354f;
            float lo = -1, hi = std::erf(cotT);
            float norm = 1 / (1 + hi + kInvSqrtPi * tanT * std::exp(-cotT * cotT));
            float b = lo + (hi - lo) * ux;
            for (int it = 0; it < 24; ++it) {
                if (!(b > lo && b < hi)) b = 0.5f * (lo + hi);
                float s = erfInv(b);
                float value = norm * (1 + b + kInvSqrtPi * tanT * std::exp(-s * s)) - ux;
                if (std::abs(value) < 1e-6f) break;
                if (value > 0) hi = b;
                else lo = b;
                b -= value / (norm * (1 - s * tanT));
            }
            sx = erfInv(clamp(b, -1 + 1e-7f, 1 - 1e-7f));
            sy = erfInv(2 * uy - 1);
            // Turn from vh's azimuth to the frame's.
            float cosP = vh.x / sinT, sinP = vh.y / sinT, x = sx;
            sx = cosP * x - sinP * sy;
            sy = sinP * x + cosP * sy;
        }
        return normalize(Vec3f(-sx * ax_, -sy * ay_, 1));
    }

    float ax_, ay_;
    MicrofacetKind kind_;
    Masking masking_;
};

/// Fresnel reflectance of a conductor with complex ior eta + i k, per channel.
inline float fresnelConductor(float cosI, float eta, float k) {
    cosI = clamp(cosI, 0, 1);
    float c2 = cosI * cosI, s2 = 1 - c2;
    float e2 = eta * eta, k2 = k * k;
    float t0 = e2 - k2 - s2;
    float a2b2 = std::sqrt(std::max(0.0f, t0 * t0 + 4 * e2 * k2));
    float a = safeSqrt(0.5f * (a2b2 + t0));
    float t1 = a2b2 + c2, t2 = 2 * a * cosI;
    float rs = (t1 - t2) / (t1 + t2);
    float t3 = c2 * a2b2 + s2 * s2, t4 = t2 * s2;
    float rp = rs * (t3 - t4) / (t3 + t4);
    return 0.5f * (rp + rs);
}

}  // namespace musa
