// A dielectric coating over a diffuse base: what the `plastic` and `rough_plastic`
// materials share (the model of Mitsuba 3's plastic and roughplastic).
//
// Light from outside enters the coating with the fraction T(mu) that the coating refracts
// (1 - F(mu) when smooth; when rough, the directional transmittance of a microfacet interface,
// which also loses what its microfacets shadow), reaches the base, and bounces between the
// base and the coating's underside, which reflects the fraction Fdr of diffuse light back
// down (the interface's reflectance from inside, averaged over the cosine). Summed
// over those bounces, the base seen through the coating is
//   f = albedo' T(mu_o) T(mu_i) / (pi eta^2),   albedo' = albedo / (1 - Fdr)
// (or albedo / (1 - albedo Fdr), "nonlinear": the base's colour counted at every bounce,
// darker and more saturated). For a smooth coating, 1 - Fdr_outside = eta^2 (1 - Fdr), so
// the base reflects albedo T(mu_o) in all: with albedo 1, coating and base together reflect
// everything (a white furnace gives exactly 1).
#pragma once
#include <array>
#include <memory>
#include <mutex>
#include "core/vector.h"
#include "materials/microfacet.h"

namespace musa {

class DielectricCoating {
public:
    /// The coating of relative index eta (inside over outside) with a microfacet interface of
    /// that kind and masking when rough; one per eta, kind and masking is kept.
    static std::shared_ptr<const DielectricCoating> get(float eta, MicrofacetKind kind = MicrofacetKind::GGX,
                                                        Masking masking = Masking::HeightCorrelated);
    DielectricCoating(float eta, MicrofacetKind kind, Masking masking);

    float eta() const { return eta_; }
    /// T(mu): the fraction of light arriving from outside at cosine mu that a coating of
    /// roughness alpha (of the coating's distribution) refracts into it (0: smooth, exact Fresnel; else tabulated).
    float transmittance(float alpha, float mu) const;
    /// Fdr: the fraction of cosine-distributed light from below that the coating reflects
    /// back down (total internal reflection included).
    float internalReflectance(float alpha) const;
    /// The base's value times cos(theta_i), as above, for mu_o = cos(theta_o), mu_i = cos(theta_i).
    Color3 base(const Color3 &albedo, bool nonlinear, float alpha, float muO, float muI) const;

    static constexpr int kAlphas = 33;  ///< rows at alpha = (k / 32)^2
    static constexpr int kCosines = 64; ///< nodes at mu = j / 63 in each row

private:
    struct Row {
        std::array<float, kCosines> T{};
        float internal = 0;
    };
    const Row &row(int k) const;
    void build(int k) const;

    float eta_;
    MicrofacetKind kind_;
    Masking masking_;
    mutable std::array<Row, kAlphas> rows_;
    mutable std::array<std::once_flag, kAlphas> built_;
};

}  // namespace musa
