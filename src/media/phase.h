// Phase functions: the angular distribution of light scattered in a medium.
// Directions point away from the scattering point: wo toward the viewer, wi toward the
// light. Values are densities over the sphere (they integrate to 1), so sampling has
// weight 1.
#pragma once
#include "core/frame.h"
#include "core/trig.h"
#include "core/vector.h"

namespace musa {

/// Henyey-Greenstein with asymmetry g in (-1, 1); g = 0 is isotropic, g > 0 forward.
class HenyeyGreenstein {
public:
    explicit HenyeyGreenstein(float g = 0) : g_(clamp(g, -0.99f, 0.99f)) {}
    float g() const { return g_; }

    /// Density of scattering from wo into wi (cos between the light's travel and wi's reverse).
    float eval(const Vec3f &wo, const Vec3f &wi) const { return hg(dot(-wo, wi)); }

    /// Samples wi given wo; returns the density.
    float sample(const Vec3f &wo, Vec2f u, Vec3f &wi) const {
        float cosT;
        if (std::abs(g_) < 1e-3f) {
            cosT = 1 - 2 * u.x;
        } else {
            float s = (1 - g_ * g_) / (1 + g_ - 2 * g_ * u.x);
            cosT = (1 + g_ * g_ - s * s) / (2 * g_);
        }
        cosT = clamp(cosT, -1, 1);
        float sinT = safeSqrt(1 - cosT * cosT), sp, cp;
        sinCos2Pi(u.y, sp, cp);
        Frame f(-wo);  // around the direction of travel
        wi = f.toWorld(Vec3f(sinT * cp, sinT * sp, cosT));
        return hg(cosT);
    }

private:
    float hg(float cosT) const {
        float d = 1 + g_ * g_ - 2 * g_ * cosT;
        return kInv4Pi * (1 - g_ * g_) / (d * std::sqrt(std::max(d, 1e-12f)));
    }
    float g_;
};

}  // namespace musa
