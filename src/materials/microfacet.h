// The GGX (Trowbridge-Reitz) microfacet distribution with visible-normal sampling
// (Heitz 2018), isotropic or anisotropic. Local frame: z = macro normal.
#pragma once
#include <algorithm>
#include <cmath>
#include "core/trig.h"
#include "core/vector.h"

namespace musa {

class GGX {
public:
    GGX(float alphaX, float alphaY) : ax_(std::max(alphaX, 1e-4f)), ay_(std::max(alphaY, 1e-4f)) {}

    /// Path regularisation (pbrt-v4's rule): an alpha below 0.3 becomes
    /// clamp(2 alpha, 0.1, 0.3), so that near-specular lobes reached after a diffuse
    /// bounce are wide enough for light and BSDF sampling to find the lights they reflect.
    GGX regularized() const {
        auto widen = [](float a) { return a < 0.3f ? std::min(std::max(2 * a, 0.1f), 0.3f) : a; };
        return GGX(widen(ax_), widen(ay_));
    }
    /// This distribution, regularised when the hit asks for it (SurfaceHit::regularize).
    GGX at(bool regularize) const { return regularize ? regularized() : *this; }
    float alphaX() const { return ax_; }
    float alphaY() const { return ay_; }

    /// Normal distribution D(m).
    float D(const Vec3f &m) const {
        if (m.z <= 0) return 0;
        float x = m.x / ax_, y = m.y / ay_;
        float t = x * x + y * y + m.z * m.z;
        return 1 / (kPi * ax_ * ay_ * t * t);
    }
    /// Smith's Lambda for direction w.
    float Lambda(const Vec3f &w) const {
        float z2 = w.z * w.z;
        if (z2 <= 0) return INFINITY;
        float a2t2 = (sqr(ax_ * w.x) + sqr(ay_ * w.y)) / z2;
        return 0.5f * (-1 + std::sqrt(1 + a2t2));
    }
    float G1(const Vec3f &w) const { return 1 / (1 + Lambda(w)); }
    /// Height-correlated masking-shadowing.
    float G(const Vec3f &wo, const Vec3f &wi) const { return 1 / (1 + Lambda(wo) + Lambda(wi)); }

    /// Visible normal seen from wo (wo.z > 0), density pdfVisible().
    Vec3f sampleVisible(const Vec3f &wo, Vec2f u) const {
        Vec3f vh = normalize(Vec3f(ax_ * wo.x, ay_ * wo.y, wo.z));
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
    float ax_, ay_;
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
