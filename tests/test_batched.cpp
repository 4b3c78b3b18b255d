// The batched renderer (integrators/batched_path.h) against the one-path loop: the same
// random numbers in the same order per camera sample, so the same image, save for the
// rare hit that Embree's packet kernels round differently from its single-ray ones; the
// same image for any thread count; and the fallback for what it does not support.
#include <gtest/gtest.h>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include "integrators/integrator.h"
#include "render/renderer.h"
#include "tests/helpers.h"

using namespace musa;

namespace {

std::vector<std::string> exampleScenes() {
    std::vector<std::string> files;
    for (auto &e : std::filesystem::recursive_directory_iterator(std::string(MUSA_SOURCE_DIR) + "/scenes"))
        if (test::isSceneFile(e.path())) files.push_back(e.path().string());
    files.push_back(std::string(MUSA_SOURCE_DIR) + "/bench/envmap_sphere.json");
    std::sort(files.begin(), files.end());
    return files;
}

Image renderWith(const LoadedScene &s, bool batched, int threads, RenderStats &st, int width = 32, int spp = 2) {
    RenderSettings o;
    o.width = width;
    o.height = std::max(1, width * s->camera.height() / s->camera.width());
    o.spp = spp;
    o.quiet = true;
    o.threads = threads;
    o.batched = batched;
    return render(s, o, st);
}

/// Pixels of a and b whose values differ in any bit.
size_t differingPixels(const Image &a, const Image &b) {
    size_t n = 0;
    for (size_t i = 0; i < a.pixels().size(); ++i) {
        const Color3 &x = a.pixels()[i], &y = b.pixels()[i];
        n += x.r != y.r || x.g != y.g || x.b != y.b;
    }
    return n;
}

}  // namespace

// Every example scene: where the batched renderer takes it, the two loops agree pixel for
// pixel (at most one pixel in a hundred may differ, by a hit rounded otherwise, and the
// image means then agree to 1%), and they trace the same number of rays.
TEST(Batched, SameImageAsOnePathOnEveryExample) {
    int batchedScenes = 0;
    for (const std::string &f : exampleScenes()) {
        SCOPED_TRACE(f);
        LoadedScene s = loadScene(f, {false});
        RenderStats one, many;
        Image a = renderWith(s, false, 0, one);
        Image b = renderWith(s, true, 0, many);
        EXPECT_FALSE(one.batched);
        const std::string refusal = s.integrator->prepare(*s.scene)->batchRefusal(*s.scene);
        EXPECT_EQ(many.batched, refusal.empty()) << refusal;
        if (!many.batched) continue;
        ++batchedScenes;
        const size_t differ = differingPixels(a, b);
        std::printf("%s: batched, %zu of %zu pixels differ\n", f.c_str(), differ, a.pixels().size());
        EXPECT_LE(differ, a.pixels().size() / 100) << differ << " of " << a.pixels().size() << " pixels differ";
        if (differ) {
            double ma = 0, mb = 0;
            for (size_t i = 0; i < a.pixels().size(); ++i) {
                ma += a.pixels()[i].r + a.pixels()[i].g + a.pixels()[i].b;
                mb += b.pixels()[i].r + b.pixels()[i].g + b.pixels()[i].b;
            }
            EXPECT_NEAR(mb, ma, 0.01 * ma);
        } else {
            EXPECT_EQ(one.rays, many.rays);
            EXPECT_EQ(one.shadowRays, many.shadowRays);
        }
        EXPECT_EQ(one.invalidSamples, many.invalidSamples);
    }
    // The kitchen, the Cornell box, the environment-lit sphere and the material scenes
    // at least.
    EXPECT_GE(batchedScenes, 10);
}

TEST(Batched, SameImageForAnyThreadCount) {
    auto s = loadScene(std::string(MUSA_SOURCE_DIR) + "/scenes/cornell_box.json", {false});
    RenderStats st1, st2, st5;
    Image a = renderWith(s, true, 1, st1, 40, 8);
    Image b = renderWith(s, true, 2, st2, 40, 8);
    Image c = renderWith(s, true, 5, st5, 40, 8);
    ASSERT_TRUE(st1.batched);
    EXPECT_TRUE(test::sameBits(a, b));
    EXPECT_TRUE(test::sameBits(a, c));
    EXPECT_EQ(st1.rays, st2.rays);
    EXPECT_EQ(st1.rays, st5.rays);
}

// Media (with forced in-scattering, as in the kitchen) and several light samples per vertex
// are batched too, and agree; other integrators fall back to the one-path loop.
TEST(Batched, MediaAndAllLightsAgreeOthersFallBack) {
    for (const char *name : {"scenes/media/blue_media.json", "scenes/kitchen/kitchen.json"}) {
        SCOPED_TRACE(name);
        auto media = loadScene(std::string(MUSA_SOURCE_DIR) + "/" + name, {false});
        RenderStats one, many;
        Image a = renderWith(media, false, 0, one, 24, 2);
        Image b = renderWith(media, true, 0, many, 24, 2);
        EXPECT_TRUE(many.batched);
        EXPECT_LE(differingPixels(a, b), a.pixels().size() / 100);
    }

    // "all": a light sample of each of the Cornell box's lights at every vertex, whose
    // values the batched loop adds one by one (the one-path loop adds their sum): the same
    // up to rounding.
    const std::string cbox = std::string(MUSA_SOURCE_DIR) + "/scenes/cornell_box.json";
    std::string text = test::readFile(cbox);
    const size_t at = text.find("\"path_tracer_mis\"");
    ASSERT_NE(at, std::string::npos);
    text.insert(at + 17, ", \"light_sampler\": \"all\"");
    auto all = loadSceneFromString(text, cbox, {false});
    RenderStats one, many;
    Image a = renderWith(all, false, 0, one, 24, 2);
    Image b = renderWith(all, true, 0, many, 24, 2);
    EXPECT_TRUE(many.batched);
    EXPECT_EQ(one.shadowRays, many.shadowRays);
    for (size_t i = 0; i < a.pixels().size(); ++i)
        for (int c = 0; c < 3; ++c) EXPECT_NEAR(b.pixels()[i][c], a.pixels()[i][c], 1e-5f * (1 + a.pixels()[i][c]));

    text = test::readFile(cbox);
    const std::string mis = "\"path_tracer_mis\", \"max_bounces\": 6";
    ASSERT_NE(text.find(mis), std::string::npos);
    text.replace(text.find(mis), mis.size(), "\"ao\"");
    auto ao = loadSceneFromString(text, cbox, {false});
    EXPECT_EQ(ao.integrator->prepare(*ao.scene)->batchRefusal(*ao.scene), "this integrator");
    renderWith(ao, true, 0, many, 16, 1);
    EXPECT_FALSE(many.batched);
}

// Each strategy of the path tracer, batched, against itself one path at a time, on a scene
// with mirrors, glass, glossy and diffuse spheres and an area light (every branch of a
// vertex: emission after a specular bounce, light samples blocked and not, Russian
// roulette after 16 bounces).
TEST(Batched, EveryStrategyAgrees) {
    const std::string scene = std::string(MUSA_SOURCE_DIR) + "/scenes/materials.json";
    const std::string base = test::readFile(scene);
    for (const char *type : {"path_tracer_mats", "path_tracer_nee", "path_tracer_mis", "path_tracer_mixture"}) {
        SCOPED_TRACE(type);
        std::string text = base;
        text.replace(text.find("path_tracer_mats"), 16, type);
        auto s = loadSceneFromString(text, scene, {false});
        RenderStats one, many;
        Image a = renderWith(s, false, 0, one, 48, 4);
        Image b = renderWith(s, true, 0, many, 48, 4);
        ASSERT_TRUE(many.batched);
        EXPECT_LE(differingPixels(a, b), a.pixels().size() / 100);
    }
}
