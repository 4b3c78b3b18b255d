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
#include "render/tile_queue.h"
#include "samplers/sampler.h"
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

namespace {
/// A sampler that records the pixel sample it was started on.
class RecordingSampler final : public Sampler {
public:
    RecordingSampler() : Sampler(1, 0) {}
    std::unique_ptr<Sampler> clone() const override { return std::make_unique<RecordingSampler>(*this); }
    const char *name() const override { return "recording"; }
    void startPixelSample(int px, int py, int index) override { x = px, y = py, s = index; }
    float next1D() override { return 0.5f; }
    Vec2f next2D() override { return {0.5f, 0.5f}; }
    int x = -1, y = -1, s = -1;
};
}  // namespace

// Each lane keeps to one pixel while it has samples (what a sampler keeps per pixel is then
// reused), takes them in index order, and every sample is given once, with its own id.
TEST(Batched, TileQueueKeepsALaneOnItsPixel) {
    Camera cam;
    std::vector<TileSample> samples;
    const int pixels = 6, spp = 5;
    for (int p = 0; p < pixels; ++p)
        for (int s = 0; s < spp; ++s) samples.push_back({size_t(p), p, 7, uint32_t(10 + s)});
    std::vector<Color3> L(samples.size());
    std::vector<uint8_t> negative(samples.size());
    TileQueue queue(cam, false, samples, L, negative);
    const uint32_t lanes = 4;
    std::vector<RecordingSampler> samplers(lanes);
    std::vector<int> lastPixel(lanes, -1), lastIndex(lanes, -1), given(samples.size(), 0), left(pixels, spp);
    int newest = -1;  // the highest pixel any lane has started
    size_t taken = 0;
    for (bool any = true; any;) {  // the lanes take turns, as paths of equal length would
        any = false;
        for (uint32_t lane = 0; lane < lanes; ++lane) {
            Ray ray;
            uint32_t id;
            if (!queue.next(lane, samplers[lane], ray, id)) continue;
            any = true;
            ++taken;
            ASSERT_LT(id, samples.size());
            ++given[id];
            const RecordingSampler &r = samplers[lane];
            EXPECT_EQ(r.x, samples[id].x);
            EXPECT_EQ(r.s, int(samples[id].index));
            if (r.x == lastPixel[lane]) {
                EXPECT_GT(r.s, lastIndex[lane]);  // in index order
            } else {
                // A lane leaves its pixel only when it has no samples left, and takes a pixel
                // nobody has started while there is one.
                if (lastPixel[lane] >= 0) {
                    EXPECT_EQ(left[size_t(lastPixel[lane])], 0) << "lane " << lane;
                }
                if (newest + 1 < pixels) {
                    EXPECT_EQ(r.x, newest + 1);
                }
            }
            newest = std::max(newest, r.x);
            --left[size_t(r.x)];
            lastPixel[lane] = r.x, lastIndex[lane] = r.s;
            queue.finish(id, Color3(float(id)));
        }
    }
    EXPECT_EQ(taken, samples.size());
    for (size_t j = 0; j < samples.size(); ++j) {
        EXPECT_EQ(given[j], 1) << "sample " << j;
        EXPECT_EQ(L[j].r, float(j));
    }
}
