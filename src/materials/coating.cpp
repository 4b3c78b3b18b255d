#include "materials/coating.h"
#include <cmath>
#include <map>
#include <tuple>
#include "core/fresnel.h"
#include "core/parallel_table.h"
#include "materials/microfacet.h"

namespace musa {

namespace {
/// What a microfacet dielectric interface of relative index eta seen from wo (at cosine mu)
/// reflects, or refracts through: the mean of its visible-normal sampling weight, F G / G1
/// (or (1 - F) G / G1 with the refracted direction), over an n x n grid of cell centres.
/// Total internal reflection makes the weight jump along a curve of the grid, so the grid
/// is fine: with n = 96 the mean is within 1e-3 of the integral (24 would be 1e-2).
float lobeAlbedo(MicrofacetKind kind, Masking masking, float alpha, float eta, float mu, bool refracted) {
    Microfacet d(alpha, alpha, kind, masking);
    Vec3f wo(safeSqrt(1 - mu * mu), 0, mu);
    constexpr int n = 96;
    double sum = 0;
    for (int a = 0; a < n; ++a)
        for (int b = 0; b < n; ++b) {
            Vec3f m = d.sampleVisible(wo, Vec2f((a + 0.5f) / n, (b + 0.5f) / n));
            float F = fresnelDielectric(dot(wo, m), eta);
            Vec3f wi;
            if (!refracted) {
                wi = reflect(wo, m);
                if (wi.z > 0) sum += F * d.G(wo, wi) / d.G1(wo);
            } else if (refract(wo, m, eta, wi) && wi.z < 0) {
                sum += (1 - F) * d.G(wo, wi) / d.G1(wo);
            }
        }
    return float(sum / (n * n));
}
}  // namespace

std::shared_ptr<const DielectricCoating> DielectricCoating::get(float eta, MicrofacetKind kind, Masking masking) {
    static std::mutex mutex;
    static std::map<std::tuple<float, MicrofacetKind, Masking>, std::shared_ptr<const DielectricCoating>> cache;
    std::lock_guard lock(mutex);
    auto &c = cache[{eta, kind, masking}];
    if (!c) c = std::make_shared<DielectricCoating>(eta, kind, masking);
    return c;
}

DielectricCoating::DielectricCoating(float eta, MicrofacetKind kind, Masking masking)
    : eta_(eta), kind_(kind), masking_(masking) {}

const DielectricCoating::Row &DielectricCoating::row(int k) const {
    std::call_once(built_[k], [&] { build(k); });
    return rows_[k];
}

void DielectricCoating::build(int k) const {
    Row &r = rows_[k];
    if (k == 0) {  // smooth: exact Fresnel
        for (int j = 0; j < kCosines; ++j) r.T[j] = 1 - fresnelDielectric(std::max(1e-4f, j / float(kCosines - 1)), eta_);
        // Fdr = 2 int_0^1 F_inside(mu) mu dmu, by the midpoint rule, finely: the Fresnel
        // reflectance from inside has a kink at the critical angle.
        const int n = 8192;
        double sum = 0;
        for (int j = 0; j < n; ++j) {
            float mu = (j + 0.5f) / n;
            sum += fresnelDielectric(mu, 1 / eta_) * mu;
        }
        r.internal = float(2 * sum / n);
        return;
    }
    float alpha = sqr(k / float(kAlphas - 1));
    // Fdr's integral by the midpoint rule on either side of the critical angle's cosine
    // (where the lobe seen from inside changes fastest), kHalf points each.
    constexpr int kHalf = 32;
    float critical = eta_ > 1 ? std::sqrt(1 - 1 / (eta_ * eta_)) : 0.5f;
    std::array<float, 2 * kHalf> inside{};
    // Rows are built when first used, maybe from inside a render's parallel loop
    // (parallelTable isolates its loop).
    parallelTable(kCosines + 2 * kHalf, [&](int j) {
        if (j < kCosines) {
            r.T[j] = lobeAlbedo(kind_, masking_, alpha, eta_, std::max(1e-4f, j / float(kCosines - 1)), true);
            return;
        }
        int i = j - kCosines;
        float lo = i < kHalf ? 0 : critical, hi = i < kHalf ? critical : 1;
        float mu = lo + (hi - lo) * ((i % kHalf) + 0.5f) / kHalf;
        inside[size_t(i)] = lobeAlbedo(kind_, masking_, alpha, 1 / eta_, mu, false) * mu * (hi - lo) / kHalf;
    });
    double sum = 0;
    for (float v : inside) sum += v;
    r.internal = float(2 * sum);
}

float DielectricCoating::transmittance(float alpha, float mu) const {
    if (alpha <= 0) return 1 - fresnelDielectric(mu, eta_);
    float s = std::min(std::sqrt(alpha), 1.0f) * (kAlphas - 1);
    int k = std::min(int(s), kAlphas - 2);
    float ws = s - k;
    float x = clamp(mu, 0, 1) * (kCosines - 1);
    int j = std::min(int(x), kCosines - 2);
    float wx = x - j;
    const Row &a = row(k), &b = row(k + 1);
    float ta = a.T[j] + wx * (a.T[j + 1] - a.T[j]), tb = b.T[j] + wx * (b.T[j + 1] - b.T[j]);
    return ta + ws * (tb - ta);
}

float DielectricCoating::internalReflectance(float alpha) const {
    if (alpha <= 0) return row(0).internal;
    float s = std::min(std::sqrt(alpha), 1.0f) * (kAlphas - 1);
    int k = std::min(int(s), kAlphas - 2);
    float ws = s - k;
    return row(k).internal + ws * (row(k + 1).internal - row(k).internal);
}

Color3 DielectricCoating::base(const Color3 &albedo, bool nonlinear, float alpha, float muO, float muI) const {
    float fdr = internalReflectance(alpha);
    // (An albedo above 1 could make the nonlinear sum diverge: it is kept finite.)
    auto sum = [&](float c) { return c / std::max(1e-3f, 1 - (nonlinear ? c : 1.0f) * fdr); };
    Color3 a(sum(albedo.r), sum(albedo.g), sum(albedo.b));
    return a * (transmittance(alpha, muO) * transmittance(alpha, muI) * muI * kInvPi / (eta_ * eta_));
}

}  // namespace musa
