// Participating media. A homogeneous medium has constant absorption and scattering
// coefficients (per unit length, per colour channel) and a Henyey-Greenstein phase
// function. Distance sampling picks a colour channel uniformly and weights with the
// average density over channels (one-sample MIS over channels, as pbrt-v3 / Mitsuba do
// for chromatic media), so colour is not biased.
#pragma once
#include <memory>
#include "core/rng.h"
#include "media/phase.h"

namespace musa {

struct MediumSample {
    bool scattered = false;  ///< a real scattering event before tMax
    float t = 0;             ///< its distance along the ray
    Color3 weight{1};        ///< throughput factor (transmittance x sigma_s / pdf, or Tr / P(pass))
};

class Medium {
public:
    Medium(Color3 sigmaA, Color3 sigmaS, float g) : sigmaA_(sigmaA), sigmaS_(sigmaS), sigmaT_(sigmaA + sigmaS), phase_(g) {}

    /// Samples a free-flight distance along a unit-direction ray segment [0, tMax).
    /// `uChannel` picks the channel, `uDist` the distance.
    MediumSample sample(float tMax, float uChannel, float uDist) const {
        MediumSample m;
        int c = std::min(2, int(uChannel * 3));
        float st = sigmaT_[c];
        float t = st > 0 ? -std::log1p(-uDist) / st : INFINITY;
        if (t < tMax) {
            Color3 tr = transmittance(t);
            float pdf = (sigmaT_.r * tr.r + sigmaT_.g * tr.g + sigmaT_.b * tr.b) / 3;
            m.scattered = true;
            m.t = t;
            m.weight = pdf > 0 ? tr * sigmaS_ / pdf : Color3(0);
        } else {
            Color3 tr = transmittance(tMax);
            float pdf = (tr.r + tr.g + tr.b) / 3;
            m.weight = pdf > 0 ? tr / pdf : Color3(0);
        }
        return m;
    }

    /// A distance in [0, tMax) with density proportional to transmittance (truncated
    /// exponential of a channel picked by uChannel, one-sample MIS over channels).
    /// Returns false if tMax is infinite and the medium does not attenuate.
    bool sampleTruncated(float tMax, float uChannel, float uDist, float &t, float &pdf) const {
        int c = std::min(2, int(uChannel * 3));
        float st = sigmaT_[c];
        if (st > 0) {
            t = -std::log1p(-uDist * -std::expm1(-st * tMax)) / st;
        } else if (std::isfinite(tMax)) {
            t = uDist * tMax;
        } else {
            return false;
        }
        t = std::min(t, std::nextafter(tMax, 0.0f));
        pdf = pdfTruncated(tMax, t);
        return pdf > 0 && std::isfinite(pdf);
    }

    /// The density with which sampleTruncated(tMax) draws t (the average over channels).
    float pdfTruncated(float tMax, float t) const {
        if (!(t >= 0 && t < tMax)) return 0;
        float pdf = 0;
        for (int k = 0; k < 3; ++k) {
            float s = sigmaT_[k];
            if (s > 0) pdf += s * std::exp(-s * t) / -std::expm1(-s * tMax) / 3;
            else if (std::isfinite(tMax)) pdf += 1 / tMax / 3;
        }
        return pdf;
    }

    /// exp(-sigma_t d)
    Color3 transmittance(float d) const {
        if (!std::isfinite(d)) {
            return Color3(sigmaT_.r > 0 ? 0.0f : 1.0f, sigmaT_.g > 0 ? 0.0f : 1.0f, sigmaT_.b > 0 ? 0.0f : 1.0f);
        }
        return Color3(std::exp(-sigmaT_.r * d), std::exp(-sigmaT_.g * d), std::exp(-sigmaT_.b * d));
    }

    const HenyeyGreenstein &phase() const { return phase_; }
    const Color3 &sigmaT() const { return sigmaT_; }
    const Color3 &sigmaS() const { return sigmaS_; }

private:
    Color3 sigmaA_, sigmaS_, sigmaT_;
    HenyeyGreenstein phase_;
};

using MediumPtr = std::shared_ptr<const Medium>;

/// Which media lie on either side of a surface. A shape without one leaves the ray's
/// medium unchanged when it is crossed.
struct MediumInterface {
    const Medium *inside = nullptr, *outside = nullptr;
    bool set = false;
};

}  // namespace musa
