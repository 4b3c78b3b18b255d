// Directional (cone) emitters and the point, spot and sun lights.
#include <gtest/gtest.h>
#include "lights/light.h"
#include "render/renderer.h"
#include "tests/helpers.h"

using namespace musa;

namespace {

Image renderText(const std::string &text) { return test::renderScene(text, "d.json"); }

std::string lampScene(const std::string &lampMaterial, const std::string &integrator = "path_tracer_mis") {
    return R"({"camera": {"transform": {"from": [0, 2, 4], "at": [0, 0.5, 0]}, "resolution": [24, 24]},
        "sampler": {"type": "independent", "samples": 8},
        "integrator": {"type": ")" + integrator + R"(", "max_bounces": 4},
        "surfaces": [{"type": "quad", "size": 6, "transform": {"rotate": [-90, 1, 0, 0]},
                      "material": {"type": "lambertian", "albedo": 0.6}},
                     {"type": "sphere", "radius": 0.5, "transform": {"translate": [0.3, 0.5, 0]},
                      "material": {"type": "lambertian", "albedo": 0.6}},
                     {"type": "quad", "size": 1, "transform": [{"rotate": [90, 1, 0, 0]}, {"translate": [0, 2.5, 0]}],
                      "material": )" + lampMaterial + R"(}]})";
}

/// Irradiance at p with normal n from a light, by light sampling (no occlusion).
double irradiance(const Light &light, Vec3f p, Vec3f n, int samples = 200000) {
    PCG32 rng(7, 7);
    double sum = 0;
    for (int i = 0; i < samples; ++i) {
        LightSample s;
        Vec2f u = rng.next2D();
        if (!light.sample(p, u, rng.nextFloat(), s)) continue;
        float c = dot(s.wi, n);
        if (c > 0) sum += s.L.average() * c / s.pdf;
    }
    return sum / samples;
}

LoadedScene sceneWith(const std::string &surfaces) {
    return loadSceneFromString(R"({"camera": {}, "integrator": {"type": "path_tracer_mis"}, "surfaces": [)" + surfaces +
                                   "]}",
                               "l.json", {false});
}

}  // namespace

TEST(DirectionalLight, NinetyDegreeConeIsADiffuseLight) {
    for (const char *integ : {"path_tracer_mis", "path_tracer_nee", "path_tracer_mats"}) {
        Image a = renderText(lampScene(R"({"type": "diffuse_light", "emit": 5})", integ));
        Image b = renderText(lampScene(R"({"type": "directional_light", "emit": 5, "angle": 90})", integ));
        // The same emission, the same light power, the same random numbers: the same image.
        for (size_t i = 0; i < a.pixels().size(); ++i) {
            ASSERT_NEAR(a.pixels()[i].r, b.pixels()[i].r, 1e-5f * (1 + a.pixels()[i].r)) << integ << " pixel " << i;
        }
    }
}

TEST(DirectionalLight, LightsOnlyInsideItsCone) {
    // A 0.1 x 0.1 lamp 1 above the origin facing down, emitting within 20 degrees of -y.
    auto s = sceneWith(R"({"type": "quad", "size": 0.1, "transform": [{"rotate": [90, 1, 0, 0]}, {"translate": [0, 1, 0]}],
        "material": {"type": "directional_light", "emit": 100, "direction": [0, -1, 0], "angle": 20}})");
    ASSERT_EQ(s->lights.size(), 1u);
    const Light &l = *s->lights[0];
    // Inside: the irradiance of a small quad light, L A cos cos / d^2 (= 1 within ~1%).
    double e = irradiance(l, {0, 0, 0}, {0, 1, 0});
    EXPECT_NEAR(e, 100 * 0.01, 0.01);
    Vec3f p(0.2f, 0, 0);  // 11 degrees off axis
    double d2 = 1 + 0.04, cos = 1 / std::sqrt(d2);
    EXPECT_NEAR(irradiance(l, p, {0, 1, 0}), 100 * 0.01 * cos * cos / d2, 0.015);
    // Outside (45 degrees): nothing.
    EXPECT_EQ(irradiance(l, {1, 0, 0}, {0, 1, 0}), 0);
    // A narrow cone has less power than a wide one.
    auto wide = sceneWith(R"({"type": "quad", "size": 0.1, "material": {"type": "directional_light", "emit": 100, "angle": 80}})");
    EXPECT_LT(l.power(), wide->lights[0]->power());
}

TEST(DirectionalLight, BadValues) {
    auto err = [](const std::string &m) {
        try {
            sceneWith(R"({"type": "quad", "material": )" + m + "}");
        } catch (const SceneError &e) {
            return std::string(e.what());
        }
        return std::string();
    };
    EXPECT_NE(err(R"({"type": "directional_light", "angle": 200})").find("(0, 180]"), std::string::npos);
    EXPECT_NE(err(R"({"type": "directional_light", "angle": 0})").find("positive"), std::string::npos);
    EXPECT_NE(err(R"({"type": "directional_light", "direction": 0})").find("non-zero"), std::string::npos);
}

TEST(SunLight, IrradianceOnAFacingPlane) {
    for (const char *angle : {"0", "0.5", "5"}) {
        auto s = sceneWith(std::string(R"({"type": "sun light", "direction": [0, -1, -1], "irradiance": 3, "angle": )") +
                           angle + "}");
        const Light &l = *s->lights[0];
        Vec3f n = normalize(Vec3f(0, 1, 1));
        EXPECT_NEAR(irradiance(l, {0, 0, 0}, n, 20000), 3, 3e-3 + 0.03 * std::stof(angle) / 5) << angle;
        EXPECT_EQ(l.isDelta(), std::string(angle) == "0");
    }
}

TEST(PointLight, InverseSquareFalloff) {
    auto s = sceneWith(R"({"type": "point light", "position": [0, 2, 0], "power": 50})");
    const Light &l = *s->lights[0];
    double e1 = irradiance(l, {0, 1, 0}, {0, 1, 0}, 10), e2 = irradiance(l, {0, 0, 0}, {0, 1, 0}, 10);
    EXPECT_NEAR(e1, 50 / (4 * M_PI), 1e-4);
    EXPECT_NEAR(e1 / e2, 4, 1e-4);
    auto spot = sceneWith(R"({"type": "spot light", "position": [0, 2, 0], "direction": [0, -1, 0], "intensity": 2,
                              "cutoff angle": 30})");
    EXPECT_NEAR(irradiance(*spot->lights[0], {0, 0, 0}, {0, 1, 0}, 10), 0.5, 1e-5);
    EXPECT_EQ(irradiance(*spot->lights[0], {3, 0, 0}, {0, 1, 0}, 10), 0);  // outside the cone
}

// With a radius (Blender's, from darts' exporter) the light is a ball: on a plane facing
// it the irradiance is still exactly I / d^2, at any distance beyond the radius (also for a
// tiny ball far away), its directions fill the cone the ball subtends, each reaching the
// ball's surface, and points inside get nothing.
TEST(PointLight, RadiusMakesABallWithThePointsIrradiance) {
    auto s = sceneWith(R"({"type": "point light", "position": [0, 2, 0], "power": 50, "radius": 0.5},
                          {"type": "point light", "position": [0, 2, 0], "power": 50, "radius": 1e-4})");
    const Light &ball = *s->lights[0], &tiny = *s->lights[1];
    double I = 50 / (4 * M_PI);
    for (float d : {0.6f, 1.0f, 2.0f}) {
        Vec3f p(0, 2 - d, 0);
        EXPECT_NEAR(irradiance(ball, p, {0, 1, 0}, 100000), I / (d * d), 2e-3 * I / (d * d)) << d;
        EXPECT_NEAR(irradiance(tiny, p, {0, 1, 0}, 1000), I / (d * d), 1e-3 * I / (d * d)) << d;
    }
    PCG32 rng(1, 2);
    float cosMax = std::sqrt(1 - 0.25f / 4);  // seen from 2 units away
    bool spread = false;
    for (int i = 0; i < 2000; ++i) {
        LightSample ls;
        ASSERT_TRUE(ball.sample(Vec3f(0), rng.next2D(), rng.nextFloat(), ls));
        EXPECT_GE(ls.wi.y, cosMax - 1e-5f);
        EXPECT_NEAR(length(ls.p - Vec3f(0, 2, 0)), 0.5f, 1e-4f);
        EXPECT_NEAR(length(ls.p), ls.dist, 1e-4f);
        spread = spread || ls.wi.y < 0.5f * (1 + cosMax);
    }
    EXPECT_TRUE(spread);  // soft shadows: directions across the cone, not only the centre
    LightSample ls;
    EXPECT_FALSE(ball.sample(Vec3f(0, 1.8f, 0.1f), {0.5f, 0.5f}, 0.5f, ls));
    EXPECT_TRUE(ball.isDelta());  // still only light sampling can see it
    auto spot = sceneWith(R"({"type": "spot light", "position": [0, 2, 0], "direction": [0, -1, 0], "intensity": 2,
                              "cutoff angle": 30, "radius": 0.2})");
    EXPECT_NEAR(irradiance(*spot->lights[0], {0, 0, 0}, {0, 1, 0}, 100000), 0.5, 1e-3);
    EXPECT_EQ(irradiance(*spot->lights[0], {3, 0, 0}, {0, 1, 0}, 100), 0);
}

TEST(PointLight, BsdfOnlyIntegratorWarns) {
    auto s = loadSceneFromString(R"({"camera": {}, "integrator": {"type": "path_tracer_mats"},
        "surfaces": [{"type": "point light", "position": [0, 1, 0]}]})",
                                 "w.json", {false});
    ASSERT_EQ(s->warnings.size(), 1u);
    EXPECT_NE(s->warnings[0].find("only light sampling can see"), std::string::npos);
}
