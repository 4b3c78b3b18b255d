// The film and the render loop around it: passes, checkpoints written and read back
// exactly, resumed renders equal to uninterrupted ones (under a filter with negative lobes
// too), signed samples' means and variances, and invalid samples counted, dropped and
// reported.
#include <gtest/gtest.h>
#include <cmath>
#include "core/resources.h"
#include "render/film.h"
#include "job/render_job.h"
#include "render/renderer.h"
#include "loader/loader.h"
#include "integrators/registry.h"
#include "materials/registry.h"
#include "textures/registry.h"
#include "tests/helpers.h"

using namespace musa;

namespace {

const char *kScene = R"({"camera": {"resolution": [40, 24], "vfov": 40},
    "sampler": {"type": "independent", "samples": 12},
    "integrator": {"type": "path_tracer_mis", "max_bounces": 4},
    "background": 0.3,
    "surfaces": [
      {"type": "sphere", "radius": 1, "transform": {"translate": [0, 0, -4]},
       "material": {"type": "lambertian", "albedo": [0.7, 0.5, 0.3]}},
      {"type": "quad", "size": 1, "transform": [{"angle": 90, "axis": [1, 0, 0]}, {"translate": [0, 2.5, -4]}],
       "material": {"type": "diffuse_light", "emit": 6}}]})";

/// A material whose samples are NaN for hits left of x = 0 (and fine elsewhere).
class NanMaterial final : public Material {
public:
    bool sample(const SurfaceHit &hit, const Vec3f &, Vec2f u, float, BSDFSample &s) const override {
        s.wi = normalize(Vec3f(u.x - 0.5f, u.y - 0.5f, 1));
        s.pdf = 1;
        s.weight = hit.p.x < 0 ? Color3(std::nanf("")) : Color3(0.5f);
        return true;
    }
    Color3 eval(const SurfaceHit &hit, const Vec3f &, const Vec3f &) const override {
        return hit.p.x < 0 ? Color3(std::nanf("")) : Color3(0.1f);
    }
    float pdf(const SurfaceHit &, const Vec3f &, const Vec3f &) const override { return 1; }
};

std::string nanScene() {
    static bool once = [] {
        registerMaterial({"test_nan"}, [](const Props &, LoadContext &) -> MaterialPtr { return std::make_shared<NanMaterial>(); });
        return true;
    }();
    (void)once;
    std::string s = kScene;
    const std::string from = R"({"type": "lambertian", "albedo": [0.7, 0.5, 0.3]})";
    s.replace(s.find(from), from.size(), R"({"type": "test_nan"})");
    return s;
}

}  // namespace

TEST(Film, PassesAndThreadsDoNotChangeTheImage) {
    auto scene = loadSceneFromString(kScene, "film.json", {false});
    RenderSettings o;
    o.quiet = true;
    RenderStats st;
    Image waves = render(scene, o, st);
    EXPECT_EQ(st.passes, 5);  // [0,1) [1,2) [2,4) [4,8) [8,12) (the last pass of the plan cut at 12 spp)
    EXPECT_FALSE(st.interrupted);
    EXPECT_EQ(st.samples, 40u * 24u * 12u);
    // One thread, and a checkpoint at every pass's end (a tiny interval).
    o.threads = 1;
    o.checkpointSeconds = 1e-9;
    int checkpoints = 0;
    o.checkpoint = [&](const Film &f) {
        ++checkpoints;
        EXPECT_EQ(f.minCount(), f.maxCount());
    };
    Image single = render(scene, o, st);
    EXPECT_GE(checkpoints, 2);
    EXPECT_TRUE(test::sameBits(waves, single));
}

TEST(Film, CheckpointRoundTripIsExact) {
    auto dir = test::tempDir("film");
    Film f(3, 2, 5, 4);
    PCG32 rng(1, 2);
    f.allowNegativeWeights();  // (a filter with negative lobes)
    for (size_t i = 0; i < f.pixelCount(); ++i) {
        f.sum(i) = Color3(rng.nextFloat(), rng.nextFloat() * 1e-7f, rng.nextFloat() * 1e7f);
        f.count(i) = i % 3 ? 7 : 6;  // uneven, as after an interrupt
        if (i % 4 == 1) f.setNegative(i, {2, Color3(rng.nextFloat(), rng.nextFloat() * 1e-5f, 3)});
    }
    RenderRecord rec{12345678901234ull, 16, "00ff00ff00ff00ff", 20, 10};
    std::string path = (dir / "cp.exr").string();
    f.write({path, (dir / "cp.png").string()}, rec, 0);
    RenderRecord back;
    Film g = Film::readCheckpoint(path, back);
    EXPECT_EQ(back.seed, rec.seed);
    EXPECT_EQ(back.targetSpp, 16);
    EXPECT_EQ(back.sceneHash, rec.sceneHash);
    EXPECT_EQ(back.fullWidth, 20);
    EXPECT_EQ(back.fullHeight, 10);
    ASSERT_EQ(g.x0(), 3);
    ASSERT_EQ(g.y0(), 2);
    ASSERT_EQ(g.width(), 5);
    ASSERT_EQ(g.height(), 4);
    for (size_t i = 0; i < f.pixelCount(); ++i) {
        EXPECT_EQ(g.count(i), f.count(i));
        EXPECT_EQ(g.negative(i).count, f.negative(i).count);
        NegativeSamples a = g.negative(i), b = f.negative(i);
        EXPECT_EQ(std::memcmp(&a.sum, &b.sum, sizeof(Color3)), 0) << i;
        EXPECT_EQ(std::memcmp(&g.sum(i), &f.sum(i), sizeof(Color3)), 0) << i;
    }
    // The image itself is the mean, readable by any EXR reader: of pixel 1, whose samples
    // are 5 of weight 1 and 2 of weight -1, the signed sum over 3.
    Image mean = Image::read(path);
    EXPECT_FLOAT_EQ(mean.at(1, 0).b, f.sum(1).b / 3.0f);
    EXPECT_FLOAT_EQ(mean.at(2, 0).b, f.sum(2).b / 7.0f);
    // A complete film stores only the mean, and resumes from mean x spp.
    for (size_t i = 0; i < f.pixelCount(); ++i) f.count(i) = 16;
    f.write({path}, rec, 0);
    Film h = Film::readCheckpoint(path, back);
    EXPECT_EQ(h.minCount(), 16u);
    EXPECT_NEAR(h.sum(4).r, f.sum(4).r, 1e-6f * f.sum(4).r + 1e-12f);
    // Not a checkpoint: a clear error.
    Image(4, 4).write((dir / "plain.exr").string());
    try {
        Film::readCheckpoint((dir / "plain.exr").string(), back);
        FAIL();
    } catch (const std::exception &e) {
        EXPECT_NE(std::string(e.what()).find("not an EXR written by musa render"), std::string::npos) << e.what();
    }
}

TEST(Film, ResumedRenderEqualsUninterrupted) {
  // The box, and a filter with negative lobes, whose checkpoints also hold the counts of
  // negative samples (without them this fails).
  for (const char *filter : {"box", "mitchell"}) {
    SCOPED_TRACE(filter);
    std::string text = kScene;
    text.replace(text.find(R"("vfov": 40)"), 10, std::string(R"("vfov": 40, "filter": ")") + filter + "\"");
    auto scene = loadSceneFromString(text, "film.json", {false});
    RenderSettings o;
    o.quiet = true;
    RenderStats st;
    Image straight = render(scene, o, st);

    // Interrupt after the first checkpoint, mid-way through the passes.
    std::atomic<bool> cancel{false};
    o.cancel = &cancel;
    o.checkpointSeconds = 1e-9;
    o.checkpoint = [&](const Film &f) {
        if (f.minCount() >= 3) cancel = true;
    };
    Film film = makeFilm(scene->camera, o);
    render(scene, o, film, st);
    EXPECT_TRUE(st.interrupted);
    EXPECT_LT(film.minCount(), 12u);
    auto dir = test::tempDir("resume");
    RenderRecord rec{scene->sampler->seed(), 12, "x", 40, 24};
    film.write({(dir / "partial.exr").string()}, rec, 0);

    RenderRecord back;
    Film resumed = Film::readCheckpoint((dir / "partial.exr").string(), back);
    RenderSettings o2;
    o2.quiet = true;
    render(scene, o2, resumed, st);
    EXPECT_FALSE(st.interrupted);
    EXPECT_TRUE(test::sameBits(straight, resumed.image()));
    // The variance the denoiser reads resumes exactly too.
    Film whole = makeFilm(scene->camera, o2);
    render(scene, o2, whole, st);
    EXPECT_TRUE(test::sameBits(whole.varianceOfMean(), resumed.varianceOfMean()));
    uint32_t negatives = 0;
    for (size_t i = 0; i < whole.pixelCount(); ++i) negatives += whole.negative(i).count;
    if (std::string(filter) == "box") EXPECT_EQ(negatives, 0u);
    else EXPECT_GT(negatives, whole.totalSamples() / 50);  // (about 6% for Mitchell's)
  }
}

// A pixel's value under signed weights is its signed sum over its signed count (so a flat
// region is exactly flat at any spp); where the weights cancel, the mean of its samples.
TEST(Film, SignedSamplesMeanIsTheWeightedMean) {
    Film f(0, 0, 4, 1);
    f.allowNegativeWeights();
    auto pixel = [&](size_t i, std::vector<float> positive, std::vector<float> negative) {
        NegativeSamples n;
        for (float l : positive) f.sum(i) += Color3(l), f.sumSq(i) += Color3(l * l);
        for (float l : negative) f.sum(i) = f.sum(i) - Color3(l), f.sumSq(i) += Color3(l * l), n.sum += Color3(l);
        n.count = uint32_t(negative.size());
        f.count(i) = uint32_t(positive.size() + negative.size());
        f.setNegative(i, n);
    };
    pixel(0, {2, 2}, {2});     // flat: signed sum 2 over signed count 1
    pixel(1, {1}, {3});        // the weights cancel: the mean, 2
    pixel(2, {}, {4});         // one sample of weight -1
    pixel(3, {1, 2, 6}, {3});  // signed sum 6 over signed count 2: 3
    Image img = f.image();
    EXPECT_EQ(img.at(0, 0).g, 2.0f);
    EXPECT_EQ(img.at(1, 0).g, 2.0f);
    EXPECT_EQ(img.at(2, 0).g, 4.0f);
    EXPECT_EQ(img.at(3, 0).g, 3.0f);
    // Variances: 0 for the flat pixel; where the weights cancel, the mean's (sample variance
    // 2, over 2 samples); for pixel 3, the spread about 3, (4 + 1 + 9 + 0) / 3, over 4
    // samples, over the mean weight 1/2 squared.
    Image v = f.varianceOfMean();
    EXPECT_EQ(v.at(0, 0).g, 0.0f);
    EXPECT_FLOAT_EQ(v.at(1, 0).g, 1.0f);
    EXPECT_FLOAT_EQ(v.at(3, 0).g, (14.0f / 3) / 4 / 0.25f);
}

// The signed mean's variance: over 20000 pixels of 64 samples, a tenth of them of weight
// -1, the estimates average to the variance of the pixels' values, both where a sample's
// radiance does not depend on its sign (the pixel's noise) and where it does (an edge in
// the filter's negative lobe: those samples are brighter). Measured: 1.016 and 1.039 times
// it (the delta method is first order, and at 64 samples reads a little high); with the
// spread taken about the samples' plain mean instead of the signed mean, 1.001 and 2.06
// times; without the mean weight's square, 0.63 and 0.62 times. The tolerance, 0.05, is
// that first-order excess and the noise of a sample variance of 20000 values (1%).
TEST(Film, SignedSamplesVarianceEstimatesTheMeansSpread) {
    const int pixels = 20000, n = 64;
    for (float edge : {0.0f, 1.0f}) {
        SCOPED_TRACE(edge);
        Film f(0, 0, pixels, 1);
        f.allowNegativeWeights();
        PCG32 rng(3, 9);
        for (int p = 0; p < pixels; ++p) {
            size_t i = size_t(p);
            NegativeSamples neg;
            for (int k = 0; k < n; ++k) {
                float l = 1 + 0.5f * (rng.nextFloat() - 0.5f) * 3.4641016f;  // mean 1, sigma 0.5
                bool negative = rng.nextFloat() < 0.1f;
                if (negative) l += edge;
                f.sum(i) = negative ? f.sum(i) - Color3(l) : f.sum(i) + Color3(l);
                f.sumSq(i) += Color3(l * l);
                if (negative) neg.count++, neg.sum += Color3(l);
            }
            f.count(i) = n;
            f.setNegative(i, neg);
        }
        Image img = f.image(), var = f.varianceOfMean();
        double m = 0, m2 = 0, predicted = 0;
        for (int p = 0; p < pixels; ++p) {
            double v = img.at(p, 0).r;
            m += v / pixels;
            m2 += v * v / pixels;
            predicted += var.at(p, 0).r / pixels;
        }
        double empirical = (m2 - m * m) * pixels / (pixels - 1);
        // The signed mean's expectation, (0.9 - 0.1 (1 + edge)) / 0.8, less the ratio's bias
        // to first order, (R Var(s) - Cov(s L, s)) / (n E[s]^2) (0 where the radiance does
        // not depend on the sign; -0.0055 for the edge).
        double r = (0.9 - 0.1 * (1 + edge)) / 0.8, cov = 0.9 + 0.1 * (1 + edge) - r * 0.8 * 0.8;
        EXPECT_NEAR(m, r + (r * 0.36 - cov) / (n * 0.64), 4 * std::sqrt(empirical / pixels));
        EXPECT_NEAR(predicted / empirical, 1, 0.05);
    }
}

TEST(Film, InvalidSamplesAreCountedDroppedAndReported) {
    auto scene = loadSceneFromString(nanScene(), "film.json", {false});
    RenderSettings o;
    o.quiet = true;
    RenderStats st;
    Image img = render(scene, o, st);
    EXPECT_GT(st.invalidSamples, 0u);
    EXPECT_LT(st.invalidSamples, st.samples / 4);
    // The first invalid pixel (scan order) is on the sphere's left half.
    EXPECT_GE(st.firstInvalidX, 0);
    EXPECT_LT(st.firstInvalidX, 20);
    EXPECT_GT(st.firstInvalidY, 2);
    for (const auto &c : img.pixels()) ASSERT_TRUE(c.isFinite());
    EXPECT_NEAR(img.at(0, 0).r, 0.3f, 1e-6f);  // background pixels untouched

    // Through the command-line path: a warning and an image, or with --strict an error.
    auto dir = test::tempDir("nan");
    test::writeFile(dir / "s.json", nanScene());
    RenderJob job;
    job.scenePath = (dir / "s.json").string();
    job.outputs = {(dir / "o.exr").string()};
    job.quiet = true;
    EXPECT_EQ(runRenderJob(job), kExitOk);
    Image out = Image::read((dir / "o.exr").string());
    for (const auto &c : out.pixels()) ASSERT_TRUE(c.isFinite());
    std::filesystem::remove(dir / "o.exr");
    job.strict = true;
    testing::internal::CaptureStderr();
    EXPECT_EQ(runRenderJob(job), kExitInvalidSamples);
    std::string err = testing::internal::GetCapturedStderr();
    EXPECT_NE(err.find("invalid (NaN/inf/negative) samples, the first at pixel ("), std::string::npos) << err;
    EXPECT_FALSE(std::filesystem::exists(dir / "o.exr"));
}

TEST(Film, RefusesImagesLargerThanMemory) {
    uint64_t mem = physicalMemoryBytes();
    int side = int(std::min<double>(1 << 30, std::sqrt(double(mem)) + 16));
    try {
        Film f(0, 0, side, side);
        FAIL() << "allocated a " << side << "^2 film";
    } catch (const std::runtime_error &e) {
        std::string msg = e.what();
        EXPECT_NE(msg.find("a " + std::to_string(side) + "x" + std::to_string(side) + " image needs"), std::string::npos) << msg;
        EXPECT_NE(msg.find("GiB"), std::string::npos) << msg;
    }
}
