// Every material: sample() against pdf() (chi-square), eval()/pdf() against the
// sample weight, and energy conservation (a white material never reflects more than 1).
#include <gtest/gtest.h>
#include <unistd.h>
#include "core/frame.h"
#include "core/warp.h"
#include "core/fresnel.h"
#include "materials/microfacet.h"
#include "tests/helpers.h"
#include "tests/stats.h"

using namespace musa;

namespace {

struct Case {
    const char *name;
    const char *json;
    bool someDelta = false;  ///< also has a Dirac lobe, whose samples the pdf does not cover
};

const Case kCases[] = {
    {"lambertian", R"({"type": "lambertian", "albedo": 1})"},
    {"metal_r03", R"({"type": "metal", "albedo": 1, "roughness": 0.3})"},
    {"metal_r1", R"({"type": "metal", "albedo": 1, "roughness": 1})"},
    {"phong_5", R"({"type": "phong", "albedo": 1, "exponent": 5})"},
    {"phong_40", R"({"type": "phong", "albedo": 1, "exponent": 40})"},
    {"blinn_phong_5", R"({"type": "blinn_phong", "albedo": 1, "exponent": 5})"},
    {"blinn_phong_40", R"({"type": "blinn-phong", "albedo": 1, "exponent": 40})"},
    {"blend", R"({"type": "blend", "amount": 0.3, "a": {"type": "lambertian", "albedo": 1},
                  "b": {"type": "phong", "albedo": 1, "exponent": 20}})"},
    {"rough_conductor_03", R"({"type": "rough_conductor", "albedo": 1, "roughness": 0.3})"},
    {"rough_conductor_07", R"({"type": "rough_conductor", "albedo": 1, "roughness": 0.7})"},
    {"rough_conductor_aniso", R"({"type": "rough_conductor", "albedo": 1, "roughness": 0.5, "anisotropy": 0.8})"},
    {"rough_conductor_gold", R"({"type": "rough_conductor", "material": "gold", "roughness": 0.4})"},
    {"rough_plastic", R"({"type": "rough_plastic", "albedo": 1, "roughness": 0.4, "ior": 1.5})"},
    {"rough_plastic_smooth", R"({"type": "rough_plastic", "albedo": 0.5, "roughness": 0.25, "ior": 1.8})"},
    {"rough_plastic_nonlinear", R"({"type": "roughplastic", "diffuse_reflectance": [0.9, 0.5, 0.1], "alpha": 0.3,
                                    "int_ior": "bk7", "nonlinear": true})"},
    {"plastic", R"({"type": "plastic", "albedo": 1})", true},
    {"plastic_tinted", R"({"type": "plastic", "diffuse_reflectance": [0.2, 0.6, 0.9], "int_ior": 1.7,
                           "nonlinear": true})", true},
    {"rough_conductor_alpha_uv", R"({"type": "roughconductor", "material": "Cu", "alpha_u": 0.05, "alpha_v": 0.4})"},
    {"rough_conductor_beckmann", R"({"type": "roughconductor", "albedo": 1, "alpha": 0.2, "distribution": "beckmann"})"},
    {"rough_conductor_beckmann_aniso", R"({"type": "rough_conductor", "albedo": 1, "roughness": 0.6, "anisotropy": -0.7,
                                           "distribution": "Beckmann"})"},
    {"rough_plastic_beckmann", R"({"type": "roughplastic", "albedo": 0.8, "alpha": 0.15, "distribution": "beckmann"})"},
    {"rough_dielectric_beckmann", R"({"type": "roughdielectric", "alpha": 0.3, "int_ior": "bk7", "distribution": "beckmann"})"},
    {"rough_dielectric", R"({"type": "rough_dielectric", "ior": 1.5, "roughness": 0.4})"},
    {"rough_dielectric_water", R"({"type": "rough_dielectric", "ior": 1.33, "roughness": 0.35})"},
    {"rough_dielectric_alpha_uv", R"({"type": "roughdielectric", "int_ior": "bk7", "alpha_u": 0.05, "alpha_v": 0.4})"},
    {"rough_dielectric_rotated", R"({"type": "rough_dielectric", "ior": 1.5, "roughness": 0.5, "anisotropy": 0.7,
                                     "rotation": 0.15})"},
    {"oren_nayar_05", R"({"type": "diffuse", "color": 1, "roughness": 0.5})"},
    {"oren_nayar_1", R"({"type": "diffuse", "color": 1, "roughness": 1})"},
    {"add", R"({"type": "add", "a": {"type": "diffuse", "color": 0.4},
                "b": {"type": "phong", "color": 0.5, "exponent": 30, "distribution": "ggx"}})"},
    {"mix", R"({"type": "mix", "factor": 0.7, "a": {"type": "diffuse", "color": 1},
                "b": {"type": "rough conductor", "color": 1, "roughness": 0.4}})"},
    {"rough_conductor_rotated", R"({"type": "rough conductor", "color": 1, "roughness": 0.5,
                                    "anisotropy": -0.7, "rotation": 0.2})"},
    {"diffuse_transmission", R"({"type": "diffuse_transmission", "reflectance": 0.3, "transmittance": 0.7})"},
    {"diffuse_transmission_tinted", R"({"type": "diffusetransmission", "reflectance": [0.6, 0.2, 0.1],
                                        "transmittance": [0.1, 0.5, 0.3], "scale": 1.2})"},
    {"translucent", R"({"type": "translucent", "color": 1})"},
    // The principled BSDF: its defaults (diffuse at roughness 0.5 under a dielectric
    // specular), a metal, anisotropic glossy with a clearcoat, sheen and tints, rough and
    // glossy transmission. (Burley's retro-reflection reflects more than it receives at
    // grazing angles on a rough white surface, and the clearcoat adds to what is beneath
    // without dimming it, as in Burley's and Mitsuba's models: the white cases here are
    // smooth enough not to, and the coated one's base is 0.7.)
    {"principled_default", R"({"type": "principled", "base_color": 0.8})"},
    {"principled_metal", R"({"type": "principled", "base_color": [0.9, 0.6, 0.3], "metallic": 1, "roughness": 0.4})"},
    {"principled_coated", R"({"type": "principled", "base_color": 0.7, "roughness": 0.3, "anisotropic": 0.7,
                              "clearcoat": 1, "clearcoat_gloss": 0.6, "spec_tint": 0.5})"},
    {"principled_sheen", R"({"type": "principled", "base_color": [0.9, 0.3, 0.2], "roughness": 0.2, "sheen": 1,
                             "sheen_tint": 0.5, "specular": 0.8})"},
    {"principled_glass", R"({"type": "principled", "base_color": 1, "spec_trans": 1, "roughness": 0.5, "eta": 1.5})"},
    {"principled_half_glass", R"({"type": "principled", "base_color": 1, "spec_trans": 0.5, "roughness": 0.3,
                                  "metallic": 0.2, "eta": 1.33})"},
    // Mitsuba 3's separable masking-shadowing, on every material that reads `masking`.
    {"rough_conductor_separable", R"({"type": "rough_conductor", "color": 1, "alpha": 0.6, "distribution": "beckmann",
                                      "masking": "separable"})"},
    {"rough_dielectric_separable", R"({"type": "rough_dielectric", "ior": 1.5, "roughness": 0.5, "masking": "separable"})"},
    {"rough_plastic_separable", R"({"type": "rough_plastic", "albedo": 1, "alpha": 0.3, "masking": "separable"})"},
    {"principled_separable", R"({"type": "principled", "base_color": 0.8, "roughness": 0.6, "spec_trans": 0.5,
                                 "masking": "separable"})"},
    {"principled_mitsuba_clearcoat", R"({"type": "principled", "base_color": 0.6, "roughness": 0.4, "clearcoat": 1,
                                         "clearcoat_gloss": 0.5, "clearcoat_model": "mitsuba", "masking": "separable"})"},
    {"normal_mapped", R"({"type": "normal map", "normals": [0.6, 0.45, 0.9],
                          "nested": {"type": "rough_plastic", "albedo": 1, "roughness": 0.5}})"},
};
const float kIncidence[] = {5, 45, 80};  // degrees from the normal

Vec3f dirAt(float deg) { return Vec3f(std::sin(radians(deg)), 0, std::cos(radians(deg))); }

/// Chi-square of m's sampled directions for wo against m's pdf, over the whole sphere.
test::Chi2Result chi2Bsdf(const Material &m, const Vec3f &wo, int testCount) {
    SurfaceHit h;
    return test::chi2Directions(
        [&](PCG32 &rng) -> std::optional<Vec3f> {
            BSDFSample s;
            Vec2f u = rng.next2D();
            if (!m.sample(h, wo, u, rng.nextFloat(), s) || s.delta) return std::nullopt;
            return s.wi;
        },
        [&](const Vec3f &wi) { return double(m.pdf(h, wo, wi)); }, 400000, 20, 40, 0.01, testCount);
}

/// The pdf integrates to the probability that sample() returns a direction from a lobe
/// that is not a Dirac delta.
void expectIntegralIsAcceptance(const test::Chi2Result &r, const std::string &what) {
    double sigma = std::sqrt(r.accepted * (1 - r.accepted) / 400000);
    EXPECT_NEAR(r.integral, r.accepted, 5 * sigma + 3e-3) << what;
}

/// Two materials meant to be one lobe agree in eval and pdf at random pairs of directions,
/// and a third meant to differ does differ somewhere (by more than 0.05).
void expectSameLobe(const Material &a, const Material &b, const Material &other, const std::string &what,
                    bool transmits = false) {
    SurfaceHit h;
    PCG32 rng(4, 2);
    float differs = 0;
    for (int i = 0; i < 200; ++i) {
        Vec3f wo = warp::squareToCosineHemisphere(rng.next2D()), wi = warp::squareToCosineHemisphere(rng.next2D());
        if (transmits && i % 2) wi.z = -wi.z;  // (and from inside too)
        if (transmits && i % 4 >= 2) wo.z = -wo.z;
        float x = a.eval(h, wo, wi).g, y = b.eval(h, wo, wi).g;
        EXPECT_NEAR(x, y, 1e-4f * (1 + y)) << what;
        float pa = a.pdf(h, wo, wi), pb = b.pdf(h, wo, wi);
        EXPECT_NEAR(pa, pb, 1e-4f * (1 + pb)) << what;
        differs = std::max(differs, std::abs(other.eval(h, wo, wi).g - y));
    }
    EXPECT_GT(differs, 0.05f) << what;
}

class MaterialTest : public ::testing::TestWithParam<Case> {};

TEST_P(MaterialTest, SampleMatchesPdf) {
    MaterialPtr m = test::makeMaterial(GetParam().json);
    for (float deg : kIncidence) {
        auto r = chi2Bsdf(*m, dirAt(deg), int(std::size(kCases) * std::size(kIncidence)));
        EXPECT_TRUE(r.passed) << GetParam().name << " at " << deg << " deg: " << r.message;
        // The pdf integrates to the probability that sample() returns a direction
        // (1 minus what is absorbed below the surface), never above 1.
        EXPECT_LE(r.integral, 1.002) << GetParam().name << " at " << deg << " deg";
        expectIntegralIsAcceptance(r, std::string(GetParam().name) + " at " + std::to_string(deg) + " deg");
    }
}

TEST_P(MaterialTest, WeightIsEvalOverPdf) {
    MaterialPtr m = test::makeMaterial(GetParam().json);
    SurfaceHit h;
    PCG32 rng(11, 3);
    for (float deg : kIncidence) {
        Vec3f wo = dirAt(deg);
        for (int i = 0; i < 2000; ++i) {
            BSDFSample s;
            Vec2f u = rng.next2D();
            if (!m->sample(h, wo, u, rng.nextFloat(), s)) continue;
            if (s.delta) {
                ASSERT_TRUE(GetParam().someDelta);
                continue;
            }
            float pdf = m->pdf(h, wo, s.wi);
            Color3 f = m->eval(h, wo, s.wi);
            ASSERT_GT(pdf, 0);
            EXPECT_NEAR(s.pdf, pdf, 1e-3f * pdf);
            for (int c = 0; c < 3; ++c) EXPECT_NEAR(s.weight[c], f[c] / pdf, 1e-3f * (1 + s.weight[c]));
        }
    }
}

TEST_P(MaterialTest, WhiteMaterialConservesEnergy) {
    MaterialPtr m = test::makeMaterial(GetParam().json);
    SurfaceHit h;
    PCG32 rng(5, 8);
    for (float deg : kIncidence) {
        Vec3f wo = dirAt(deg);
        const int n = 100000;
        double sum = 0, sum2 = 0;
        for (int i = 0; i < n; ++i) {
            BSDFSample s;
            Vec2f u = rng.next2D();
            double w = m->sample(h, wo, u, rng.nextFloat(), s) ? s.weight.average() : 0;
            sum += w;
            sum2 += w * w;
        }
        double mean = sum / n, err = std::sqrt(std::max(0.0, sum2 / n - mean * mean) / n);
        EXPECT_LE(mean, 1 + 4 * err + 1e-6) << GetParam().name << " at " << deg;
    }
}

}  // namespace

INSTANTIATE_TEST_SUITE_P(All, MaterialTest, ::testing::ValuesIn(kCases),
                         [](const auto &info) { return std::string(info.param.name); });

// Path regularisation widens near-specular microfacet lobes (pbrt-v4's rule) and the
// widened materials still sample exactly what their pdf says.
TEST(Regularize, WidensNearSpecularLobesAndStillMatchesItsPdf) {
    EXPECT_FLOAT_EQ(Microfacet(0.02f, 0.02f).regularized().alphaX(), 0.1f);
    EXPECT_FLOAT_EQ(Microfacet(0.09f, 0.09f).regularized().alphaX(), 0.18f);
    EXPECT_FLOAT_EQ(Microfacet(0.2f, 0.1f).regularized().alphaX(), 0.3f);
    EXPECT_FLOAT_EQ(Microfacet(0.2f, 0.1f).regularized().alphaY(), 0.2f);
    EXPECT_FLOAT_EQ(Microfacet(0.5f, 0.5f).regularized().alphaX(), 0.5f);  // rough lobes stay
    EXPECT_FLOAT_EQ(Microfacet(0.09f, 0.09f).at(false).alphaX(), 0.09f);
    const char *cases[] = {R"({"type": "rough_plastic", "albedo": 0.5, "roughness": 0.25, "ior": 1.8})",
                           R"({"type": "rough_conductor", "albedo": 1, "roughness": 0.3})",
                           R"({"type": "rough_dielectric", "ior": 1.5, "roughness": 0.3})"};
    for (const char *json : cases) {
        MaterialPtr m = test::makeMaterial(json);
        Vec3f wo = dirAt(30), mirror(-wo.x, -wo.y, wo.z);
        SurfaceHit plain, reg;
        reg.regularize = true;
        // The peak of the lobe is lower once it is wider.
        EXPECT_LT(m->eval(reg, wo, mirror).average(), 0.5f * m->eval(plain, wo, mirror).average()) << json;
        auto r = test::chi2Directions(
            [&](PCG32 &rng) -> std::optional<Vec3f> {
                BSDFSample bs;
                Vec2f u = rng.next2D();
                if (!m->sample(reg, wo, u, rng.nextFloat(), bs)) return std::nullopt;
                return bs.wi;
            },
            [&](const Vec3f &wi) { return double(m->pdf(reg, wo, wi)); }, 400000, 20, 40, 0.01, 3);
        EXPECT_TRUE(r.passed) << json << ": " << r.message;
        expectIntegralIsAcceptance(r, json);
    }
}

TEST(Lambertian, ReflectsItsAlbedo) {
    MaterialPtr m = test::makeMaterial(R"({"type": "lambertian", "albedo": [0.2, 0.5, 0.8]})");
    SurfaceHit h;
    BSDFSample s;
    ASSERT_TRUE(m->sample(h, dirAt(30), {0.3f, 0.6f}, 0.5f, s));
    EXPECT_FLOAT_EQ(s.weight.g, 0.5f);
    EXPECT_NEAR(m->eval(h, dirAt(30), Vec3f(0, 0, 1)).b, 0.8f / kPi, 1e-6f);
    EXPECT_FALSE(m->sample(h, Vec3f(0, 0, -1), {0.3f, 0.6f}, 0.5f, s));  // one-sided; the integrator flips
}

TEST(Metal, ZeroRoughnessIsAMirror) {
    MaterialPtr m = test::makeMaterial(R"({"type": "metal", "albedo": 0.9, "roughness": 0})");
    SurfaceHit h;
    BSDFSample s;
    Vec3f wo = normalize(Vec3f(0.3f, -0.2f, 0.9f));
    ASSERT_TRUE(m->sample(h, wo, {0.1f, 0.2f}, 0.3f, s));
    EXPECT_TRUE(s.delta);
    EXPECT_NEAR(s.wi.x, -wo.x, 1e-6f);
    EXPECT_NEAR(s.wi.z, wo.z, 1e-6f);
    EXPECT_TRUE(m->isDeltaOnly());
    EXPECT_EQ(m->pdf(h, wo, s.wi), 0);
}

TEST(Dielectric, FresnelChoiceAndSnellsLaw) {
    MaterialPtr m = test::makeMaterial(R"({"type": "dielectric", "ior": 1.5})");
    SurfaceHit h;
    for (float deg : {0.0f, 30.0f, 60.0f, 85.0f}) {
        Vec3f wo = dirAt(deg);
        float F = fresnelDielectric(wo.z, 1.5f);
        PCG32 rng(1, 1);
        int refl = 0;
        const int n = 40000;
        for (int i = 0; i < n; ++i) {
            BSDFSample s;
            Vec2f u = rng.next2D();
            ASSERT_TRUE(m->sample(h, wo, u, rng.nextFloat(), s));
            ASSERT_TRUE(s.delta);
            if (s.wi.z > 0) {
                ++refl;
                EXPECT_NEAR(s.weight.r, 1, 1e-6f);
            } else {
                // Snell: sin(theta_t) = sin(theta_i) / 1.5, and radiance scales by 1/eta^2.
                float sinT = std::sqrt(s.wi.x * s.wi.x + s.wi.y * s.wi.y);
                EXPECT_NEAR(sinT, std::sin(radians(deg)) / 1.5f, 1e-5f);
                EXPECT_LT(s.wi.x * wo.x, 1e-6f);  // continues to the other side of the normal
                EXPECT_NEAR(s.weight.r, 1 / 2.25f, 1e-5f);
            }
        }
        double sigma = std::sqrt(F * (1 - F) / n) + 1e-9;
        EXPECT_NEAR(double(refl) / n, F, 5 * sigma + 1e-4) << deg;
    }
    // From inside beyond the critical angle: total internal reflection.
    Vec3f inside = Vec3f(std::sin(radians(50)), 0, -std::cos(radians(50)));
    BSDFSample s;
    ASSERT_TRUE(m->sample(h, inside, {0.5f, 0.5f}, 0.999f, s));
    EXPECT_LT(s.wi.z, 0);
    EXPECT_NEAR(s.wi.z, inside.z, 1e-6f);
}

TEST(Fresnel, KnownValues) {
    EXPECT_NEAR(fresnelDielectric(1, 1.5f), 0.04f, 1e-5f);
    EXPECT_NEAR(fresnelDielectric(0, 1.5f), 1, 1e-5f);
    EXPECT_NEAR(fresnelDielectric(-1, 1.5f), 0.04f, 1e-5f);
    EXPECT_EQ(fresnelDielectric(-std::cos(radians(60)), 1.5f), 1);  // TIR from inside
}

TEST(DiffuseLight, EmitsFromTheFrontOnly) {
    MaterialPtr m = test::makeMaterial(R"({"type": "diffuse_light", "emit": [1, 2, 3]})");
    SurfaceHit h;
    EXPECT_EQ(m->emitted(h, Vec3f(0, 0, 1)).g, 2);
    EXPECT_TRUE(m->emitted(h, Vec3f(0, 0, -1)).isBlack());
    EXPECT_TRUE(m->isEmissive());
    BSDFSample s;
    EXPECT_FALSE(m->sample(h, Vec3f(0, 0, 1), {0.5f, 0.5f}, 0.5f, s));
}

// The smooth conductor is a mirror weighted by the Fresnel reflectance: complex (gold's
// ((n - 1)^2 + k^2) / ((n + 1)^2 + k^2) at normal incidence, per channel) or Schlick's.
TEST(Conductor, MirrorWeightedByFresnel) {
    MaterialPtr gold = test::makeMaterial(R"({"type": "conductor", "material": "gold"})");
    SurfaceHit h;
    BSDFSample s;
    ASSERT_TRUE(gold->sample(h, Vec3f(0, 0, 1), {0.3f, 0.6f}, 0.5f, s));
    EXPECT_TRUE(s.delta);
    EXPECT_TRUE(gold->isDeltaOnly());
    const float eta[3] = {0.143f, 0.374f, 1.442f}, k[3] = {3.983f, 2.386f, 1.603f};
    for (int c = 0; c < 3; ++c)
        EXPECT_NEAR(s.weight[c], (sqr(eta[c] - 1) + sqr(k[c])) / (sqr(eta[c] + 1) + sqr(k[c])), 1e-4f) << c;
    // Mitsuba 3's names: chemical symbols, and "none", a perfect mirror (times the tint).
    MaterialPtr au = test::makeMaterial(R"({"type": "conductor", "material": "Au"})");
    BSDFSample sa;
    ASSERT_TRUE(au->sample(h, dirAt(50), {0.3f, 0.6f}, 0.5f, sa));
    ASSERT_TRUE(gold->sample(h, dirAt(50), {0.3f, 0.6f}, 0.5f, s));
    for (int c = 0; c < 3; ++c) EXPECT_EQ(sa.weight[c], s.weight[c]);
    MaterialPtr none = test::makeMaterial(R"({"type": "roughconductor", "material": "none", "alpha": 0.0001,
                                              "specular_reflectance": [1, 0.5, 0.25]})");
    ASSERT_TRUE(none->sample(h, dirAt(70), {0.3f, 0.6f}, 0.5f, sa));
    EXPECT_NEAR(sa.weight.r, 1, 1e-3f);
    EXPECT_NEAR(sa.weight.g, 0.5f, 1e-3f);
    EXPECT_NEAR(sa.weight.b, 0.25f, 1e-3f);
    EXPECT_THROW(test::makeMaterial(R"({"type": "conductor", "material": "Ay"})"), SceneError);
    MaterialPtr schlick = test::makeMaterial(R"({"type": "conductor", "albedo": [0.2, 0.5, 0.8]})");
    Vec3f wo = dirAt(60);
    ASSERT_TRUE(schlick->sample(h, wo, {0.3f, 0.6f}, 0.5f, s));
    test::expectNear(s.wi, Vec3f(-wo.x, -wo.y, wo.z));
    float w = std::pow(1 - wo.z, 5.0f);
    EXPECT_NEAR(s.weight.g, 0.5f + 0.5f * w, 1e-5f);
    EXPECT_FALSE(schlick->sample(h, Vec3f(0, 0, -1), {0.3f, 0.6f}, 0.5f, s));  // the integrator flips
    EXPECT_EQ(schlick->pdf(h, wo, s.wi), 0);
}

// A thin pane reflects 2R / (1 + R) (R of one interface) from either side and passes the
// rest straight through, losing nothing.
TEST(ThinDielectric, ReflectsTheSumOfItsInternalReflections) {
    MaterialPtr m = test::makeMaterial(R"({"type": "thin dielectric", "ior": 1.5})");
    SurfaceHit h;
    EXPECT_FALSE(m->twoSided());
    for (float deg : {0.0f, 45.0f, 80.0f})
        for (float side : {1.0f, -1.0f}) {
            Vec3f wo = dirAt(deg) * Vec3f(1, 1, side);
            float R = fresnelDielectric(std::cos(radians(deg)), 1.5f), expect = 2 * R / (1 + R);
            if (deg == 0) {
                EXPECT_NEAR(expect, 0.0769f, 1e-4f);  // glass head-on: 7.7%, not one interface's 4%
            }
            PCG32 rng(2, 7);
            int refl = 0;
            const int n = 40000;
            for (int i = 0; i < n; ++i) {
                BSDFSample s;
                ASSERT_TRUE(m->sample(h, wo, rng.next2D(), rng.nextFloat(), s));
                ASSERT_TRUE(s.delta);
                EXPECT_EQ(s.weight.g, 1);
                if (s.wi.z * wo.z > 0) {
                    ++refl;
                    test::expectNear(s.wi, Vec3f(-wo.x, -wo.y, wo.z), 1e-6f);
                } else {
                    test::expectNear(s.wi, -wo, 1e-6f);  // undeviated
                }
            }
            double sigma = std::sqrt(expect * (1 - expect) / n);
            EXPECT_NEAR(double(refl) / n, expect, 5 * sigma) << deg << " " << side;
        }
}

// "two sided" leaves reflective materials as they are and makes a light emit from the back;
// transmissive materials are refused.
TEST(TwoSided, WrapsReflectorsAndLightsOnly) {
    MaterialPtr lamb = test::makeMaterial(R"({"type": "two sided", "nested": {"type": "lambertian", "albedo": 0.5}})");
    SurfaceHit h;
    Vec3f wo = dirAt(30), wi = normalize(Vec3f(-0.2f, 0.4f, 0.8f));
    EXPECT_NEAR(lamb->eval(h, wo, wi).r, 0.5f * wi.z / kPi, 1e-6f);
    EXPECT_NEAR(lamb->pdf(h, wo, wi), wi.z / kPi, 1e-6f);
    EXPECT_TRUE(lamb->twoSided());
    MaterialPtr light = test::makeMaterial(R"({"type": "twosided", "nested": {"type": "diffuse_light", "emit": [1, 2, 3]}})");
    EXPECT_TRUE(light->isEmissive());
    EXPECT_EQ(light->emitted(h, Vec3f(0, 0, 1)).g, 2);
    EXPECT_EQ(light->emitted(h, normalize(Vec3f(0.3f, 0, -1))).b, 3);
    EXPECT_EQ(light->emittedAverage().r, 2);  // the light's power counts both sides
    EXPECT_THROW(test::makeMaterial(R"({"type": "two sided", "nested": {"type": "dielectric"}})"), SceneError);
    EXPECT_THROW(test::makeMaterial(R"({"type": "two sided"})"), SceneError);
}

// Oren-Nayar in Fujii's form: roughness 0 is Lambert's, the value is reciprocal, and a
// white surface at roughness 1 seen head-on (s = 0 for every wi) reflects pi A =
// pi / (pi + pi / 2 - 2 / 3) = 0.77659.
TEST(OrenNayar, SmoothIsLambertAndRoughIsReciprocalAndDarkerHeadOn) {
    MaterialPtr lambert = test::makeMaterial(R"({"type": "lambertian", "albedo": 0.6})");
    MaterialPtr smooth = test::makeMaterial(R"({"type": "diffuse", "color": 0.6, "roughness": 0})");
    MaterialPtr rough = test::makeMaterial(R"({"type": "diffuse", "color": 1, "roughness": 1})");
    SurfaceHit h;
    PCG32 rng(3, 4);
    for (int i = 0; i < 200; ++i) {
        Vec3f wo = warp::squareToCosineHemisphere(rng.next2D()), wi = warp::squareToCosineHemisphere(rng.next2D());
        EXPECT_EQ(smooth->eval(h, wo, wi).g, lambert->eval(h, wo, wi).g);
        // f cos_i / cos_i is symmetric in wo and wi.
        EXPECT_NEAR(rough->eval(h, wo, wi).r / wi.z, rough->eval(h, wi, wo).r / wo.z, 1e-5f);
    }
    double sum = 0;
    const int n = 1000;
    for (int i = 0; i < n; ++i) {
        BSDFSample s;
        if (rough->sample(h, Vec3f(0, 0, 1), rng.next2D(), rng.nextFloat(), s)) sum += s.weight.r;
    }
    EXPECT_NEAR(sum / n, 0.77659, 1e-4);
    // A rough surface scatters more back toward the light, and less forward, than Lambert's.
    Vec3f wo = dirAt(70), wi = Vec3f(-wo.x, 0, wo.z);
    EXPECT_LT(rough->eval(h, wo, wi).r, lambert->eval(h, wo, wi).r / 0.6f);
    EXPECT_GT(rough->eval(h, wo, wo).r, lambert->eval(h, wo, wo).r / 0.6f);
}

// `add` (Blender's Add Shader) sums its two materials; a specular half sampled half the
// time carries twice its weight.
TEST(Add, SumsBothMaterials) {
    MaterialPtr a = test::makeMaterial(R"({"type": "diffuse", "color": 0.3})");
    MaterialPtr b = test::makeMaterial(R"({"type": "phong", "color": 0.4, "exponent": 8})");
    MaterialPtr sum = test::makeMaterial(R"({"type": "add", "a": {"type": "diffuse", "color": 0.3},
                                             "b": {"type": "phong", "color": 0.4, "exponent": 8}})");
    SurfaceHit h;
    Vec3f wo = dirAt(30), wi = normalize(Vec3f(-0.4f, 0.1f, 0.8f));
    EXPECT_NEAR(sum->eval(h, wo, wi).r, a->eval(h, wo, wi).r + b->eval(h, wo, wi).r, 1e-6f);
    EXPECT_NEAR(sum->pdf(h, wo, wi), 0.5f * (a->pdf(h, wo, wi) + b->pdf(h, wo, wi)), 1e-6f);
    MaterialPtr coat = test::makeMaterial(R"({"type": "add", "a": {"type": "diffuse", "color": 0.5},
                                              "b": {"type": "conductor", "color": 0.25}})");
    BSDFSample s;
    ASSERT_TRUE(coat->sample(h, Vec3f(0, 0, 1), {0.3f, 0.3f}, 0.25f, s));  // uc < 0.5: b
    EXPECT_TRUE(s.delta);
    EXPECT_NEAR(s.weight.r, 2 * 0.25f, 1e-6f);
    EXPECT_NEAR(s.pdf, 0.5f, 1e-6f);
    EXPECT_FALSE(coat->isDeltaOnly());
}

// Blender's anisotropy sign and rotation: a quarter turn of a lobe stretched along the
// tangent is the lobe stretched along the bitangent.
TEST(RoughConductor, QuarterTurnSwapsTheAnisotropy) {
    MaterialPtr turned = test::makeMaterial(R"({"type": "rough conductor", "color": 0.9, "roughness": 0.5,
                                                "anisotropy": 0.6, "rotation": 0.25})");
    MaterialPtr negative = test::makeMaterial(R"({"type": "rough conductor", "color": 0.9, "roughness": 0.5,
                                                  "anisotropy": -0.6})");
    MaterialPtr plain = test::makeMaterial(R"({"type": "rough conductor", "color": 0.9, "roughness": 0.5,
                                               "anisotropy": 0.6})");
    expectSameLobe(*turned, *negative, *plain, "a quarter turn");  // and the two stretches do differ
    EXPECT_THROW(test::makeMaterial(R"({"type": "rough conductor", "anisotropy": 1.5})"), SceneError);
}

// Mitsuba 3's anisotropic alphas: alpha_u along the tangent dp/du, alpha_v along the bitangent,
// the same lobe as musa's anisotropy that stretches it as far.
TEST(RoughConductor, MitsubasAlphaUAndVAreTheLobesTwoAlphas) {
    // anisotropy 0.5: alpha / k along u and alpha k along v with k = sqrt(1 - 0.45).
    float a = 0.2f, k = std::sqrt(0.55f);
    MaterialPtr uv = test::makeMaterial(R"({"type": "roughconductor", "albedo": 1, "alpha_u": )" + std::to_string(a / k) +
                                        R"(, "alpha_v": )" + std::to_string(a * k) + "}");
    MaterialPtr aniso = test::makeMaterial(R"({"type": "roughconductor", "albedo": 1, "alpha": 0.2, "anisotropy": 0.5})");
    MaterialPtr swapped = test::makeMaterial(R"({"type": "roughconductor", "albedo": 1, "alpha_v": )" + std::to_string(a / k) +
                                             R"(, "alpha_u": )" + std::to_string(a * k) + "}");
    expectSameLobe(*uv, *aniso, *swapped, "alpha_u, alpha_v");
    EXPECT_THROW(test::makeMaterial(R"({"type": "roughconductor", "alpha_u": 0.1, "anisotropy": 0.3})"), SceneError);
    EXPECT_THROW(test::makeMaterial(R"({"type": "roughconductor", "alpha_v": 0.1, "alpha": 0.3})"), SceneError);
    // Mitsuba's and pbrt's diffuse `reflectance` is the lambertian's albedo.
    MaterialPtr d = test::makeMaterial(R"({"type": "diffuse", "reflectance": [0.1, 0.2, 0.3]})");
    EXPECT_NEAR(d->eval(SurfaceHit(), Vec3f(0, 0, 1), Vec3f(0, 0, 1)).b, 0.3f / kPi, 1e-6f);
}

// Both microfacet distributions: D is normalised (the projected area of the microfacets is
// the macro surface's, from any direction: Smith's Lambda matches D), and the inverse error
// function that Beckmann sampling uses inverts std::erf.
TEST(Microfacet, DistributionsAreNormalisedAndLambdaMatchesThem) {
    for (float x : {-0.999999f, -0.9f, -0.3f, 0.0f, 0.01f, 0.5f, 0.97f, 0.99999f})
        EXPECT_NEAR(std::erf(erfInv(x)), x, 2e-6f) << x;
    for (MicrofacetKind kind : {MicrofacetKind::GGX, MicrofacetKind::Beckmann})
        for (auto [ax, ay] : {std::pair{0.3f, 0.3f}, std::pair{0.6f, 0.15f}}) {
            Microfacet d(ax, ay, kind);
            // Midpoints over (cos theta, phi), finer near the normal where D peaks.
            const int n = 1200;
            auto integrate = [&](auto f) {
                double sum = 0;
                for (int a = 0; a < n; ++a)
                    for (int b = 0; b < n; ++b) {
                        double t = (a + 0.5) / n, z = 1 - t * t, phi = 2 * kPi * (b + 0.5) / n;  // dz = 2t dt
                        double r = std::sqrt(std::max(0.0, 1 - z * z));
                        Vec3f m(float(r * std::cos(phi)), float(r * std::sin(phi)), float(z));
                        sum += f(m) * 2 * t;
                    }
                return sum * 2 * kPi / (double(n) * n);
            };
            std::string what = std::string(kind == MicrofacetKind::GGX ? "ggx" : "beckmann") + " " +
                               std::to_string(ax) + "x" + std::to_string(ay);
            EXPECT_NEAR(integrate([&](const Vec3f &m) { return d.D(m) * m.z; }), 1, 2e-3) << what;
            for (Vec3f wo : {Vec3f(0, 0, 1), normalize(Vec3f(0.8f, 0.1f, 0.6f)), normalize(Vec3f(-0.3f, 0.9f, 0.2f))}) {
                double projected = integrate([&](const Vec3f &m) { return std::max(0.0f, dot(wo, m)) * d.D(m); });
                EXPECT_NEAR(projected, wo.z * (1 + d.Lambda(wo)), 3e-3) << what << " wo.z " << wo.z;
            }
        }
}

// `masking`: separable masking-shadowing is G1(wo) G1(wi) (Mitsuba 3's), the default the
// height-correlated 1 / (1 + Lambda(wo) + Lambda(wi)); they differ most at grazing angles,
// where the separable one is darker, and agree toward the normal. An unknown value is an
// error that names the two.
TEST(Microfacet, SeparableMaskingIsTheProductOfTheTwoMaskings) {
    for (MicrofacetKind kind : {MicrofacetKind::GGX, MicrofacetKind::Beckmann}) {
        Microfacet hc(0.6f, 0.6f, kind), sep(0.6f, 0.6f, kind, Masking::Separable);
        Vec3f wo = dirAt(80), wi = normalize(Vec3f(-0.9f, 0.1f, 0.2f));
        EXPECT_NEAR(sep.G(wo, wi), sep.G1(wo) * sep.G1(wi), 1e-6f);
        EXPECT_NEAR(hc.G(wo, wi), 1 / (1 + hc.Lambda(wo) + hc.Lambda(wi)), 1e-6f);
        EXPECT_LT(sep.G(wo, wi), 0.95f * hc.G(wo, wi));
        EXPECT_NEAR(sep.G(dirAt(5), dirAt(5)), hc.G(dirAt(5), dirAt(5)), 1e-4f);
        EXPECT_EQ(sep.regularized().masking(), Masking::Separable);
    }
    MaterialPtr a = test::makeMaterial(R"({"type": "rough_conductor", "color": 1, "alpha": 0.6, "masking": "separable"})");
    MaterialPtr b = test::makeMaterial(R"({"type": "rough_conductor", "color": 1, "alpha": 0.6})");
    SurfaceHit h;
    Vec3f wo = dirAt(80), wi = normalize(Vec3f(-0.9f, 0.1f, 0.3f));
    Microfacet hc(0.6f, 0.6f), sep(0.6f, 0.6f, MicrofacetKind::GGX, Masking::Separable);
    EXPECT_NEAR(a->eval(h, wo, wi).g / b->eval(h, wo, wi).g, sep.G(wo, wi) / hc.G(wo, wi), 1e-4f);
    try {
        test::makeMaterial(R"({"type": "rough_plastic", "masking": "seperable"})");
        ADD_FAILURE() << "an unknown masking was accepted";
    } catch (const SceneError &e) {
        EXPECT_NE(std::string(e.what()).find("separable"), std::string::npos) << e.what();
    }
}

// Every microfacet material reads `alpha` (Mitsuba's, pbrt's) as roughness squared, the same
// lobe as `roughness` (Blender's, darts'), and a different one from `roughness` of that value.
TEST(Microfacet, AlphaIsRoughnessSquared) {
    for (const char *type : {"rough_plastic", "rough_conductor", "rough_dielectric"}) {
        std::string base = std::string(R"({"type": ")") + type + R"(", )";
        MaterialPtr alpha = test::makeMaterial(base + R"("alpha": 0.09})");
        MaterialPtr rough = test::makeMaterial(base + R"("roughness": 0.3})");
        MaterialPtr other = test::makeMaterial(base + R"("roughness": 0.09})");
        expectSameLobe(*alpha, *rough, *other, type);
    }
}

// The exporter's glass: reflection tinted by `reflectance`, refraction by `transmittance`.
TEST(Dielectric, ReflectanceAndTransmittanceTintTheirOwnLobes) {
    for (const char *type : {"dielectric", "thin dielectric"}) {
        MaterialPtr m = test::makeMaterial(std::string(R"({"type": ")") + type +
                                           R"(", "ior": 1.5, "reflectance": [1, 0, 0], "transmittance": [0, 0, 1]})");
        SurfaceHit h;
        BSDFSample s;
        ASSERT_TRUE(m->sample(h, dirAt(10), {0, 0}, 0.001f, s)) << type;  // uc < F: reflection
        EXPECT_GT(s.wi.z, 0);
        EXPECT_EQ(s.weight.r, 1) << type;
        EXPECT_EQ(s.weight.b, 0) << type;
        ASSERT_TRUE(m->sample(h, dirAt(10), {0, 0}, 0.999f, s)) << type;  // transmission
        EXPECT_LT(s.wi.z, 0);
        EXPECT_EQ(s.weight.r, 0) << type;
        EXPECT_GT(s.weight.b, 0.4f) << type;
    }
    MaterialPtr rough = test::makeMaterial(R"({"type": "rough dielectric", "ior": 1.5, "roughness": 0.3,
                                               "reflectance": [1, 0, 0], "transmittance": [0, 0, 1]})");
    SurfaceHit h;
    Vec3f wo = dirAt(20);
    Color3 r = rough->eval(h, wo, Vec3f(-wo.x, 0, wo.z)), t = rough->eval(h, wo, Vec3f(-wo.x, 0, -wo.z));
    EXPECT_GT(r.r, 0);
    EXPECT_EQ(r.b, 0);
    EXPECT_GT(t.b, 0);
    EXPECT_EQ(t.r, 0);
}

// darts' `transparent`: a pass-through surface tinted by its colour; with no colour (or
// white) it is a bare boundary.
TEST(Transparent, PassesLightThroughTinted) {
    MaterialPtr bare = test::makeMaterial(R"({"type": "transparent"})");
    MaterialPtr white = test::makeMaterial(R"({"type": "transparent", "color": 1})");
    MaterialPtr red = test::makeMaterial(R"({"type": "transparent", "color": [0.8, 0.1, 0.1]})");
    EXPECT_EQ(bare.get(), white.get());
    SurfaceHit h;
    for (const MaterialPtr &m : {bare, red}) {
        EXPECT_TRUE(m->isInterface());
        EXPECT_TRUE(m->isDeltaOnly());
        BSDFSample s;  // (sampled only inside a blend: straight on, tinted)
        ASSERT_TRUE(m->sample(h, dirAt(10), {0.5f, 0.5f}, 0.5f, s));
        EXPECT_TRUE(s.delta);
        test::expectNear(s.wi, -dirAt(10));
        EXPECT_EQ(s.weight.r, m->transparency(h).r);
    }
    // Wrappers keep it a pass-through surface.
    EXPECT_TRUE(test::makeMaterial(R"({"type": "two sided", "both sides": {"type": "transparent", "color": 0.5}})")
                    ->isInterface());
    EXPECT_EQ(bare->transparency(h).g, 1);
    EXPECT_NEAR(red->transparency(h).r, 0.8f, 1e-6f);
    EXPECT_NEAR(red->transparency(h).g, 0.1f, 1e-6f);
}

// The exporter's spellings: `emission` with `color`, `two sided` with `both sides`, `mix`
// with `factor`.
TEST(ExporterNames, EmissionTwoSidedAndMix) {
    MaterialPtr lamp = test::makeMaterial(R"({"type": "two sided", "both sides": {"type": "emission", "color": [4, 5, 6]}})");
    SurfaceHit h;
    EXPECT_TRUE(lamp->isEmissive());
    EXPECT_EQ(lamp->emitted(h, Vec3f(0, 0, -1)).g, 5);
    MaterialPtr mix = test::makeMaterial(R"({"type": "mix", "factor": 1,
        "a": {"type": "diffuse", "color": 0.1}, "b": {"type": "diffuse", "color": 0.9}})");
    BSDFSample s;
    ASSERT_TRUE(mix->sample(h, dirAt(20), {0.4f, 0.4f}, 0.2f, s));
    EXPECT_NEAR(s.weight.r, 0.9f, 1e-5f);
}

TEST(Blend, AmountPicksB) {
    MaterialPtr m = test::makeMaterial(R"({"type": "blend", "amount": 1,
        "a": {"type": "lambertian", "albedo": 0.1}, "b": {"type": "lambertian", "albedo": 0.9}})");
    SurfaceHit h;
    BSDFSample s;
    ASSERT_TRUE(m->sample(h, dirAt(20), {0.4f, 0.4f}, 0.2f, s));
    EXPECT_NEAR(s.weight.r, 0.9f, 1e-5f);
}

TEST(RoughDielectric, SampleMatchesPdfFromInside) {
    for (const char *json : {R"({"type": "rough_dielectric", "ior": 1.5, "roughness": 0.4})",
                             R"({"type": "rough_dielectric", "ior": 1.5, "alpha_u": 0.3, "alpha_v": 0.08})"}) {
        MaterialPtr m = test::makeMaterial(json);
        for (float deg : {20.0f, 55.0f}) {  // below and beyond the critical angle (41.8 degrees)
            auto r = chi2Bsdf(*m, Vec3f(std::sin(radians(deg)), 0, -std::cos(radians(deg))), 4);
            EXPECT_TRUE(r.passed) << json << " " << deg << ": " << r.message;
            expectIntegralIsAcceptance(r, std::string(json) + " from inside at " + std::to_string(deg));
        }
    }
}

// Anisotropic rough glass takes rough_conductor's conventions, reflected and refracted
// alike: a quarter turn of a lobe stretched along the tangent is the one stretched along
// the bitangent, and Mitsuba 3's alpha_u and alpha_v are the lobe's two alphas.
TEST(RoughDielectric, AnisotropyIsTheConductorsBothWays) {
    auto glass = [](const std::string &keys) {
        return test::makeMaterial(R"({"type": "rough_dielectric", "ior": 1.5, )" + keys + "}");
    };
    expectSameLobe(*glass(R"("roughness": 0.5, "anisotropy": 0.6, "rotation": 0.25)"),
                   *glass(R"("roughness": 0.5, "anisotropy": -0.6)"), *glass(R"("roughness": 0.5, "anisotropy": 0.6)"),
                   "a quarter turn", true);
    float a = 0.2f, k = std::sqrt(0.55f);  // anisotropy 0.5: alpha / k along u, alpha k along v
    expectSameLobe(*glass(R"("alpha_u": )" + std::to_string(a / k) + R"(, "alpha_v": )" + std::to_string(a * k)),
                   *glass(R"("alpha": 0.2, "anisotropy": 0.5)"),
                   *glass(R"("alpha_v": )" + std::to_string(a / k) + R"(, "alpha_u": )" + std::to_string(a * k)),
                   "alpha_u, alpha_v", true);
    EXPECT_THROW(glass(R"("alpha_u": 0.1, "roughness": 0.3)"), SceneError);
    EXPECT_THROW(glass(R"("anisotropy": -1.5)"), SceneError);
}

TEST(RoughDielectric, TransmitsAndReflects) {
    MaterialPtr m = test::makeMaterial(R"({"type": "rough_dielectric", "ior": 1.5, "roughness": 0.2})");
    SurfaceHit h;
    PCG32 rng(2, 2);
    int down = 0, n = 20000;
    for (int i = 0; i < n; ++i) {
        BSDFSample s;
        Vec2f u = rng.next2D();
        if (m->sample(h, Vec3f(0, 0, 1), u, rng.nextFloat(), s) && s.wi.z < 0) ++down;
    }
    EXPECT_NEAR(double(down) / n, 0.96, 0.01);  // about 4 % is reflected at normal incidence
}

// Diffuse transmission: the cosine-weighted integral of f over the viewer's hemisphere is
// the reflectance, over the other the transmittance (Monte Carlo over the sphere); Blender's
// translucent reflects nothing.
TEST(DiffuseTransmission, ReflectsAndTransmitsItsColours) {
    MaterialPtr m = test::makeMaterial(R"({"type": "diffuse_transmission", "reflectance": [0.2, 0.3, 0.4],
                                           "transmittance": [0.6, 0.5, 0.1]})");
    MaterialPtr t = test::makeMaterial(R"({"type": "translucent", "color": 0.7})");
    SurfaceHit h;
    PCG32 rng(9, 4);
    const int n = 200000;
    Color3 up(0), down(0), tUp(0), tDown(0);
    Vec3f wo = dirAt(30);
    for (int i = 0; i < n; ++i) {
        Vec3f wi = warp::squareToUniformSphere(rng.next2D());
        float w = 4 * kPi / n;
        (wi.z > 0 ? up : down) += m->eval(h, wo, wi) * w;
        (wi.z > 0 ? tUp : tDown) += t->eval(h, wo, wi) * w;
    }
    EXPECT_NEAR(up.r, 0.2f, 0.005f);
    EXPECT_NEAR(up.b, 0.4f, 0.005f);
    EXPECT_NEAR(down.r, 0.6f, 0.005f);
    EXPECT_NEAR(down.b, 0.1f, 0.005f);
    EXPECT_EQ(tUp.g, 0.0f);
    EXPECT_NEAR(tDown.g, 0.7f, 0.005f);
}

// A sheet under a uniform sky of radiance 1 sends the viewer R + T: every path tracer
// agrees, and BSDF sampling, whose side is chosen by the colours' share, has no noise.
TEST(DiffuseTransmission, SheetUnderAUniformSkyShowsReflectanceAndTransmittance) {
    for (const char *integrator : {"path_tracer_mats", "path_tracer_nee", "path_tracer_mis"}) {
        auto scene = loadSceneFromString(std::string(R"({"camera": {"resolution": [8, 8], "vfov": 30},
            "sampler": {"type": "independent", "samples": 64},
            "integrator": {"type": ")") + integrator + R"(", "max_bounces": 1},
            "background": 1,
            "surfaces": [{"type": "quad", "size": 10, "transform": {"translate": [0, 0, -3]},
                          "material": {"type": "diffuse_transmission", "reflectance": 0.3, "transmittance": 0.6}}]})",
                                         "test.json", {false});
        RenderSettings o;
        o.quiet = true;
        RenderStats st;
        Image img = render(scene, o, st);
        double mean = 0, sq = 0;
        for (int y = 0; y < 8; ++y)
            for (int x = 0; x < 8; ++x) {
                mean += img.at(x, y).g / 64.0;
                sq += double(img.at(x, y).g) * img.at(x, y).g / 64.0;
            }
        if (std::string(integrator) == "path_tracer_mats") {
            for (int y = 0; y < 8; ++y)
                for (int x = 0; x < 8; ++x) EXPECT_NEAR(img.at(x, y).g, 0.9f, 1e-5f) << x << "," << y;
        }
        // The pixels are independent estimates: the mean's standard error from their spread.
        double stderrOfMean = std::sqrt(std::max(0.0, sq - mean * mean) / 63);
        EXPECT_NEAR(mean, 0.9, 5 * stderrOfMean + 1e-5) << integrator << ", standard error " << stderrOfMean;
    }
}

// Mitsuba 3's principled, from inside a transmissive surface: its reflection and its
// refraction are both weighted by the glass part, (1 - metallic) spec_trans, so half the
// spec_trans halves both (from outside, the glass's reflection keeps its full Fresnel).
// The values at these directions were checked against Mitsuba 3's own eval.
TEST(Principled, FromInsideTheGlassPartWeighsReflectionAndRefraction) {
    MaterialPtr full = test::makeMaterial(R"({"type": "principled", "base_color": 1, "roughness": 0.3, "spec_trans": 1})");
    MaterialPtr half = test::makeMaterial(R"({"type": "principled", "base_color": 1, "roughness": 0.3, "spec_trans": 0.5})");
    SurfaceHit h;
    const Vec3f wo = normalize(Vec3f(0.3f, 0.1f, -0.9f));
    const Vec3f reflected = normalize(Vec3f(-0.28f, -0.12f, -0.92f)), refracted = normalize(Vec3f(-0.2f, 0.05f, 0.95f));
    for (const Vec3f &wi : {reflected, refracted}) {
        const float a = full->eval(h, wo, wi).g, b = half->eval(h, wo, wi).g;
        ASSERT_GT(a, 0);
        EXPECT_NEAR(b / a, 0.5f, 1e-5f);
    }
    // The reflection from inside: F of the dielectric from inside times D G / (4 |cos_o|).
    Microfacet d(0.09f, 0.09f);
    const Vec3f o = -wo, i = -reflected, m = normalize(o + i);
    const float expect = fresnelDielectric(dot(o, m), 1 / 1.5f) * d.D(m) * d.G(o, i) / (4 * o.z);
    EXPECT_NEAR(full->eval(h, wo, reflected).g, expect, 1e-4f * expect);
    // From outside the glass's reflection does not depend on spec_trans (only the diffuse does,
    // and a black base has none).
    MaterialPtr fullBlack = test::makeMaterial(R"({"type": "principled", "base_color": 0, "roughness": 0.3, "spec_trans": 1})");
    MaterialPtr halfBlack = test::makeMaterial(R"({"type": "principled", "base_color": 0, "roughness": 0.3, "spec_trans": 0.5})");
    EXPECT_NEAR(halfBlack->eval(h, -wo, -reflected).g, fullBlack->eval(h, -wo, -reflected).g, 1e-6f);
}

// Mitsuba 3's clearcoat ("clearcoat_model": "mitsuba") is Disney's lobe without the
// microfacet denominator: 4 cos_o cos_i times it (values checked against Mitsuba's eval).
TEST(Principled, MitsubasClearcoatLeavesOutTheMicrofacetDenominator) {
    const char *coat = R"({"type": "principled", "base_color": 0, "roughness": 0.6, "clearcoat": 1, "clearcoat_gloss": 0.8)";
    MaterialPtr disney = test::makeMaterial(std::string(coat) + "}");
    MaterialPtr mitsuba = test::makeMaterial(std::string(coat) + R"(, "clearcoat_model": "mitsuba"})");
    MaterialPtr none = test::makeMaterial(R"({"type": "principled", "base_color": 0, "roughness": 0.6})");
    SurfaceHit h;
    const Vec3f pairs[][2] = {{{0.3f, 0.1f, 0.9f}, {-0.3f, -0.1f, 0.9f}}, {{0.9f, 0, 0.3f}, {-0.85f, 0, 0.4f}}};
    for (const auto &pair : pairs) {
        const Vec3f wo = normalize(pair[0]), wi = normalize(pair[1]);
        const float base = none->eval(h, wo, wi).g;
        const float d = disney->eval(h, wo, wi).g - base, m = mitsuba->eval(h, wo, wi).g - base;
        ASSERT_GT(d, 0);
        EXPECT_NEAR(m / d, 4 * wo.z * wi.z, 1e-3f * 4 * wo.z * wi.z);
    }
    EXPECT_THROW(test::makeMaterial(R"({"type": "principled", "clearcoat_model": "pbrt"})"), SceneError);
}
