// Surface detail: normal and bump maps, tangent frames, procedural noise, wood and mix.
#include <gtest/gtest.h>
#include <array>
#include <cmath>
#include <set>
#include "core/perlin.h"
#include "render/renderer.h"
#include "tests/helpers.h"

using namespace musa;

namespace {

using test::hitAt;

Image renderText(const std::string &text) { return test::renderScene(text, "detail.json"); }

std::string shapesScene(const std::string &material, const std::string &background = "0.5") {
    return R"({"camera": {"transform": {"from": [0, 1, 5], "at": [0, 0.3, 0]}, "vfov": 40, "resolution": [32, 24]},
        "sampler": {"type": "independent", "samples": 4}, "background": )" + background + R"(,
        "integrator": {"type": "path_tracer_mis", "max_bounces": 3},
        "materials": [{"name": "m", )" + material + R"(}, {"name": "lamp", "type": "diffuse_light", "emit": 3}],
        "surfaces": [{"type": "sphere", "radius": 0.6, "material": "m", "transform": [{"rotate": [30, 1, 1, 0]}, {"translate": [-1, 0.6, 0]}]},
                     {"type": "quad", "size": 1.2, "material": "m", "transform": [{"rotate": [-20, 0, 1, 0]}, {"translate": [0.3, 0.6, 0]}]},
                     {"type": "triangle", "positions": [[0.8, 0, 0], [1.8, 0, 0], [1.3, 1.2, 0]], "uvs": [[0, 0], [1, 0], [0.5, 1]],
                      "material": "m"},
                     {"type": "quad", "size": 8, "material": "m", "transform": {"rotate": [-90, 1, 0, 0]}},
                     {"type": "quad", "size": 1, "material": "lamp", "transform": [{"rotate": [90, 1, 0, 0]}, {"translate": [0, 3, 1]}]}]})";
}

}  // namespace

TEST(NormalMap, FlatMapAndConstantBumpChangeNothing) {
    Image plain = renderText(shapesScene(R"("type": "lambertian", "albedo": 0.7)"));
    Image flat = renderText(shapesScene(R"("type": "lambertian", "albedo": 0.7, "normal_map": [0.5, 0.5, 1])"));
    Image wrapped = renderText(shapesScene(
        R"("type": "normal map", "normals": [0.5, 0.5, 1], "nested": {"type": "lambertian", "albedo": 0.7})"));
    Image bump = renderText(shapesScene(R"("type": "lambertian", "albedo": 0.7, "bump_map": 0.3, "bump_scale": 0.1)"));
    EXPECT_TRUE(test::sameBits(plain, flat));
    EXPECT_TRUE(test::sameBits(plain, wrapped));
    EXPECT_TRUE(test::sameBits(plain, bump));
    Image tilted = renderText(shapesScene(R"("type": "lambertian", "albedo": 0.7, "normal_map": [0.7, 0.5, 0.8])"));
    EXPECT_FALSE(test::sameBits(plain, tilted));  // and a real map does change the image
}

TEST(NormalMap, TiltsTheShadingNormalAlongTheTangents) {
    auto s = loadSceneFromString(R"({"camera": {}, "surfaces": [{"type": "quad", "size": 2,
        "transform": [{"rotate": [90, 0, 0, 1]}],
        "material": {"type": "lambertian", "normal_map": [1, 0.5, 0.5]}}]})",
                                 "n.json", {false});
    SurfaceHit h;
    ASSERT_TRUE(s->intersect(Ray({0, 0, 3}, {0, 0, -1}), h));
    // Quad u runs along world +y after the rotation; n = normalize(t + 0 b + 0 n) -> +y
    // (z clamped to a tiny positive value).
    EXPECT_GT(h.ns.y, 0.99f);
    EXPECT_NEAR(dot(h.shading.n, h.ns), 1, 1e-5f);
    auto dx = loadSceneFromString(R"({"camera": {}, "surfaces": [{"type": "quad", "size": 2,
        "material": {"type": "lambertian", "normal_map": [0.5, 0.8, 0.8], "flip_green": true}}]})",
                                  "n.json", {false});
    ASSERT_TRUE(dx->intersect(Ray({0, 0, 3}, {0, 0, -1}), h));
    EXPECT_LT(h.ns.y, -0.1f);  // DirectX green points down v
}

TEST(NormalMap, FurnaceWithNormalMappedWhiteSphereStaysAtMostOne) {
    Image img = renderText(R"({"camera": {"transform": {"from": [0, 0, 4]}, "vfov": 40, "resolution": [24, 24]},
        "sampler": {"type": "independent", "samples": 32}, "background": 1,
        "integrator": {"type": "path_tracer_mis", "max_bounces": 16},
        "surfaces": [{"type": "sphere", "material": {"type": "lambertian", "albedo": 1,
            "normal_map": {"type": "checker", "even": [0.8, 0.5, 0.7], "odd": [0.3, 0.6, 0.8], "scale": 0.1}}}]})");
    double sum = 0, sum2 = 0;
    for (const auto &c : img.pixels()) {
        sum += c.average();
        sum2 += c.average() * c.average();
    }
    double n = double(img.pixels().size()), mean = sum / n, se = std::sqrt((sum2 / n - mean * mean) / n);
    EXPECT_LE(mean, 1 + 4 * se);
    EXPECT_GT(mean, 0.8);
}

TEST(BumpMap, ProceduralHeightPerturbsTheNormal) {
    auto s = loadSceneFromString(R"({"camera": {}, "surfaces": [{"type": "sphere",
        "material": {"type": "bump map", "height": {"type": "fbm", "scale": 4}, "strength": 0.05,
                     "nested": {"type": "lambertian"}}}]})",
                                 "b.json", {false});
    int changed = 0;
    for (int i = 0; i < 20; ++i) {
        SurfaceHit h;
        ASSERT_TRUE(s->intersect(Ray({0.04f * i - 0.4f, 0.1f, 3}, {0, 0, -1}), h));
        if (dot(h.ns, h.ng) < 0.9999f) ++changed;
        EXPECT_GT(dot(h.ns, h.ng), 0);
        EXPECT_NEAR(length(h.ns), 1, 1e-5f);
    }
    EXPECT_GT(changed, 15);
}

TEST(TangentFrame, OrthonormalAndRightHandedOnEveryShape) {
    // Shapes under rotations and non-uniform scale.
    auto s = loadSceneFromString(R"({"camera": {}, "surfaces": [
        {"type": "sphere", "transform": [{"scale": [1, 2, 0.5]}, {"rotate": [40, 1, 2, 3]}, {"translate": [-3, 0, -5]}]},
        {"type": "quad", "size": [1, 3], "transform": [{"scale": [2, 1, 1]}, {"rotate": [70, 0, 1, 1]}, {"translate": [0, 0, -5]}]},
        {"type": "triangle", "positions": [[2, -1, -5], [4, -1, -5], [3, 1, -5.5]], "uvs": [[0, 0], [1, 0], [0.5, 1]]}]})",
                                 "t.json", {false});
    int hits = 0;
    for (int i = 0; i < 400; ++i) {
        SurfaceHit h;
        Vec3f d = normalize(Vec3f(-0.8f + 0.004f * i, 0.05f * std::sin(i * 0.3f), -1));
        if (!s->intersect(Ray({0, 0, 0}, d), h)) continue;
        ++hits;
        const Frame &f = h.shading;
        EXPECT_NEAR(length(f.s), 1, 1e-4f);
        EXPECT_NEAR(length(f.t), 1, 1e-4f);
        EXPECT_NEAR(dot(f.s, f.t), 0, 1e-4f);
        EXPECT_NEAR(dot(f.s, f.n), 0, 1e-4f);
        EXPECT_GT(dot(cross(f.s, f.t), f.n), 0.999f);
        EXPECT_GT(dot(f.s, h.dpdu), 0);  // s follows dp/du
    }
    EXPECT_GT(hits, 100);
}

TEST(Noise, RangeContinuityAndDeterminism) {
    for (const char *type : {"noise", "fbm", "turbulence"}) {
        auto t = test::makeTexture(std::string(R"({"type": ")") + type + R"(", "scale": 3, "octaves": 5})");
        auto t2 = test::makeTexture(std::string(R"({"type": ")") + type + R"(", "scale": 3, "octaves": 5})");
        float lo = 1, hi = 0;
        for (int i = 0; i < 2000; ++i) {
            Vec3f p(0.013f * i, 0.7f + 0.002f * i, -0.3f * std::sin(0.01f * i));
            float v = t->eval(hitAt(p)).r;
            ASSERT_GE(v, 0) << type;
            ASSERT_LE(v, 1) << type;
            EXPECT_EQ(v, t2->eval(hitAt(p)).r);
            lo = std::min(lo, v);
            hi = std::max(hi, v);
            // Continuity: a tiny step changes the value a little.
            float v2 = t->eval(hitAt(p + Vec3f(1e-4f, 0, 0))).r;
            EXPECT_LT(std::abs(v2 - v), 0.02f) << type;
        }
        EXPECT_GT(hi - lo, 0.3f) << type;
    }
}

// Perlin's improved noise: zero at the lattice points, where its gradient is one of the
// 12 cube-edge directions (each of them met somewhere, all 16 table entries used over 512
// points); and its values bit for bit those of the branching form of Perlin's gradient
// function (recorded from it), so that textures keep their look.
TEST(Noise, PerlinNoiseHasCubeEdgeGradientsAtTheLattice) {
    std::set<std::array<int, 3>> seen;
    const float e = 1e-3f;
    for (int i = 0; i < 512; ++i) {
        Vec3f p(float(i % 8) - 3, float((i / 8) % 8) + 17, float(i / 64) - 40);
        ASSERT_EQ(perlinNoise(p), 0) << i;
        std::array<int, 3> g{};
        for (int k = 0; k < 3; ++k) {
            Vec3f d(0);
            d[k] = e;
            float slope = (perlinNoise(p + d) - perlinNoise(p - d)) / (2 * e);
            g[size_t(k)] = int(std::lround(slope));
            ASSERT_NEAR(slope, float(g[size_t(k)]), 0.01f) << i;
        }
        ASSERT_EQ(std::abs(g[0]) + std::abs(g[1]) + std::abs(g[2]), 2) << i;  // two of +-1, one 0
        ASSERT_TRUE(g[0] == 0 || g[1] == 0 || g[2] == 0) << i;
        seen.insert(g);
    }
    EXPECT_EQ(seen.size(), 12u);
    const std::pair<Vec3f, float> recorded[] = {
        {{0.5f, 0.25f, 0.125f}, -0x1.d33a5ep-4f}, {{3.7f, -2.2f, 9.1f}, 0x1.4cc11ap-3f},
        {{-11.3f, 4.05f, 0.77f}, 0x1.642d72p-6f},  {{100.9f, 250.1f, -3.3f}, 0x1.4a8416p-3f},
        {{0.01f, 0.99f, 0.5f}, 0x1.051ae4p-2f},    {{7.25f, 7.75f, -7.5f}, 0x1.d50a8p-3f}};
    for (const auto &[p, v] : recorded) EXPECT_EQ(perlinNoise(p), v) << p.x << " " << p.y << " " << p.z;
}

TEST(Wood, RingsAlternateAcrossTheAxisAndAreDeterministic) {
    auto t = test::makeTexture(R"({"type": "wood", "light": 1, "dark": 0, "ring_frequency": 10, "distortion": 0, "grain": 0})");
    // Light early wood darkens toward each ring's end, then the next ring starts light
    // (ring boundaries at r = 0.1 k).
    float a = t->eval(hitAt({0.12f, 0, 0})).r, b = t->eval(hitAt({0.18f, 0, 0})).r, c = t->eval(hitAt({0.21f, 0, 0})).r;
    EXPECT_GT(a, b);
    EXPECT_LT(b, c);
    EXPECT_GT(a - b, 0.3f);
    EXPECT_NEAR(t->eval(hitAt({0.15f, 5, 0})).r, t->eval(hitAt({0, -2, 0.15f})).r, 1e-5f);  // rings around y
    auto d = test::makeTexture(R"({"type": "wood"})");
    auto e = test::makeTexture(R"({"type": "wood"})");
    for (int i = 0; i < 100; ++i) EXPECT_EQ(d->eval(hitAt({0.01f * i, 0.1f, 0.02f * i})), e->eval(hitAt({0.01f * i, 0.1f, 0.02f * i})));
}

TEST(Mix, ThresholdMaskIsSoftEdged) {
    auto t = test::makeTexture(R"({"type": "mix", "a": [1, 1, 0], "b": [0.3, 0.2, 0.1], "amount": 0.5,
                                   "threshold": 0.5, "softness": 0.1})");
    Color3 c = t->eval(hitAt({}));
    EXPECT_NEAR(c.r, 0.65f, 1e-5f);  // exactly at the threshold: half way
    auto below = test::makeTexture(R"({"type": "mix", "a": 1, "b": 0, "amount": 0.3, "threshold": 0.5, "softness": 0.1})");
    EXPECT_EQ(below->eval(hitAt({})).r, 1);
    auto plain = test::makeTexture(R"({"type": "mix", "a": 1, "b": 0, "amount": 0.25})");
    EXPECT_NEAR(plain->eval(hitAt({})).r, 0.75f, 1e-6f);
}
