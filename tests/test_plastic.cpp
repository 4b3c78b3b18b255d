// Plastic (a dielectric coating over a diffuse base, Mitsuba 3's model) and the indices of
// refraction the dielectrics read. Sampling against the pdf and energy bounds are in
// test_materials' suites; these check what the model promises.
#include <gtest/gtest.h>
#include "core/warp.h"
#include "materials/coating.h"
#include "core/fresnel.h"
#include "materials/microfacet.h"
#include "tests/helpers.h"

using namespace musa;

namespace {

Vec3f dirAt(float deg) { return Vec3f(std::sin(radians(deg)), 0, std::cos(radians(deg))); }

/// Fdr = 2 int_0^1 F(mu) mu dmu for light arriving from inside a medium of index eta.
double internalFdr(double eta) {
    const int n = 200000;
    double sum = 0;
    for (int j = 0; j < n; ++j) {
        double mu = (j + 0.5) / n;
        sum += fresnelDielectric(float(mu), float(1 / eta)) * mu;
    }
    return 2 * sum / n;
}

/// What a material reflects in all toward wo, green channel: its Dirac lobe's weight (the
/// mirror's, read from a sample that picks it) plus the integral of eval over the
/// hemisphere, by an n x n midpoint grid over cosine-weighted directions.
double reflected(const Material &m, const Vec3f &wo, bool withMirror, int n = 256) {
    SurfaceHit h;
    double total = 0;
    if (withMirror) {
        BSDFSample s;
        EXPECT_TRUE(m.sample(h, wo, {0.5f, 0.5f}, 0, s));
        EXPECT_TRUE(s.delta);
        total += s.weight.g * s.pdf;
    }
    double sum = 0;
    for (int a = 0; a < n; ++a)
        for (int b = 0; b < n; ++b) {
            Vec3f wi = warp::squareToCosineHemisphere(Vec2f((a + 0.5f) / n, (b + 0.5f) / n));
            sum += m.eval(h, wo, wi).g / warp::squareToCosineHemispherePdf(wi);
        }
    return total + sum / (n * n);
}

/// The integral of f over the upper hemisphere, by a 600 x 600 midpoint grid over (cos theta, phi).
template <class F> double overHemisphere(F f) {
    const int n = 600;
    double sum = 0;
    for (int a = 0; a < n; ++a)
        for (int b = 0; b < n; ++b) {
            float z = (a + 0.5f) / n, phi = 2 * kPi * (b + 0.5f) / n, r = std::sqrt(1 - z * z);
            sum += f(Vec3f(r * std::cos(phi), r * std::sin(phi), z));
        }
    return sum * 2 * kPi / (double(n) * n);
}

/// The directional reflectance of a GGX lobe of index eta, F D G / (4 cos_o), over the
/// hemisphere: not the visible-normal sampling the coating tabulates with.
double lobeReflectance(float alpha, float eta, float mu) {
    Microfacet d(alpha, alpha);
    Vec3f wo(std::sqrt(1 - mu * mu), 0, mu);
    return overHemisphere([&](const Vec3f &wi) {
        Vec3f m = normalize(wo + wi);
        return fresnelDielectric(dot(wo, m), eta) * d.D(m) * d.G(wo, wi) / (4 * wo.z);
    });
}

/// What a GGX interface (musa's rough_dielectric, of index eta and the given alpha) seen from
/// wo at cosine mu refracts in all: eval, without the radiance's 1/eta^2, over the lower
/// hemisphere.
double lobeTransmittance(float alpha, float eta, float mu) {
    MaterialPtr glass = test::makeMaterial(R"({"type": "rough_dielectric", "alpha": )" + std::to_string(alpha) +
                                           R"(, "ior": )" + std::to_string(eta) + "}");
    SurfaceHit h;
    Vec3f wo(std::sqrt(1 - mu * mu), 0, mu);
    return eta * eta * overHemisphere([&](const Vec3f &w) { return glass->eval(h, wo, Vec3f(w.x, w.y, -w.z)).g; });
}

}  // namespace

// A white smooth plastic reflects all the light it receives, whatever the ior and the angle:
// the coating's mirror F(mu_o), and the rest from the base (1 - Fdr_outside = eta^2 (1 - Fdr)).
TEST(Plastic, WhiteSmoothPlasticReflectsEverything) {
    for (const char *ior : {"1.33", "1.5", "2.4"}) {
        MaterialPtr m = test::makeMaterial(std::string(R"({"type": "plastic", "albedo": 1, "ior": )") + ior + "}");
        for (float deg : {0.0f, 30.0f, 60.0f, 85.0f})
            EXPECT_NEAR(reflected(*m, dirAt(deg), true), 1, 2e-3) << "ior " << ior << " at " << deg << " deg";
    }
}

// The base reflects albedo (1 - F(mu_o)) in all; "nonlinear" counts the albedo at each of the
// bounces between base and coating: albedo (1 - Fdr) / (1 - albedo Fdr) instead.
TEST(Plastic, NonlinearCountsTheBaseAtEveryBounce) {
    const float eta = 1.5f, albedo = 0.4f;
    double fdr = internalFdr(eta);
    EXPECT_NEAR(fdr, 0.5964, 1e-3);  // the known value of 1 - (1 - Fdr_outside(1.5) = 0.0918) / 1.5^2
    MaterialPtr linear = test::makeMaterial(R"({"type": "plastic", "albedo": 0.4})");
    MaterialPtr nonlinear = test::makeMaterial(R"({"type": "plastic", "albedo": 0.4, "nonlinear": true})");
    for (float deg : {10.0f, 50.0f, 75.0f}) {
        Vec3f wo = dirAt(deg);
        double F = fresnelDielectric(wo.z, eta);
        EXPECT_NEAR(reflected(*linear, wo, true), F + albedo * (1 - F), 2e-3) << deg;
        EXPECT_NEAR(reflected(*nonlinear, wo, true), F + (1 - F) * albedo * (1 - fdr) / (1 - albedo * fdr), 2e-3)
            << deg;
    }
    // The coating's own Fdr, tabulated once per ior, is that integral.
    EXPECT_NEAR(DielectricCoating::get(eta)->internalReflectance(0), fdr, 1e-4);
}

// A rough coating lets in what a rough_dielectric of its roughness refracts (less than it
// does not reflect: its microfacets shadow some light), at the table's nodes and between
// them, and reflects back down the cosine-weighted average of its reflectance from inside.
TEST(Plastic, RoughCoatingTransmitsWhatARoughDielectricRefracts) {
    auto coating = DielectricCoating::get(1.5f);
    for (float alpha : {0.0625f, 0.25f, 0.3f, 0.6f})
        for (float mu : {0.15f, 0.5f, 0.93f}) {
            double t = lobeTransmittance(alpha, 1.5f, mu);
            EXPECT_NEAR(coating->transmittance(alpha, mu), t, 3e-3) << "alpha " << alpha << ", mu " << mu;
            EXPECT_LT(t, 1 - lobeReflectance(alpha, 1.5f, mu) - (alpha > 0.2f ? 3e-3 : 0)) << alpha << " " << mu;
        }
    for (float alpha : {0.09f, 0.5f}) {
        const int n = 24;
        double sum = 0;
        for (int j = 0; j < n; ++j) {
            float mu = (j + 0.5f) / n;
            sum += lobeReflectance(alpha, 1 / 1.5f, mu) * mu;
        }
        EXPECT_NEAR(coating->internalReflectance(alpha), 2 * sum / n, 5e-3) << "alpha " << alpha;
    }
    // Smooth is the limit of rough: the base of a nearly smooth rough plastic is the plastic's.
    MaterialPtr smooth = test::makeMaterial(R"({"type": "plastic", "albedo": 0.7})");
    MaterialPtr rough = test::makeMaterial(R"({"type": "rough_plastic", "albedo": 0.7, "alpha": 0.001})");
    SurfaceHit h;
    for (float a : {5.0f, 40.0f, 70.0f})
        for (float b : {20.0f, 60.0f}) {
            Vec3f wo = dirAt(a), wi(-std::sin(radians(b)) * 0.6f, std::sin(radians(b)) * 0.8f, std::cos(radians(b)));
            EXPECT_NEAR(rough->eval(h, wo, wi).g, smooth->eval(h, wo, wi).g, 0.01f * smooth->eval(h, wo, wi).g)
                << a << " " << b;
        }
}

// A white rough plastic loses what its single-scattering GGX coating loses, by design (as
// Mitsuba 3's roughplastic does): its mean sample weight is the coating lobe's reflectance
// plus T(mu_o) times what the base sends out through it, computed here from independent
// integrals of the lobe; nearly all of it when nearly smooth, less the rougher it is. The
// coating's tables hold T and Fdr to about 3e-4, which is 1e-3 of the energy here (the base's
// share grows by 2.4 times Fdr's error).
TEST(Plastic, WhiteRoughPlasticLosesWhatItsCoatingLoses) {
    const float eta = 1.5f;
    const Vec3f wo = dirAt(45);
    double previous = 1.001;
    for (float alpha : {0.01f, 0.1f, 0.4f}) {
        MaterialPtr m = test::makeMaterial(R"({"type": "rough_plastic", "albedo": 1, "alpha": )" + std::to_string(alpha) + "}");
        SurfaceHit h;
        PCG32 rng(9, 1);
        const int n = 1000000;
        double sum = 0, sum2 = 0;
        for (int i = 0; i < n; ++i) {
            BSDFSample s;
            Vec2f u = rng.next2D();
            double w = m->sample(h, wo, u, rng.nextFloat(), s) ? s.weight.g : 0;
            sum += w;
            sum2 += w * w;
        }
        double mean = sum / n, err = std::sqrt((sum2 / n - mean * mean) / n);
        EXPECT_LE(mean, 1 + 4 * err + 1e-3) << alpha;
        EXPECT_LT(mean, previous) << alpha;
        previous = mean;
        if (alpha == 0.01f) {
            EXPECT_GT(mean, 0.99) << "nearly smooth";
            continue;
        }
        const int k = 24;
        double out = 0, fdr = 0;
        for (int j = 0; j < k; ++j) {
            float mu = (j + 0.5f) / k;
            out += lobeTransmittance(alpha, eta, mu) * 2 * mu / k;
            fdr += lobeReflectance(alpha, 1 / eta, mu) * 2 * mu / k;
        }
        double spec = lobeReflectance(alpha, eta, wo.z);
        double expected = spec + lobeTransmittance(alpha, eta, wo.z) * out / (eta * eta * (1 - fdr));
        EXPECT_NEAR(mean, expected, 4 * err + 4e-3) << alpha;
    }
    EXPECT_LT(previous, 0.7);  // at alpha 0.4 more than a third is lost
}

// Every dielectric reads `ior`, or Mitsuba's `int_ior` / `ext_ior` as numbers or names.
TEST(Ior, ReadAsMusaOrMitsubaSpellIt) {
    auto normalReflectance = [](const std::string &json) {
        MaterialPtr m = test::makeMaterial(json);
        SurfaceHit h;
        BSDFSample s;
        EXPECT_TRUE(m->sample(h, Vec3f(0, 0, 1), {0.5f, 0.5f}, 0, s));
        return s.pdf;  // the reflection's probability: F at normal incidence
    };
    auto f0 = [](double eta) { return float(sqr((eta - 1) / (eta + 1))); };
    EXPECT_NEAR(normalReflectance(R"({"type": "dielectric"})"), f0(1.5), 1e-6);
    EXPECT_NEAR(normalReflectance(R"({"type": "dielectric", "ior": 1.7})"), f0(1.7), 1e-6);
    EXPECT_NEAR(normalReflectance(R"({"type": "dielectric", "int_ior": "water"})"), f0(1.333 / 1.000277), 1e-6);
    EXPECT_NEAR(normalReflectance(R"({"type": "dielectric", "int ior": "BK7", "ext_ior": "vacuum"})"), f0(1.5046), 1e-6);
    EXPECT_NEAR(normalReflectance(R"({"type": "dielectric", "int_ior": 1.0, "ext_ior": "water"})"), f0(1 / 1.333), 1e-6);
    EXPECT_NEAR(normalReflectance(R"({"type": "thin_dielectric", "int_ior": "diamond"})"),
                2 * f0(2.419 / 1.000277) / (1 + f0(2.419 / 1.000277)), 1e-6);
    EXPECT_THROW(test::makeMaterial(R"({"type": "rough_dielectric", "ior": 1.5, "ext_ior": 1})"), SceneError);
    EXPECT_THROW(test::makeMaterial(R"({"type": "plastic", "int_ior": "glas"})"), SceneError);
    EXPECT_THROW(test::makeMaterial(R"({"type": "plastic", "int_ior": 0})"), SceneError);
}
