// Participating media. A homogeneous medium has constant absorption and scattering
// coefficients (per unit length, per colour channel) and a Henyey-Greenstein phase
// function. Distance sampling picks a colour channel uniformly and weights with the
// average density over channels (one-sample MIS over channels, as pbrt-v3 / Mitsuba do
// for chromatic media), so colour is not biased.
//
// A heterogeneous medium scales those coefficients by a density grid placed in the world
// (media/density_grid.h; zero outside its box). Free flights are sampled by delta
// tracking against the grid's block maxima, with the colour handled by spectral tracking
// (Kutz et al. 2017: real and null collisions chosen by their average over channels,
// each channel weighted by its own share), and transmittance is estimated by ratio
// tracking; both are unbiased, and their random numbers come from a generator seeded by
// the caller's sample (or the ray), so renders stay deterministic.
#pragma once
#include <cstring>
#include <memory>
#include "core/rng.h"
#include "core/transform.h"
#include "media/density_grid.h"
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
    /// Heterogeneous: the coefficients at density 1, and the grid whose unit cube
    /// `gridToWorld` places.
    Medium(Color3 sigmaA, Color3 sigmaS, float g, std::shared_ptr<const DensityGrid> grid, const Transform &gridToWorld)
        : Medium(sigmaA, sigmaS, g) {
        grid_ = std::move(grid);
        worldToGrid_ = gridToWorld.inverse();
    }

    bool homogeneous() const { return !grid_; }
    /// The largest sigma_t of any channel anywhere in the medium.
    float majorant() const { return sigmaT_.maxComponent() * (grid_ ? grid_->maxValue() : 1.0f); }
    /// The grid's box in the world (heterogeneous media only).
    Transform gridToWorld() const { return worldToGrid_.inverse(); }

    /// Samples a free-flight distance along the unit-direction ray's segment [0, tMax).
    /// `uChannel` picks the channel, `uDist` the distance (for a heterogeneous medium the
    /// two seed the tracking's own generator).
    MediumSample sample(const Ray &ray, float tMax, float uChannel, float uDist) const {
        if (grid_) return sampleGrid(ray, tMax, hashCombine(floatBits(uChannel), floatBits(uDist)));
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

    /// Transmittance along the unit direction d from o over distance `dist` (may be infinite).
    Color3 transmittance(const Vec3f &o, const Vec3f &d, float dist) const {
        if (!grid_) return transmittance(dist);
        return transmittanceGrid(o, d, dist, hashCombine(hashCombine(floatBits(o.x), floatBits(o.y)),
                                                         hashCombine(hashCombine(floatBits(o.z), floatBits(d.x)),
                                                                     hashCombine(floatBits(d.y), floatBits(d.z)))));
    }

    // The closed forms below hold for homogeneous media only.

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

    /// exp(-sigma_t d) (homogeneous)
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
    static uint64_t floatBits(float f) {
        uint32_t b;
        std::memcpy(&b, &f, 4);
        return b;
    }
    /// The part [t0, t1) of the ray (o, d) inside the grid's box, in the ray's parameter;
    /// false if none of [0, tMax) is.
    bool clipToGrid(const Vec3f &o, const Vec3f &d, float tMax, Vec3f &og, Vec3f &dg, float &t0, float &t1) const;
    MediumSample sampleGrid(const Ray &ray, float tMax, uint64_t seed) const;
    Color3 transmittanceGrid(const Vec3f &o, const Vec3f &d, float dist, uint64_t seed) const;

    Color3 sigmaA_, sigmaS_, sigmaT_;
    HenyeyGreenstein phase_;
    std::shared_ptr<const DensityGrid> grid_;
    Transform worldToGrid_;  // (holds its inverse too)
};

using MediumPtr = std::shared_ptr<const Medium>;

/// Which media lie on either side of a surface. A shape without one leaves the ray's
/// medium unchanged when it is crossed.
struct MediumInterface {
    const Medium *inside = nullptr, *outside = nullptr;
    bool set = false;
};

}  // namespace musa
