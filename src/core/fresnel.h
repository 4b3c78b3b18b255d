// Fresnel equations for dielectric interfaces.
#pragma once
#include "core/vector.h"

namespace musa {

/// Unpolarised Fresnel reflectance for light arriving with cosine cosI to the normal,
/// eta = (ior on the normal's side opposite the light) / (ior on the light's side)
/// for cosI > 0; a negative cosI means arriving from the other side.
inline float fresnelDielectric(float cosI, float eta) {
    cosI = clamp(cosI, -1, 1);
    if (cosI < 0) {
        eta = 1 / eta;
        cosI = -cosI;
    }
    float sin2T = (1 - cosI * cosI) / (eta * eta);
    if (sin2T >= 1) return 1;  // total internal reflection
    float cosT = safeSqrt(1 - sin2T);
    float rs = (cosI - eta * cosT) / (cosI + eta * cosT);
    float rp = (eta * cosI - cosT) / (eta * cosI + cosT);
    return 0.5f * (rs * rs + rp * rp);
}

/// Refracts w (pointing away from the surface, on the side cos(w, n) > 0) through n
/// with relative ior eta (transmitted / incident). False on total internal reflection.
inline bool refract(const Vec3f &w, const Vec3f &n, float eta, Vec3f &wt) {
    float cosI = dot(n, w);
    float sin2T = (1 - cosI * cosI) / (eta * eta);
    if (sin2T >= 1) return false;
    float cosT = safeSqrt(1 - sin2T);
    wt = -w / eta + n * (cosI / eta - cosT);
    return true;
}

}  // namespace musa
