// Whole-image checks: furnaces with known answers, determinism across thread counts,
// crops, samplers agreeing, and the camera convention.
#include <gtest/gtest.h>
#include "render/renderer.h"
#include "tests/helpers.h"

using namespace musa;

namespace {

struct ImageStats {
    double mean = 0, stderr_ = 0, maxAbsDev = 0, pixelSigma = 0;
};

ImageStats stats(const Image &img, double expected) {
    ImageStats s;
    double sum = 0, sum2 = 0;
    size_t n = img.pixels().size();
    for (const auto &c : img.pixels()) {
        double v = c.average();
        sum += v;
        sum2 += v * v;
        s.maxAbsDev = std::max(s.maxAbsDev, std::abs(v - expected));
    }
    s.mean = sum / n;
    s.pixelSigma = std::sqrt(std::max(0.0, sum2 / n - s.mean * s.mean));
    s.stderr_ = s.pixelSigma / std::sqrt(double(n));
    return s;
}

Image renderText(const std::string &text, int threads = 0) {
    auto scene = loadSceneFromString(text, "render.json", {false});
    RenderOptions o;
    o.threads = threads;
    o.quiet = true;
    RenderStats st;
    Image img = render(*scene, o, st);
    EXPECT_EQ(st.invalidSamples, 0u);
    return img;
}

// A closed cube seen from inside; every wall emits 0.5 (front side = inward) and
// reflects with albedo 0.5 (blend of a white lambertian and a light, amount 0.5),
// so the radiance is 0.5 / (1 - 0.5) = 1 everywhere.
std::string furnaceBox(const std::string &integrator, const std::string &sampler = "independent", int spp = 32) {
    std::string walls;
    const char *xf[] = {
        R"([{"translate": [0, 0, -1]}])",
        R"([{"rotate": [180, 0, 1, 0]}, {"translate": [0, 0, 1]}])",
        R"([{"rotate": [90, 0, 1, 0]}, {"translate": [-1, 0, 0]}])",
        R"([{"rotate": [-90, 0, 1, 0]}, {"translate": [1, 0, 0]}])",
        R"([{"rotate": [-90, 1, 0, 0]}, {"translate": [0, -1, 0]}])",
        R"([{"rotate": [90, 1, 0, 0]}, {"translate": [0, 1, 0]}])",
    };
    for (int i = 0; i < 6; ++i)
        walls += std::string(i ? "," : "") + R"({"type": "quad", "size": 2.001, "material": "wall", "transform": )" +
                 xf[i] + "}";
    return R"({"camera": {"transform": {"from": [0.2, 0.1, 0.3], "at": [0, 0, -1]}, "resolution": [24, 24]},
        "sampler": {"type": ")" + sampler + R"(", "samples": )" + std::to_string(spp) + R"(},
        "integrator": )" + integrator + R"(,
        "materials": [{"name": "wall", "type": "blend", "amount": 0.5,
                       "a": {"type": "lambertian", "albedo": 1}, "b": {"type": "diffuse_light", "emit": 1}}],
        "surfaces": [)" + walls + "]}";
}

}  // namespace

TEST(Furnace, WhiteSphereUnderWhiteSkyIsWhite) {
    Image img = renderText(R"({"camera": {"transform": {"from": [0, 0, 4]}, "vfov": 40, "resolution": [32, 32]},
        "sampler": {"type": "independent", "samples": 16}, "background": 1,
        "integrator": {"type": "path_tracer_mats", "max_bounces": 64},
        "surfaces": [{"type": "sphere", "material": {"type": "lambertian", "albedo": 1}}]})");
    ImageStats s = stats(img, 1);
    // A convex white sphere returns every path to the sky with weight 1: no noise at all.
    EXPECT_NEAR(s.mean, 1, 1e-5);
    EXPECT_LT(s.maxAbsDev, 1e-4);
}

TEST(Furnace, EmittingReflectingBoxConvergesToOne) {
    Image img = renderText(furnaceBox(R"({"type": "path_tracer_mats", "max_bounces": 200})"));
    ImageStats s = stats(img, 1);
    EXPECT_GT(s.pixelSigma, 0.01);  // the test has noise to measure
    EXPECT_NEAR(s.mean, 1, 4 * s.stderr_) << "sigma " << s.pixelSigma;
    EXPECT_LT(s.maxAbsDev, 5 * s.pixelSigma + 1e-3);
}

TEST(Furnace, MaxBouncesTruncatesTheSeries) {
    // With max_bounces = 1 a wall contributes emission 0.5 plus one bounce: 0.5 + 0.25.
    Image img = renderText(furnaceBox(R"({"type": "path_tracer_mats", "max_bounces": 1})", "independent", 64));
    ImageStats s = stats(img, 0.75);
    EXPECT_NEAR(s.mean, 0.75, 4 * s.stderr_ + 1e-4);
}

TEST(Samplers, CMJAndIndependentAgree) {
    Image a = renderText(furnaceBox(R"({"type": "path_tracer_mats", "max_bounces": 1})", "cmj", 64));
    ImageStats s = stats(a, 0.75);
    EXPECT_NEAR(s.mean, 0.75, 4 * s.stderr_ + 1e-4);
}

TEST(Determinism, SameImageForAnyThreadCount) {
    std::string scene = std::string(MUSA_SOURCE_DIR) + "/scenes/cornell_box.json";
    auto s1 = loadScene(scene, {false});
    s1->camera.setResolution(40, 40);
    s1->sampler->setSamplesPerPixel(4);
    RenderOptions o;
    o.quiet = true;
    RenderStats st;
    o.threads = 1;
    Image a = render(*s1, o, st);
    o.threads = 2;
    Image b = render(*s1, o, st);
    o.threads = 7;
    Image c = render(*s1, o, st);
    ASSERT_EQ(a.pixels().size(), b.pixels().size());
    EXPECT_EQ(std::memcmp(a.pixels().data(), b.pixels().data(), a.pixels().size() * sizeof(Color3)), 0);
    EXPECT_EQ(std::memcmp(a.pixels().data(), c.pixels().data(), a.pixels().size() * sizeof(Color3)), 0);
    // A different seed gives a different image.
    s1->sampler->setSeed(54);
    Image d = render(*s1, o, st);
    EXPECT_NE(std::memcmp(a.pixels().data(), d.pixels().data(), a.pixels().size() * sizeof(Color3)), 0);
}

TEST(Crop, MatchesTheSameRegionOfTheFullImage) {
    auto s = loadScene(std::string(MUSA_SOURCE_DIR) + "/scenes/cornell_box.json", {false});
    s->camera.setResolution(40, 40);
    s->sampler->setSamplesPerPixel(2);
    RenderOptions o;
    o.quiet = true;
    RenderStats st;
    Image full = render(*s, o, st);
    o.cropX0 = 10;
    o.cropY0 = 5;
    o.cropX1 = 30;
    o.cropY1 = 17;
    Image crop = render(*s, o, st);
    ASSERT_EQ(crop.width(), 20);
    ASSERT_EQ(crop.height(), 12);
    for (int y = 0; y < 12; ++y)
        for (int x = 0; x < 20; ++x) EXPECT_EQ(crop.at(x, y), full.at(x + 10, y + 5));
}

TEST(Camera, PixelZeroIsTopLeftAndFovIsVertical) {
    Camera cam(Transform(), 90, 1, 0, 200, 100);
    Ray r = cam.generateRay({0, 0}, {0.5f, 0.5f});
    EXPECT_LT(r.d.x, 0);
    EXPECT_GT(r.d.y, 0);
    EXPECT_LT(r.d.z, 0);
    Ray top = cam.generateRay({100, 0}, {0.5f, 0.5f});
    EXPECT_NEAR(top.d.y / -top.d.z, 1, 1e-5f);  // tan(45 deg) at the top edge
    Ray right = cam.generateRay({200, 50}, {0.5f, 0.5f});
    EXPECT_NEAR(right.d.x / -right.d.z, 2, 1e-5f);  // aspect 2
    // Thin lens: every lens position sees the focus plane point in the same place.
    Camera lens(Transform(), 60, 3, 0.5f, 64, 64);
    Ray a = lens.generateRay({10, 20}, {0.1f, 0.9f}), b = lens.generateRay({10, 20}, {0.8f, 0.3f});
    Vec3f pa = a.o + a.d * (-3 / a.d.z), pb = b.o + b.d * (-3 / b.d.z);
    EXPECT_NEAR(length(pa - pb), 0, 1e-4f);
    EXPECT_GT(length(a.o - b.o), 0.1f);
}
