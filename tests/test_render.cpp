// Whole-image checks: furnaces with known answers, determinism across thread counts,
// crops, samplers agreeing, and the camera convention.
#include <gtest/gtest.h>
#include <gtest/gtest-spi.h>
#include "lights/environment_map.h"
#include <algorithm>
#include <array>
#include "core/rng.h"
#include "core/warp.h"
#include "cameras/camera.h"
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
    RenderSettings o;
    o.threads = threads;
    o.quiet = true;
    RenderStats st;
    Image img = render(scene, o, st);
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

TEST(Samplers, CMJSobolAndZSobolAreUnbiased) {
    for (const char *sampler : {"cmj", "sobol", "zsobol"}) {
        Image a = renderText(furnaceBox(R"({"type": "path_tracer_mats", "max_bounces": 1})", sampler, 64));
        ImageStats s = stats(a, 0.75);
        EXPECT_NEAR(s.mean, 0.75, 4 * s.stderr_ + 1e-4) << sampler;
    }
}

TEST(Determinism, SameImageForAnyThreadCount) {
    std::string scene = std::string(MUSA_SOURCE_DIR) + "/scenes/cornell_box.json";
    auto s1 = loadScene(scene, {false});
    s1->camera.setResolution(40, 40);
    s1->sampler->setSamplesPerPixel(4);
    RenderSettings o;
    o.quiet = true;
    RenderStats st, st2, st7;
    o.threads = 1;
    Image a = render(s1, o, st);
    o.threads = 2;
    Image b = render(s1, o, st2);
    o.threads = 7;
    Image c = render(s1, o, st7);
    // The same paths, so the same rays: the counts do not depend on the threads either.
    EXPECT_EQ(st.rays, st2.rays);
    EXPECT_EQ(st.rays, st7.rays);
    EXPECT_EQ(st.shadowRays, st2.shadowRays);
    EXPECT_EQ(st.shadowRays, st7.shadowRays);
    EXPECT_GT(st.shadowRays, st.rays / 5);  // one light sample per diffuse vertex
    EXPECT_LT(st.shadowRays, st.rays / 2);
    EXPECT_TRUE(test::sameBits(a, b));
    EXPECT_TRUE(test::sameBits(a, c));
    // A different seed gives a different image.
    s1->sampler->setSeed(54);
    Image d = render(s1, o, st);
    EXPECT_FALSE(test::sameBits(a, d));
    // BSDF sampling alone traces no shadow rays.
    std::string text = test::readFile(scene);
    text.replace(text.find("path_tracer_mis"), 15, "path_tracer_mats");
    auto mats = loadSceneFromString(text, scene, {false});
    mats->camera.setResolution(40, 40);
    mats->sampler->setSamplesPerPixel(4);
    render(mats, o, st);
    EXPECT_GT(st.rays, 40u * 40u * 4u);
    EXPECT_EQ(st.shadowRays, 0u);
}

// Every example in scenes/ loads without a warning and renders, small and at 1 spp, to an
// image with light in it and no NaN or infinite sample.
TEST(Examples, EverySceneLoadsAndRenders) {
    std::vector<std::filesystem::path> files;
    for (auto &e : std::filesystem::recursive_directory_iterator(std::string(MUSA_SOURCE_DIR) + "/scenes"))
        if (test::isSceneFile(e.path())) files.push_back(e.path());
    std::sort(files.begin(), files.end());
    ASSERT_GE(files.size(), 10u);
    for (const auto &f : files) {
        SCOPED_TRACE(f.string());
        LoadedScene s;
        ASSERT_NO_THROW(s = loadScene(f.string(), {false}));
        for (const auto &w : s->warnings) ADD_FAILURE() << "warning: " << w;
        RenderSettings o;
        o.width = 32;
        o.height = std::max(1, 32 * s->camera.height() / s->camera.width());
        o.spp = 1;
        o.quiet = true;
        RenderStats st;
        Image img = render(s, o, st);
        EXPECT_EQ(st.invalidSamples, 0u);
        double sum = 0;
        for (const Color3 &c : img.pixels()) sum += c.r + c.g + c.b;
        EXPECT_GT(sum, 0);
    }
}

TEST(Crop, MatchesTheSameRegionOfTheFullImage) {
    auto s = loadScene(std::string(MUSA_SOURCE_DIR) + "/scenes/cornell_box.json", {false});
    s->camera.setResolution(40, 40);
    s->sampler->setSamplesPerPixel(2);
    RenderSettings o;
    o.quiet = true;
    RenderStats st;
    Image full = render(s, o, st);
    o.cropX0 = 10;
    o.cropY0 = 5;
    o.cropX1 = 30;
    o.cropY1 = 17;
    Image crop = render(s, o, st);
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
    // A default camera (a scene's before its JSON sets one) looks down -z with 90 degrees.
    Ray c = Camera().generateRay({256, 256}, {0.5f, 0.5f}), corner = Camera().generateRay({0, 0}, {0.5f, 0.5f});
    EXPECT_LT(length(c.d - Vec3f(0, 0, -1)), 1e-6f);
    EXPECT_LT(length(corner.d - normalize(Vec3f(-1, 1, -1))), 1e-6f);
}

// The camera's precomputed world-space film mapping gives the rays of its definition: the
// camera-space point ((x / w - 1/2) planeW, (1/2 - y / h) planeH, -fdist) seen from the
// lens point (lens offset, 0), both placed by the camera's transform (here rotated,
// scaled and moved), with and without a lens.
TEST(Camera, RaysFollowTheirDefinitionUnderTheCameraTransform) {
    Transform toWorld = Transform::translate({1, -2, 3}) * Transform::rotate(37, {0.2f, 1, -0.4f}) *
                        Transform::scale({1.5f, 1.5f, 1.5f});
    PCG32 rng(3, 1);
    for (float aperture : {0.0f, 0.3f}) {
        const int w = 96, h = 64;
        const float vfov = 50, fdist = 2.5f;
        Camera cam(toWorld, vfov, fdist, aperture, w, h);
        float planeH = 2 * std::tan(radians(vfov) / 2) * fdist, planeW = planeH * w / h;
        for (int k = 0; k < 200; ++k) {
            Vec2f film(rng.nextFloat() * w, rng.nextFloat() * h), uLens(rng.nextFloat(), rng.nextFloat());
            Vec3f target((film.x / w - 0.5f) * planeW, (0.5f - film.y / h) * planeH, -fdist), lens(0);
            if (aperture > 0) {
                Vec2f d = warp::squareToUniformDisk(uLens) * aperture;
                lens = Vec3f(d.x, d.y, 0);
            }
            Ray r = cam.generateRay(film, uLens);
            Vec3f o = toWorld.point(lens), d = normalize(toWorld.vector(target - lens));
            EXPECT_LT(length(r.o - o), 1e-5f) << "aperture " << aperture << ", ray " << k;
            EXPECT_LT(length(r.d - d), 1e-5f) << "aperture " << aperture << ", ray " << k;
            EXPECT_NEAR(length(r.d), 1, 1e-6f);
        }
    }
}

// Orthographic: parallel rays along the camera's -z from the plane z = 0, the image
// `height` units high; with a lens, every lens position sees the point in focus (at fdist
// along the ray) in the same place.
TEST(Camera, OrthographicRaysAreParallelAndFocus) {
    Transform toWorld = Transform::translate({1, -2, 3}) * Transform::rotate(37, {0.2f, 1, -0.4f});
    const int w = 96, h = 64;
    Camera cam = Camera::orthographic(toWorld, 3, 2.5f, 0, w, h);
    EXPECT_EQ(cam.projection(), Camera::Projection::Orthographic);
    PCG32 rng(5, 1);
    Vec3f forward = normalize(toWorld.vector({0, 0, -1}));
    for (int k = 0; k < 100; ++k) {
        Vec2f film(rng.nextFloat() * w, rng.nextFloat() * h);
        Ray r = cam.generateRay(film, rng.next2D());
        Vec3f o = toWorld.point({(film.x / w - 0.5f) * 3 * w / h, (0.5f - film.y / h) * 3, 0});
        EXPECT_LT(length(r.o - o), 1e-5f);
        EXPECT_LT(length(r.d - forward), 1e-6f);
    }
    cam.setResolution(48, 64);  // keeps the height: the width follows the aspect
    EXPECT_NEAR(length(cam.generateRay({48, 32}, {}).o - cam.generateRay({0, 32}, {}).o), 3 * 48.0f / 64, 1e-5f);
    Camera lens = Camera::orthographic(toWorld, 3, 2.5f, 0.4f, w, h);
    Ray a = lens.generateRay({10, 20}, {0.1f, 0.9f}), b = lens.generateRay({10, 20}, {0.8f, 0.3f});
    Vec3f focus = Camera::orthographic(toWorld, 3, 2.5f, 0, w, h).generateRay({10, 20}, {}).o + forward * 2.5f;
    auto at = [&](const Ray &r) { return r.o + r.d * (dot(focus - r.o, forward) / dot(r.d, forward)); };
    EXPECT_LT(length(at(a) - focus), 1e-4f);
    EXPECT_LT(length(at(b) - focus), 1e-4f);
    EXPECT_GT(length(a.o - b.o), 0.1f);
}

// Spherical: the environment map's lat-long turned to face -z. Seen through it from the
// map's own frame turned 180 degrees about y, a bare environment map comes back texel for
// texel (away from its blocks' edges, where the bilinear lookup blends neighbours).
TEST(Camera, SphericalCameraGivesBackTheEnvironmentMap) {
    auto maxDiff = [](Color3 a, Color3 b) {
        return std::max({std::abs(a.r - b.r), std::abs(a.g - b.g), std::abs(a.b - b.b)});
    };
    auto dir = test::tempDir("spherical_camera");
    const int w = 64, h = 32, block = 8;
    Image map(w, h);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            int bx = x / block, by = y / block;
            map.at(x, y) = Color3(0.1f + 0.1f * float(bx), 0.2f + 0.2f * float(by), (bx + by) % 2 ? 1.0f : 0.3f);
        }
    map.write((dir / "blocks.exr").string());
    auto scene = loadSceneFromString(R"({"camera": {"type": "spherical", "resolution": [64, 32],
        "transform": {"rotate": [180, 0, 1, 0]}},
        "sampler": {"type": "independent", "samples": 8},
        "integrator": {"type": "path_tracer_mis", "max_bounces": 0},
        "background": {"type": "envmap", "filename": ")" + (dir / "blocks.exr").string() + R"("}})",
                                     "test.json", {false});
    EXPECT_EQ(scene->camera.projection(), Camera::Projection::Spherical);
    RenderSettings o;
    o.quiet = true;
    RenderStats st;
    Image img = render(scene, o, st);
    int checked = 0;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            int ix = x % block, iy = y % block;
            bool inside = ix > 0 && ix < block - 1 && (iy > 0 || y == 0) && (iy < block - 1 || y == h - 1);
            if (!inside) continue;
            ASSERT_LT(maxDiff(img.at(x, y), map.at(x, y)), 1e-5f) << "pixel " << x << "," << y;
            ++checked;
        }
    EXPECT_GT(checked, w * h / 3);
    // Without the turn the map comes back shifted by half its width.
    auto shifted = loadSceneFromString(R"({"camera": {"type": "spherical", "resolution": [64, 32]},
        "sampler": {"type": "independent", "samples": 8},
        "integrator": {"type": "path_tracer_mis", "max_bounces": 0},
        "background": {"type": "envmap", "filename": ")" + (dir / "blocks.exr").string() + R"("}})",
                                       "test.json", {false});
    Image half = render(shifted, o, st);
    EXPECT_LT(maxDiff(half.at(20, 12), map.at(52, 12)), 1e-5f);
}

// An orthographic camera sees a square its own size at any distance: a unit emitter fills
// exactly the middle half of a 2-unit-high image (its edges on pixel boundaries), 5 or 50
// units away; a perspective camera's would shrink tenfold.
TEST(Camera, OrthographicImageDoesNotShrinkWithDistance) {
    for (float distance : {5.0f, 50.0f}) {
        auto scene = loadSceneFromString(R"({"camera": {"type": "orthographic", "height": 2, "resolution": [16, 16]},
            "sampler": {"type": "independent", "samples": 4},
            "integrator": {"type": "path_tracer_mats", "max_bounces": 0},
            "surfaces": [{"type": "quad", "size": 1, "transform": {"translate": [0, 0, )" +
                                             std::to_string(-distance) + R"(]},
                          "material": {"type": "diffuse_light", "emit": 1}}]})",
                                         "test.json", {false});
        RenderSettings o;
        o.quiet = true;
        RenderStats st;
        Image img = render(scene, o, st);
        for (int y = 0; y < 16; ++y)
            for (int x = 0; x < 16; ++x) {
                bool lit = x >= 4 && x < 12 && y >= 4 && y < 12;
                ASSERT_EQ(img.at(x, y).g, lit ? 1.0f : 0.0f) << "pixel " << x << "," << y << " at " << distance;
            }
    }
}

namespace {

// An environment map with a smooth sky and a soft sun, written to a temp folder.
std::filesystem::path writeSky(const std::string &name, bool constant) {
    auto dir = test::tempDir(name);
    Image sky(64, 32);
    Vec3f sun = normalize(Vec3f(0.5f, 0.7f, 0.3f));
    for (int y = 0; y < 32; ++y)
        for (int x = 0; x < 64; ++x) {
            Vec3f d = EnvironmentMap::uvToDirection({(x + 0.5f) / 64, (y + 0.5f) / 32});
            float s = std::pow(std::max(0.0f, dot(d, sun)), 64.0f) * 40;
            sky.at(x, y) = constant ? Color3(1) : Color3(0.3f + 0.4f * std::max(0.0f, d.y) + s, 0.4f + 0.5f * d.y * d.y + s,
                                                         0.6f + 0.3f * std::max(0.0f, d.y) + 0.8f * s);
        }
    sky.write((dir / "sky.exr").string());
    return dir;
}

Image renderFile(const std::filesystem::path &scene, uint64_t seed) {
    auto s = loadScene(scene.string(), {false});
    s->sampler->setSeed(seed);
    RenderSettings o;
    o.quiet = true;
    RenderStats st;
    return render(s, o, st);
}

}  // namespace

TEST(Furnace, ConstantEnvironmentMapWithMis) {
    for (const char *integrator : {"path_tracer_mis", "path_tracer_nee", "path tracer env map"}) {
        auto dir = writeSky("furnace_env", true);
        test::writeFile(dir / "s.json", std::string(R"({"camera": {"transform": {"from": [0, 0, 4]}, "vfov": 40,
            "resolution": [24, 24]}, "sampler": {"type": "independent", "samples": 16},
            "background": {"type": "envmap", "filename": "sky.exr"},
            "integrator": {"type": ")") + integrator + R"(", "max_bounces": 64},
            "surfaces": [{"type": "sphere", "material": {"type": "lambertian", "albedo": 1}}]})");
        Image img = renderFile(dir / "s.json", 53);
        ImageStats s = stats(img, 1);
        EXPECT_NEAR(s.mean, 1, 4 * s.stderr_ + 1e-4) << integrator;
        EXPECT_LT(s.maxAbsDev, 6 * s.pixelSigma + 1e-3) << integrator;
    }
}

TEST(Furnace, EmittingBoxWithLightSampling) {
    for (const char *integrator : {R"({"type": "path_tracer_nee", "max_bounces": 200})",
                                   R"({"type": "path_tracer_mis", "max_bounces": 200})",
                                   R"({"type": "path_tracer_mis", "max_bounces": 200, "light_sampler": "uniform"})"}) {
        Image img = renderText(furnaceBox(integrator));
        ImageStats s = stats(img, 1);
        EXPECT_NEAR(s.mean, 1, 4 * s.stderr_) << integrator << " sigma " << s.pixelSigma;
        // NEE alone has heavy-tailed noise near the box's edges (area-sampled quads: the
        // geometry term grows as 1/d^2), so only the MIS variants get a per-pixel bound.
        if (std::string(integrator).find("mis") != std::string::npos) {
            EXPECT_LT(s.maxAbsDev, 6 * s.pixelSigma + 1e-3) << integrator;
        }
    }
}

/// Renders `scene` with each integrator (its text replaces INTEGRATOR, or `token`, wherever
/// it occurs, so it may add keys: `volpath", "in_scatter": "forced`) and 4 seeds; every pair must agree per 8x8 block
/// within 5 standard errors. Returns each integrator's summed variance of the mean. By
/// default: BSDF sampling, NEE, MIS and darts' mixture. The blocks compare the average of
/// the colour channels, or each channel on its own with `perChannel`.
std::vector<double> expectEstimatorsAgree(const std::filesystem::path &dir, const std::string &scene,
                                          std::vector<std::string> names = {"path_tracer_mats", "path_tracer_nee",
                                                                            "path_tracer_mis", "path_tracer_mixture"},
                                          const std::string &token = "INTEGRATOR", bool perChannel = false) {
    const int seeds = 4, B = 8;
    const size_t n = names.size();
    std::vector<std::vector<double>> mean(n), var(n);
    std::vector<double> total(n, 0);
    for (size_t k = 0; k < n; ++k) {
        std::string text = scene;
        for (size_t at = text.find(token); at != std::string::npos; at = text.find(token, at + names[k].size()))
            text.replace(at, token.size(), names[k]);
        test::writeFile(dir / "s.json", text);
        std::vector<std::vector<double>> perSeed(seeds);
        int w = 0, h = 0;
        for (int s = 0; s < seeds; ++s) {
            Image img = renderFile(dir / "s.json", 100 + s);
            w = img.width();
            h = img.height();
            const size_t nb = size_t((w / B) * (h / B)), channels = perChannel ? 3 : 1;
            std::vector<double> blocks(nb * channels, 0);
            for (int y = 0; y < h / B * B; ++y)
                for (int x = 0; x < w / B * B; ++x)
                    for (size_t c = 0; c < channels; ++c)
                        blocks[c * nb + size_t((y / B) * (w / B) + x / B)] +=
                            (perChannel ? img.at(x, y)[int(c)] : img.at(x, y).average()) / (B * B);
            perSeed[s] = blocks;
        }
        size_t nb = perSeed[0].size();
        mean[k].assign(nb, 0);
        var[k].assign(nb, 0);
        for (size_t b = 0; b < nb; ++b) {
            for (int s = 0; s < seeds; ++s) mean[k][b] += perSeed[s][b] / seeds;
            for (int s = 0; s < seeds; ++s) var[k][b] += std::pow(perSeed[s][b] - mean[k][b], 2) / (seeds - 1);
            var[k][b] /= seeds;  // variance of the mean
            total[k] += var[k][b];
        }
    }
    // A block where an estimator found no light in any seed (dim blocks that only rare
    // paths reach, for BSDF sampling alone) has no estimate of its variance, so its 5-sigma
    // bound would be the other's alone: such a block is left out while the other's mean
    // there is under 1% of its brightest block's, and at most an eighth of the blocks may be.
    // (Measured: in EstimatorsAgreeWithDirectionalLights one block is lit only by paths
    // that BSDF sampling finds about 6 times in 4 M samples.)
    std::vector<std::vector<bool>> found(n);
    std::vector<double> brightest(n, 0);
    for (size_t k = 0; k < n; ++k) {
        found[k].assign(mean[k].size(), false);
        for (size_t i = 0; i < mean[k].size(); ++i) {
            found[k][i] = var[k][i] > 0 || mean[k][i] != 0;
            brightest[k] = std::max(brightest[k], std::abs(mean[k][i]));
        }
    }
    for (size_t a = 0; a < n; ++a)
        for (size_t b = a + 1; b < n; ++b) {
            size_t unfound = 0, lit = 0;
            for (size_t i = 0; i < mean[a].size(); ++i) {
                if (!found[a][i] && !found[b][i]) continue;  // (black in both: the background)
                lit += found[a][i] && found[b][i];
                if (!found[a][i] && std::abs(mean[b][i]) < 0.01 * brightest[b]) {
                    ++unfound;
                    continue;
                }
                if (!found[b][i] && std::abs(mean[a][i]) < 0.01 * brightest[a]) {
                    ++unfound;
                    continue;
                }
                double se = std::sqrt(var[a][i] + var[b][i]);
                // Many comparisons with 4-seed variance estimates: 5 sigma keeps false alarms rare.
                EXPECT_LE(std::abs(mean[a][i] - mean[b][i]), 5 * se + 2e-3 * mean[a][i])
                    << names[a] << " vs " << names[b] << " block " << i << ": " << mean[a][i] << " vs " << mean[b][i];
            }
            EXPECT_LE(unfound, mean[a].size() / 8) << names[a] << " vs " << names[b] << ": blocks where one found nothing";
            // A render that comes out black in both would agree everywhere: at least half
            // the blocks must be lit in both (the tests below light 62% or more).
            EXPECT_GE(2 * lit, mean[a].size()) << names[a] << " vs " << names[b] << ": only " << lit << " of "
                                               << mean[a].size() << " blocks lit in both";
        }
    return total;
}

// The agreement check cannot pass a render that comes out black: a scene without lights.
void agreeOnABlackScene() {
    expectEstimatorsAgree(test::tempDir("black"), R"({"camera": {"transform": {"from": [0, 1.2, 4], "at": [0, 0.4, 0]},
            "vfov": 40, "resolution": [32, 32]}, "sampler": {"type": "independent", "samples": 4},
            "integrator": {"type": "INTEGRATOR", "max_bounces": 4},
            "surfaces": [{"type": "quad", "size": 8, "material": {"type": "lambertian", "albedo": 0.7},
                          "transform": {"rotate": [-90, 1, 0, 0]}}]})",
                          {"path_tracer_mats", "path_tracer_nee"});
}
TEST(Integrators, EstimatorAgreementFailsOnABlackRender) {
    EXPECT_NONFATAL_FAILURE(agreeOnABlackScene(), "blocks lit in both");
}

// BSDF sampling, NEE, MIS and the mixture are unbiased estimators of the same image: on a
// scene lit by an environment map and an area light, they agree within noise.
TEST(Integrators, MatsNeeAndMisConverge) {
    auto dir = writeSky("converge", false);
    auto var = expectEstimatorsAgree(dir, R"({"camera": {"transform": {"from": [0, 1.2, 4], "at": [0, 0.4, 0]},
            "vfov": 40, "resolution": [32, 32]}, "sampler": {"type": "independent", "samples": 64},
            "background": {"type": "envmap", "filename": "sky.exr", "scale": 0.8},
            "integrator": {"type": "INTEGRATOR", "max_bounces": 4},
            "materials": [{"name": "white", "type": "lambertian", "albedo": 0.7},
                          {"name": "shiny", "type": "phong", "albedo": 0.8, "exponent": 30},
                          {"name": "lamp", "type": "diffuse_light", "emit": 4}],
            "surfaces": [{"type": "quad", "size": 8, "material": "white", "transform": {"rotate": [-90, 1, 0, 0]}},
                         {"type": "sphere", "radius": 0.6, "material": "shiny", "transform": {"translate": [-0.5, 0.6, 0]}},
                         {"type": "sphere", "radius": 0.4, "material": "white", "transform": {"translate": [0.8, 0.4, 0.3]}},
                         {"type": "quad", "size": 1, "material": "lamp",
                          "transform": [{"rotate": [120, 1, 0, 0]}, {"translate": [0.5, 2, 1]}]}]})");
    // MIS is less noisy than BSDF sampling alone on this scene.
    EXPECT_LT(var[2], var[0]);
}

// MIS compensation leaves the directions dimmer than an environment map's mean to the BSDF
// and phase samples: on a sunlit map, over every kind of lobe (anisotropic and rough
// metal, rough glass, plastic, a diffuse sheet lit from behind, a blend, a bump-mapped
// sphere whose shading normals tilt) and a medium lit both directly and by forced
// in-scattering, MIS (compensated) agrees with NEE and with BSDF sampling (full pdfs).
TEST(Integrators, EstimatorsAgreeUnderASunlitMapOnEveryLobe) {
    auto dir = writeSky("converge_lobes", false);
    auto var = expectEstimatorsAgree(dir, R"({"camera": {"transform": {"from": [0, 1.3, 4], "at": [0, 0.4, 0]},
            "vfov": 45, "resolution": [32, 32]}, "sampler": {"type": "independent", "samples": 128},
            "background": {"type": "envmap", "filename": "sky.exr"},
            "integrator": {"type": "INTEGRATOR", "max_bounces": 4},
            "media": [{"name": "haze", "type": "homogeneous", "total": 2, "albedo": 0.8,
                       "phase_function": {"type": "hg", "g": 0.4}}],
            "surfaces": [{"type": "quad", "size": 8, "material": {"type": "lambertian", "albedo": 0.6},
                          "transform": {"rotate": [-90, 1, 0, 0]}},
                         {"type": "sphere", "radius": 0.35, "transform": {"translate": [-1.1, 0.35, 0]},
                          "material": {"type": "rough_conductor", "alpha_u": 0.05, "alpha_v": 0.3, "albedo": 0.9}},
                         {"type": "sphere", "radius": 0.35, "transform": {"translate": [-0.35, 0.35, 0.3]},
                          "material": {"type": "rough_dielectric", "roughness": 0.4, "ior": 1.5}},
                         {"type": "sphere", "radius": 0.35, "transform": {"translate": [0.4, 0.35, 0]},
                          "material": {"type": "rough_plastic", "albedo": [0.7, 0.3, 0.2], "roughness": 0.3}},
                         {"type": "sphere", "radius": 0.35, "transform": {"translate": [1.15, 0.35, 0.3]},
                          "material": {"type": "blend", "amount": 0.5, "a": {"type": "lambertian", "albedo": 0.5},
                                       "b": {"type": "rough_conductor", "roughness": 0.2}}},
                         {"type": "sphere", "radius": 0.3, "transform": {"translate": [0.3, 1.1, -0.6]},
                          "material": {"type": "lambertian", "albedo": 0.7,
                                       "bump_map": {"type": "noise", "scale": 12}, "bump_scale": 0.03}},
                         {"type": "quad", "size": [0.8, 0.6], "transform": [{"rotate": [-60, 0, 1, 0]}, {"translate": [-0.8, 0.9, -0.7]}],
                          "material": {"type": "diffuse_transmission", "reflectance": 0.3, "transmittance": 0.6}},
                         {"type": "sphere", "radius": 0.45, "interior": "haze", "transform": {"translate": [-0.3, 1.2, -0.3]}}]})",
        {"path_tracer_mats", "path_tracer_nee", "path_tracer_mis", "path_tracer_mis\", \"in_scatter\": \"forced"});
    EXPECT_LT(var[2], var[0]);
}

// A colour background is a light that every BSDF sample finds at least as well as uniform
// light samples would: with MIS, light samples leave it to them and all go to the lamp.
// The estimators agree, and MIS has a small part of NEE's variance (measured 0.0044 with
// the background left out; 0.063 when light samples still chose it by its power, which is
// most of the scene's).
TEST(Integrators, MisLeavesAColourBackgroundToBsdfSamples) {
    auto dir = test::tempDir("converge_background");
    auto var = expectEstimatorsAgree(dir, R"({"camera": {"transform": {"from": [0, 1.4, 4], "at": [0, 0.5, 0]},
            "vfov": 45, "resolution": [32, 32]}, "sampler": {"type": "independent", "samples": 128},
            "integrator": {"type": "INTEGRATOR", "max_bounces": 6}, "background": 0.2,
            "surfaces": [{"type": "quad", "size": 8, "material": {"type": "lambertian", "albedo": 0.6},
                          "transform": {"rotate": [-90, 1, 0, 0]}},
                         {"type": "sphere", "radius": 0.4, "material": {"type": "rough_conductor", "roughness": 0.3},
                          "transform": {"translate": [-0.6, 0.4, 0]}},
                         {"type": "sphere", "radius": 0.4, "material": {"type": "lambertian", "albedo": 0.7},
                          "transform": {"translate": [0.6, 0.4, 0]}},
                         {"type": "quad", "size": 1.6, "material": {"type": "diffuse_light", "emit": 2},
                          "transform": [{"rotate": [100, 1, 0, 0]}, {"translate": [0.2, 2.2, 0.6]}]}]})",
        {"path_tracer_mats", "path_tracer_nee", "path_tracer_mis"});
    EXPECT_LT(var[2], 0.02 * var[1]) << var[2] / var[1] << " of NEE's variance";
}

// A large emissive mesh close over a floor, seen from points near it (where its triangles
// are sampled by their solid angles, warped by the receiver's cosine) and far (by area), a
// cone of 24 emitting triangles, and a triangle light on its own: the estimators agree.
TEST(Integrators, EstimatorsAgreeUnderLargeTriangleLights) {
    auto dir = test::tempDir("converge_triangles");
    test::writeFile(dir / "panel.obj", "v -1 0.5 -1\nv 1 0.5 -1\nv 1 0.5 1\nv -1 0.5 1\nf 1 2 3 4\n");
    // A cone of 24 triangles, wound to emit outward.
    std::string cone = "v -1.3 0.9 0.6\n";
    const int n = 24;
    for (int i = 0; i < n; ++i)
        cone += "v " + std::to_string(-1.3 + 0.35 * std::cos(2 * kPi * i / n)) + " 0 " +
                std::to_string(0.6 + 0.35 * std::sin(2 * kPi * i / n)) + "\n";
    for (int i = 0; i < n; ++i) {
        int b = 2 + i, c = 2 + (i + 1) % n;  // (counter-clockwise seen from outside)
        cone += "f 1 " + std::to_string(c) + " " + std::to_string(b) + "\n";
    }
    test::writeFile(dir / "cone.obj", cone);
    expectEstimatorsAgree(dir, R"({"camera": {"transform": {"from": [0, 3.5, 3.5], "at": [0.3, 0.2, 0]},
            "vfov": 45, "resolution": [32, 32]}, "sampler": {"type": "independent", "samples": 64},
            "integrator": {"type": "INTEGRATOR", "max_bounces": 3},
            "materials": [{"name": "white", "type": "lambertian", "albedo": 0.7},
                          {"name": "lamp", "type": "diffuse_light", "emit": 3}],
            "surfaces": [{"type": "quad", "size": 8, "material": "white", "transform": {"rotate": [-90, 1, 0, 0]}},
                         {"type": "sphere", "radius": 0.25, "material": "white", "transform": {"translate": [0.7, 0.25, 1.2]}},
                         {"type": "mesh", "filename": "panel.obj", "material": "lamp"},
                         {"type": "mesh", "filename": "cone.obj", "material": "lamp"},
                         {"type": "triangle", "positions": [[1.6, 0, -0.5], [2.4, 0, -0.5], [1.6, 1.5, -0.5]],
                          "material": "lamp"}]})");
}

// What darts' exporter writes: a tinted `transparent` pane (its shadow tinted: shadow rays
// cross it), a cut-out leaf (a mix with `transparent`), a `transparent` boundary around smoke, Oren-Nayar `diffuse`, `add`, `mix`, a
// `two sided` `emission` lamp and a glass ball with its own reflectance and transmittance.
TEST(Integrators, EstimatorsAgreeOnExporterMaterials) {
    auto dir = test::tempDir("converge_exporter");
    auto var = expectEstimatorsAgree(dir, R"({"camera": {"transform": {"from": [0, 1.4, 4], "at": [0, 0.5, 0]},
            "vfov": 45, "resolution": [32, 32]}, "sampler": {"type": "independent", "samples": 96},
            "integrator": {"type": "INTEGRATOR", "max_bounces": 4},
            "background": {"type": "background", "color": 0.2},
            "media": [{"type": "homogeneous", "name": "smoke", "albedo": 0.7, "total": 4, "real fraction": 1}],
            "materials": [{"name": "floor", "type": "diffuse", "color": 0.7, "roughness": 0.8},
                          {"name": "pane", "type": "transparent", "color": [0.9, 0.4, 0.2]},
                          {"name": "cloud", "type": "transparent", "interior medium": "smoke"},
                          {"name": "coat", "type": "add", "a": {"type": "diffuse", "color": 0.4},
                           "b": {"type": "phong", "color": 0.3, "exponent": 20}},
                          {"name": "mixed", "type": "mix", "factor": 0.5, "a": {"type": "diffuse", "color": 0.6},
                           "b": {"type": "rough conductor", "color": 0.8, "roughness": 0.4}},
                          {"name": "glass", "type": "dielectric", "reflectance": 1, "transmittance": [0.6, 0.9, 0.7]},
                          {"name": "lamp", "type": "two sided", "both sides": {"type": "emission", "color": 6}}],
            "surfaces": [{"type": "quad", "size": 8, "material": "floor", "transform": {"rotate": [-90, 1, 0, 0]}},
                         {"type": "quad", "size": [1.2, 1], "material": "pane",
                          "transform": [{"rotate": [-70, 1, 0, 0]}, {"translate": [0.2, 1.2, 0.3]}]},
                         {"type": "quad", "size": [0.6, 0.8], "transform": [{"rotate": [60, 0, 1, 0]}, {"translate": [-1.3, 0.9, -0.6]}],
                          "material": {"type": "mix", "factor": 0.6, "a": {"type": "transparent"},
                                       "b": {"type": "diffuse", "color": [0.3, 0.6, 0.2]}}},
                         {"type": "sphere", "radius": 0.4, "material": "cloud", "transform": {"translate": [-1, 0.4, 0.4]}},
                         {"type": "sphere", "radius": 0.35, "material": "coat", "transform": {"translate": [0.2, 0.35, 0]}},
                         {"type": "sphere", "radius": 0.35, "material": "mixed", "transform": {"translate": [1.1, 0.35, -0.2]}},
                         {"type": "sphere", "radius": 0.3, "material": "glass", "transform": {"translate": [-0.2, 0.3, 1]}},
                         {"type": "quad", "size": 0.8, "material": "lamp",
                          "transform": [{"rotate": [100, 1, 0, 0]}, {"translate": [0.2, 2.2, 0.6]}]}]})");
    EXPECT_LT(var[2], var[0]);
}

// darts' mixture draws a direction toward one light that may pass through another first
// (a small lamp hangs below a big one and hides part of it): its density counts both. A
// point light, which no direction finds, gets a light sample of its own.
TEST(Integrators, MixtureCountsEveryLightAlongADirection) {
    auto dir = test::tempDir("converge_mixture");
    expectEstimatorsAgree(dir, R"({"camera": {"transform": {"from": [0, 1.2, 3.5], "at": [0, 0.6, 0]},
            "vfov": 45, "resolution": [32, 32]}, "sampler": {"type": "independent", "samples": 128},
            "integrator": {"type": "INTEGRATOR", "max_bounces": 3},
            "surfaces": [{"type": "quad", "size": 8, "material": {"type": "diffuse", "color": 0.7},
                          "transform": {"rotate": [-90, 1, 0, 0]}},
                         {"type": "sphere", "radius": 0.3, "material": {"type": "diffuse", "color": 0.5},
                          "transform": {"translate": [0.6, 0.3, 0]}},
                         {"type": "quad", "size": 2, "material": {"type": "diffuse_light", "emit": 2},
                          "transform": [{"rotate": [90, 1, 0, 0]}, {"translate": [0, 2.5, 0]}]},
                         {"type": "quad", "size": 0.8, "material": {"type": "diffuse_light", "emit": 4},
                          "transform": [{"rotate": [90, 1, 0, 0]}, {"translate": [-0.2, 1.8, 0]}]},
                         {"type": "point light", "position": [1, 1.2, 1], "power": 10, "radius": 0.1}]})",
                          {"path_tracer_mis", "path_tracer_mixture"});
}

// The same with narrow (20 degree) tilted directional_light cones on a quad and a sphere.
TEST(Integrators, EstimatorsAgreeWithDirectionalLights) {
    auto dir = test::tempDir("converge_dir");
    auto var = expectEstimatorsAgree(dir, R"({"camera": {"transform": {"from": [0, 1.5, 4], "at": [0, 0.3, 0]},
            "vfov": 45, "resolution": [32, 32]}, "sampler": {"type": "independent", "samples": 128},
            "integrator": {"type": "INTEGRATOR", "max_bounces": 3},
            "materials": [{"name": "white", "type": "lambertian", "albedo": 0.7},
                          {"name": "lamp", "type": "directional_light", "emit": 20, "direction": [0.3, -1, 0.2], "angle": 20},
                          {"name": "ball", "type": "directional_light", "emit": 15, "direction": [-0.5, -1, 0], "angle": 20,
                           "falloff": 5}],
            "surfaces": [{"type": "quad", "size": 8, "material": "white", "transform": {"rotate": [-90, 1, 0, 0]}},
                         {"type": "sphere", "radius": 0.4, "material": "white", "transform": {"translate": [0, 0.4, 0]}},
                         {"type": "quad", "size": 0.8, "material": "lamp",
                          "transform": [{"rotate": [90, 1, 0, 0]}, {"translate": [-0.6, 2, 0]}]},
                         {"type": "sphere", "radius": 0.25, "material": "ball", "transform": {"translate": [1, 1.5, 0.5]}}]})");
    EXPECT_LT(var[2], var[0]);
}

// A medium in a sphere over a floor, under a quad light: the scene of the media agreement
// tests. `media` is the "media" list (its medium named smoke), `spp` the samples per pixel.
std::string mediumInSphereScene(const std::string &media, float radius, int spp = 64) {
    return R"({"camera": {"transform": {"from": [0, 1.2, 4], "at": [0, 0.5, 0]},
            "vfov": 40, "resolution": [32, 32]}, "sampler": {"type": "independent", "samples": )" + std::to_string(spp) + R"(},
            "integrator": {"type": "INTEGRATOR", "max_bounces": 6}, "background": 0.2, "media": )" + media + R"(,
            "surfaces": [{"type": "quad", "size": 8, "transform": {"rotate": [-90, 1, 0, 0]},
                          "material": {"type": "lambertian", "albedo": 0.6}},
                         {"type": "sphere", "radius": )" + std::to_string(radius) + R"(, "interior": "smoke",
                          "transform": {"translate": [0, 0.7, 0]}},
                         {"type": "quad", "size": 1.5, "material": {"type": "diffuse_light", "emit": 5},
                          "transform": [{"rotate": [90, 1, 0, 0]}, {"translate": [0.5, 2.5, 0.5]}]}]})";
}

// With media: phase-function sampling alone, NEE and MIS (light sampling at scattering
// events, or forced once per medium segment) converge to the same image (a chromatic,
// forward-scattering medium in a sphere and a box-shaped interface).
TEST(Integrators, EstimatorsAgreeInMedia) {
    auto dir = test::tempDir("converge_media");
    auto var = expectEstimatorsAgree(dir, mediumInSphereScene(R"([{"name": "smoke", "type": "homogeneous",
            "total": [1.5, 1, 0.6], "albedo": 0.8, "phase_function": {"type": "hg", "g": 0.5}}])", 0.6f),
        {"path_tracer_mats", "path_tracer_nee", "volpath", "path_tracer_nee\", \"in_scatter\": \"forced",
         "volpath\", \"in_scatter\": \"forced", "path_tracer_mixture"});
    EXPECT_LT(var[2], var[0]);
    EXPECT_LT(var[4], var[0]);
}

/// The mean over pixels and colour channels of `scene` rendered with `seeds` seeds, and the
/// variance of that mean (from the spread between seeds).
std::pair<double, double> imageMean(const std::filesystem::path &dir, const std::string &scene, int seeds) {
    test::writeFile(dir / "s.json", scene);
    std::vector<double> m;
    for (int seed = 0; seed < seeds; ++seed) {
        Image img = renderFile(dir / "s.json", 200 + seed);
        double sum = 0;
        for (int y = 0; y < img.height(); ++y)
            for (int x = 0; x < img.width(); ++x) sum += img.at(x, y).average();
        m.push_back(sum / (img.width() * img.height()));
    }
    double mu = 0, var = 0;
    for (double v : m) mu += v / m.size();
    for (double v : m) var += (v - mu) * (v - mu) / (m.size() - 1);
    return {mu, var / m.size()};
}

// Fog around a one-sided light made of triangles, close above the camera: forced
// in-scattering's phase samples that reach the light must see its emitting side as
// intersect() does (the scene sets a hit's shading frame, not every shape: a first version
// left it unset for meshes and took the light's side by chance, 3% too dark here). The
// image means of forced and plain MIS in-scattering agree within 4 standard errors (about
// 0.5% each, from 6 seeds).
TEST(Integrators, ForcedInScatteringSeesTheEmittingSideOfATriangleLight) {
    auto dir = test::tempDir("fog_tri");
    auto scene = [](const char *inScatter) {
        return std::string(R"({"camera": {"transform": {"from": [0, -0.5, 3], "at": [0, 0, 0]},
            "vfov": 40, "resolution": [32, 32]}, "sampler": {"type": "independent", "samples": 64},
            "integrator": {"type": "volpath", "max_bounces": 4, "in_scatter": ")") + inScatter + R"("},
            "media": [{"name": "fog", "type": "homogeneous", "total": 0.5, "albedo": 0.9}],
            "materials": [{"name": "lamp", "type": "diffuse_light", "emit": 4}],
            "surfaces": [{"type": "triangle", "material": "lamp", "positions": [[-1, 1, -1], [1, 1, -1], [1, 1, 1]]},
                         {"type": "triangle", "material": "lamp", "positions": [[-1, 1, -1], [1, 1, 1], [-1, 1, 1]]},
                         {"type": "sphere", "radius": 10, "interior": "fog"}]})";
    };
    auto [forced, varF] = imageMean(dir, scene("forced"), 6);
    auto [plain, varP] = imageMean(dir, scene("mis"), 6);
    EXPECT_NEAR(forced, plain, 4 * std::sqrt(varF + varP)) << "forced " << forced << ", mis " << plain;
    EXPECT_LT(std::sqrt(varF + varP), 0.01 * plain);  // precise enough to see a 3% bias
}

// Two fog-filled cubes (OBJ meshes) on a floor under a small sphere light: light sampling
// through the cubes' faces and phase sampling alone give the same image mean. Shadow rays
// once re-spawned past each face about 2.5e-4 off their line, so that their end, 1e-4 short
// of the light, often fell inside the sphere: 1.1% too dark here (the image means were
// 0.258 and 0.261), 4% with the cubes higher up.
TEST(Integrators, ShadowRaysThroughMeshBoundariesReachASphereLight) {
    auto dir = test::tempDir("fog_cubes");
    test::writeFile(dir / "cube.obj", "v -0.5 -0.5 -0.5\nv 0.5 -0.5 -0.5\nv 0.5 0.5 -0.5\nv -0.5 0.5 -0.5\n"
                                      "v -0.5 -0.5 0.5\nv 0.5 -0.5 0.5\nv 0.5 0.5 0.5\nv -0.5 0.5 0.5\n"
                                      "f 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 4 8 7 3\nf 1 5 8 4\nf 2 3 7 6\n");
    auto scene = [&](const char *integrator, int spp) {
        return std::string(R"({"camera": {"transform": {"from": [0, 1, 4], "at": [0, 0.3, 0]}, "vfov": 40,
            "resolution": [32, 32]}, "sampler": {"type": "independent", "samples": )") + std::to_string(spp) + R"(},
            "integrator": {"type": ")" + integrator + R"(", "max_bounces": 6}, "background": 0.3,
            "media": [{"name": "fog", "type": "homogeneous", "total": 2, "albedo": 0.8}],
            "surfaces": [{"type": "quad", "size": 8, "transform": {"rotate": [-90, 1, 0, 0]},
                          "material": {"type": "lambertian", "albedo": 0.6}},
                         {"type": "mesh", "filename": "cube.obj", "interior": "fog", "transform": {"translate": [-0.7, 0.6, 0]}},
                         {"type": "mesh", "filename": "cube.obj", "interior": "fog", "transform": {"translate": [0.7, 0.6, 0]}},
                         {"type": "sphere", "radius": 0.3, "material": {"type": "diffuse_light", "emit": 10},
                          "transform": {"translate": [0, 2, 1]}}]})";
    };
    auto [nee, varN] = imageMean(dir, scene("volpath", 64), 8);
    auto [mats, varM] = imageMean(dir, scene("path_tracer_mats", 256), 8);
    EXPECT_NEAR(nee, mats, 4 * std::sqrt(varN + varM)) << "volpath " << nee << ", phase sampling alone " << mats;
    EXPECT_LT(std::sqrt(varN + varM), 0.0025 * mats);  // precise enough to see a 1% bias
}

// A heterogeneous medium (a chromatic 3x3x3 grid with empty cells, in a rotated box
// inside a sphere): phase sampling alone, NEE, MIS (forced in-scattering asked for, which
// falls back to light sampling at real events in a grid) and the mixture agree.
TEST(Integrators, EstimatorsAgreeInHeterogeneousMedia) {
    auto dir = test::tempDir("converge_grid");
    auto var = expectEstimatorsAgree(dir, mediumInSphereScene(R"([{"name": "smoke", "type": "heterogeneous",
            "total": [3, 2, 1.2], "albedo": 0.8,
            "resolution": [3, 3, 3], "values": [0, 1, 2, 0.5, 0, 3, 1, 1, 0, 2, 0, 1, 0, 4, 0.2, 1, 2, 0,
                                                3, 0.5, 0, 0, 1, 2, 1.5, 0, 1],
            "bounds": [[-0.5, -0.5, -0.5], [0.5, 0.5, 0.5]],
            "transform": [{"rotate": [30, 0.2, 1, 0.3]}, {"translate": [0, 0.7, 0]}],
            "phase_function": {"type": "hg", "g": 0.5}}])", 0.9f),
        {"path_tracer_mats", "path_tracer_nee", "volpath", "volpath\", \"in_scatter\": \"forced", "path_tracer_mixture"});
    EXPECT_LT(var[2], var[0]);
}

// A grid of one constant density is the homogeneous medium: delta tracking and ratio
// tracking against the closed forms, channel by channel (the medium is chromatic).
TEST(Integrators, ConstantGridRendersAsTheHomogeneousMedium) {
    auto dir = test::tempDir("converge_constant_grid");
    std::string scene = mediumInSphereScene(R"([{"total": [1.5, 1, 0.6], "albedo": 0.8,
            "phase_function": {"type": "hg", "g": 0.5}, "type": "MEDIUM"}])", 0.6f, 256);
    scene.replace(scene.find("INTEGRATOR"), 10, "volpath");
    expectEstimatorsAgree(dir, scene,
        {"homogeneous\", \"name\": \"smoke",
         "heterogeneous\", \"resolution\": [1, 1, 1], \"values\": [1], \"bounds\": [[-0.7, 0, -0.7], [0.7, 1.4, 0.7]], \"name\": \"smoke"},
        "MEDIUM", true);
}

// Haze around small lights (a sphere light and a point light inside the medium): the
// forced in-scattering estimate with and without its equiangular technique, with one light
// per sample or all lights ("all"), and light sampling at real scattering events, converge
// to the same image; equiangular sampling is the less noisy near the lights.
TEST(Integrators, EquiangularAndAllLightsAgreeInHaze) {
    auto dir = test::tempDir("converge_haze");
    auto var = expectEstimatorsAgree(dir, R"({"camera": {"transform": {"from": [0, 0.8, 3], "at": [0, 0.6, 0]},
            "vfov": 40, "resolution": [32, 32]}, "sampler": {"type": "independent", "samples": 64},
            "integrator": {"type": "INTEGRATOR", "max_bounces": 4}, "background": 0.1,
            "media": [{"name": "haze", "type": "homogeneous", "total": [0.6, 0.5, 0.4], "albedo": 0.9,
                       "phase_function": {"type": "hg", "g": 0.3}}],
            "surfaces": [{"type": "quad", "size": 6, "transform": {"rotate": [-90, 1, 0, 0]},
                          "material": {"type": "lambertian", "albedo": 0.5}},
                         {"type": "sphere", "radius": 1.4, "interior": "haze", "transform": {"translate": [0, 0.6, 0]}},
                         {"type": "sphere", "radius": 0.04, "material": {"type": "diffuse_light", "emit": 300},
                          "transform": {"translate": [-0.3, 0.7, 0.2]}},
                         {"type": "point light", "position": [0.4, 0.5, -0.2], "intensity": 0.4}]})",
        {"volpath\", \"equiangular\": false, \"in_scatter\": \"forced",
         "volpath\", \"in_scatter\": \"forced",
         "volpath\", \"in_scatter\": \"forced\", \"light_sampler\": \"all",
         "path_tracer_nee\", \"in_scatter\": \"forced",
         "volpath",
         "volpath\", \"in_scatter\": \"forced\", \"light_sampler\": \"bvh"});
    EXPECT_LT(var[1], 0.7 * var[0]) << "variance with equiangular " << var[1] << ", without " << var[0];  // against transmittance sampling alone
}

// Many small lights over a floor (and a spot and a point light): the BVH light sampler,
// which spends each point's light samples mostly on the lights near it, agrees with choosing by power (with MIS, with NEE
// alone, whose emission hit by BSDF samples counts only if no light could be drawn, and
// with the mixture) and is less noisy.
TEST(Integrators, BvhLightSamplerAgreesAndIsLessNoisy) {
    auto dir = test::tempDir("converge_bvh");
    std::string lights;
    for (int i = 0; i < 16; ++i) {
        float x = -3 + 2.0f * float(i % 4), z = -3 + 2.0f * float(i / 4);
        // (facing down, so that the camera above sees their dark backs: the noise compared
        // is that of the light they cast, not of pixels that catch a light or not)
        lights += R"(, {"type": "quad", "size": 0.15, "material": {"type": "diffuse_light", "emit": )" +
                  std::to_string(200 + 50 * (i % 3)) + R"(}, "transform": [{"rotate": [90, 1, 0, 0]}, {"translate": [)" +
                  std::to_string(x) + ", 0.3, " + std::to_string(z) + "]}]}";
    }
    auto var = expectEstimatorsAgree(dir, R"({"camera": {"transform": {"from": [0, 5, 5], "at": [0, 0, 0]},
            "vfov": 50, "resolution": [32, 32]}, "sampler": {"type": "independent", "samples": 128},
            "integrator": {"type": "INTEGRATOR", "max_bounces": 2}, "background": 0.05,
            "surfaces": [{"type": "quad", "size": 10, "transform": {"rotate": [-90, 1, 0, 0]},
                          "material": {"type": "lambertian", "albedo": 0.6}},
                         {"type": "quad", "size": 0.6, "transform": [{"rotate": [90, 1, 0, 0]}, {"translate": [1, 1.5, 0]}],
                          "material": {"type": "diffuse_light", "emit": 5}},
                         {"type": "spot light", "position": [-1, 2, 1], "direction": [0.3, -1, 0], "intensity": 6,
                          "cutoff_angle": 25, "cutoff_blur": 0.3},
                         {"type": "point light", "position": [2, 0.5, -2], "intensity": 0.6})" + lights + "]}",
        {"path_tracer_mis", "path_tracer_mis\", \"light_sampler\": \"bvh", "path_tracer_nee\", \"light_sampler\": \"bvh",
         "path_tracer_mixture\", \"light_sampler\": \"bvh"});
    EXPECT_LT(var[1], 0.5 * var[0]) << "variance by BVH " << var[1] << ", by power " << var[0];
}

// "regularize" (pbrt-v4's path regularisation): a wall lit by a small bright light's glint
// off a glossy floor. Surfaces seen directly are untouched (the same image, bit for bit,
// with direct light only); after a diffuse bounce the glossy floor is widened, which lowers
// the variance of that glint's light a lot for a small bias.
TEST(Integrators, RegularizeTamesGlintsSeenAfterADiffuseBounce) {
    auto dir = test::tempDir("regularize");
    // The light and its mirror image in the floor are outside the camera's view.
    const std::string scene = R"({"camera": {"transform": {"from": [0, 1.6, 3.5], "at": [0, 0.9, -1]},
            "vfov": 50, "resolution": [24, 24]}, "sampler": {"type": "independent", "samples": 32},
            "integrator": {"type": "path_tracer_mis", "max_bounces": BOUNCES, "regularize": REG}, "background": 0,
            "surfaces": [{"type": "quad", "size": 6, "transform": {"rotate": [-90, 1, 0, 0]},
                          "material": {"type": "rough_conductor", "albedo": 0.9, "roughness": 0.15}},
                         {"type": "quad", "size": [6, 3], "transform": {"translate": [0, 1.5, -1]},
                          "material": {"type": "lambertian", "albedo": 0.8}},
                         {"type": "sphere", "radius": 0.03, "material": {"type": "diffuse_light", "emit": 2000},
                          "transform": {"translate": [0, 0.3, 2.5]}}]})";
    auto renderWith = [&](const char *bounces, const char *reg, uint64_t seed) {
        std::string text = scene;
        text.replace(text.find("BOUNCES"), 7, bounces);
        text.replace(text.find("REG"), 3, reg);
        test::writeFile(dir / "s.json", text);
        return renderFile(dir / "s.json", seed);
    };
    Image a = renderWith("1", "false", 7), b = renderWith("1", "true", 7);
    for (size_t i = 0; i < a.pixels().size(); ++i) ASSERT_EQ(a.pixels()[i], b.pixels()[i]) << "pixel " << i;
    // Variance of the image mean over seeds, and the mean, for each setting.
    auto measure = [&](const char *reg) {
        const int seeds = 6;
        double sum = 0, pixVar = 0;
        std::vector<Image> imgs;
        for (int k = 0; k < seeds; ++k) imgs.push_back(renderWith("3", reg, 200 + k));
        for (const Image &img : imgs) sum += stats(img, 0).mean / seeds;
        for (size_t i = 0; i < imgs[0].pixels().size(); ++i) {
            double m = 0, m2 = 0;
            for (const Image &img : imgs) m += img.pixels()[i].average() / seeds;
            for (const Image &img : imgs) m2 += std::pow(img.pixels()[i].average() - m, 2) / (seeds - 1);
            pixVar += m2;
        }
        return std::pair<double, double>(sum, pixVar);
    };
    auto [meanPlain, varPlain] = measure("false");
    auto [meanReg, varReg] = measure("true");
    EXPECT_LT(varReg, 0.5 * varPlain) << "summed pixel variance " << varReg << " with, " << varPlain << " without";
    EXPECT_NEAR(meanReg, meanPlain, 0.1 * meanPlain);  // biased, but not by much
}

// A room lit by the sky through a window: with the window as a portal of the environment
// map, the image is the same within noise, and less noisy.
TEST(Integrators, EnvironmentPortalChangesNoiseNotTheImage) {
    auto dir = writeSky("converge_portal", false);
    auto var = expectEstimatorsAgree(dir, R"({"camera": {"transform": {"from": [0, 1, -0.9], "at": [0, 0.8, 1]},
            "vfov": 75, "resolution": [32, 32]}, "sampler": {"type": "independent", "samples": 64},
            "background": {"type": "envmap", "filename": "sky.exr"PORTAL},
            "integrator": {"type": "path_tracer_mis", "max_bounces": 4},
            "materials": [{"name": "white", "type": "lambertian", "albedo": 0.7}],
            "surfaces": [
              {"type": "quad", "size": 2, "material": "white", "transform": [{"rotate": [-90, 1, 0, 0]}]},
              {"type": "quad", "size": 2, "material": "white", "transform": [{"rotate": [90, 1, 0, 0]}, {"translate": [0, 2, 0]}]},
              {"type": "quad", "size": 2, "material": "white", "transform": [{"rotate": [90, 0, 1, 0]}, {"translate": [-1, 1, 0]}]},
              {"type": "quad", "size": 2, "material": "white", "transform": [{"rotate": [-90, 0, 1, 0]}, {"translate": [1, 1, 0]}]},
              {"type": "quad", "size": 2, "material": "white", "transform": {"translate": [0, 1, -1]}},
              {"type": "quad", "size": [0.5, 2], "material": "white", "transform": {"translate": [-0.75, 1, 1]}},
              {"type": "quad", "size": [0.5, 2], "material": "white", "transform": {"translate": [0.75, 1, 1]}},
              {"type": "quad", "size": [1, 0.8], "material": "white", "transform": {"translate": [0, 0.4, 1]}},
              {"type": "quad", "size": [1, 0.4], "material": "white", "transform": {"translate": [0, 1.8, 1]}}]})",
        {"", R"(, "portal": [[-0.5, 0.8, 1], [0.5, 0.8, 1], [0.5, 1.6, 1], [-0.5, 1.6, 1]])"}, "PORTAL");
    EXPECT_LT(var[1], 0.5 * var[0]) << var[1] / var[0];
}

// Rays leave a surface from the error bound of the hit point (core/interaction.h), so the
// image of things that touch (a box resting on a floor, a sphere against a wall and the
// floor) does not depend on where the scene is: the same scene moved 1000 units from the
// origin, where a float's spacing is 6e-5, renders the same within noise. (With rays
// offset by 1e-4 (1 + |p|), as before, it does not: the sphere's contacts leak light.)
TEST(Integrators, ContactsDoNotMoveWithTheScene) {
    auto dir = test::tempDir("contacts");
    test::writeFile(dir / "cube.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\n"
                                      "f 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 4 8 7 3\nf 1 5 8 4\nf 2 3 7 6\n");
    test::writeFile(dir / "wall.obj", "v -4 -4 0\nv 4 -4 0\nv 4 4 0\nv -4 4 0\nf 1 2 3 4\n");
    expectEstimatorsAgree(dir, R"({"camera": {"transform": [{"from": [0, 0.9, 2.4], "at": [0, 0.3, -0.5]},
            {"translate": OFFSET}], "vfov": 40, "resolution": [48, 32]},
            "sampler": {"type": "independent", "samples": 64},
            "integrator": {"type": "path_tracer_mis", "max_bounces": 6},
            "materials": [{"name": "white", "type": "lambertian", "albedo": 0.7}],
            "surfaces": [
                {"type": "quad", "size": 8, "material": "white", "transform": [{"rotate": [-90, 1, 0, 0]}, {"translate": OFFSET}]},
                {"type": "mesh", "filename": "wall.obj", "material": "white", "transform": [{"translate": [0, 0, -1]}, {"translate": OFFSET}]},
                {"type": "mesh", "filename": "cube.obj", "material": "white",
                 "transform": [{"scale": 0.5}, {"rotate": [30, 0, 1, 0]}, {"translate": [-0.7, 0, -0.2]}, {"translate": OFFSET}]},
                {"type": "sphere", "radius": 0.3, "material": "white", "transform": [{"translate": [0.55, 0.3, -0.7]}, {"translate": OFFSET}]},
                {"type": "quad", "size": 1.5, "material": {"type": "diffuse_light", "emit": 6},
                 "transform": [{"rotate": [90, 1, 0, 0]}, {"translate": [0.3, 2.5, 0.2]}, {"translate": OFFSET}]}]})",
                          {"[0, 0, 0]", "[1000, 0, 1000]"}, "OFFSET");
}
