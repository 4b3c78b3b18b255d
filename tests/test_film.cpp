// The film and the render loop around it: passes, checkpoints written and read back
// exactly, resumed renders equal to uninterrupted ones, and invalid samples counted,
// dropped and reported.
#include <gtest/gtest.h>
#include <cmath>
#include "core/resources.h"
#include "render/film.h"
#include "render/render_job.h"
#include "render/renderer.h"
#include "scene/loader.h"
#include "scene/registries.h"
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
    RenderOptions o;
    o.quiet = true;
    RenderStats st;
    Image waves = render(*scene, o, st);
    EXPECT_EQ(st.passes, 4);  // 1 + 2 + 4 + 5 (the last wave is cut at 12 spp)
    EXPECT_FALSE(st.interrupted);
    EXPECT_EQ(st.samples, 40u * 24u * 12u);
    // One pass per sample (what a checkpointing render with a tiny interval does).
    o.threads = 1;
    o.checkpointSeconds = 1e-9;
    int checkpoints = 0;
    o.checkpoint = [&](const Film &f) {
        ++checkpoints;
        EXPECT_EQ(f.minCount(), f.maxCount());
    };
    Image single = render(*scene, o, st);
    EXPECT_GE(checkpoints, 2);
    EXPECT_TRUE(test::sameBits(waves, single));
}

TEST(Film, CheckpointRoundTripIsExact) {
    auto dir = test::tempDir("film");
    Film f(3, 2, 5, 4);
    PCG32 rng(1, 2);
    for (size_t i = 0; i < f.pixelCount(); ++i) {
        f.sum(i) = Color3(rng.nextFloat(), rng.nextFloat() * 1e-7f, rng.nextFloat() * 1e7f);
        f.count(i) = i % 3 ? 7 : 6;  // uneven, as after an interrupt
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
        EXPECT_EQ(std::memcmp(&g.sum(i), &f.sum(i), sizeof(Color3)), 0) << i;
    }
    // The image itself is the mean, readable by any EXR reader.
    Image mean = Image::read(path);
    EXPECT_FLOAT_EQ(mean.at(1, 0).b, f.sum(1).b / 7.0f);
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
    auto scene = loadSceneFromString(kScene, "film.json", {false});
    RenderOptions o;
    o.quiet = true;
    RenderStats st;
    Image straight = render(*scene, o, st);

    // Interrupt after the first checkpoint, mid-way through the passes.
    std::atomic<bool> cancel{false};
    o.cancel = &cancel;
    o.checkpointSeconds = 1e-9;
    o.checkpoint = [&](const Film &f) {
        if (f.minCount() >= 3) cancel = true;
    };
    Film film = makeFilm(scene->camera, o);
    render(*scene, o, film, st);
    EXPECT_TRUE(st.interrupted);
    EXPECT_LT(film.minCount(), 12u);
    auto dir = test::tempDir("resume");
    RenderRecord rec{scene->sampler->seed(), 12, "x", 40, 24};
    film.write({(dir / "partial.exr").string()}, rec, 0);

    RenderRecord back;
    Film resumed = Film::readCheckpoint((dir / "partial.exr").string(), back);
    RenderOptions o2;
    o2.quiet = true;
    render(*scene, o2, resumed, st);
    EXPECT_FALSE(st.interrupted);
    EXPECT_TRUE(test::sameBits(straight, resumed.image()));
    // The variance the denoiser reads resumes exactly too.
    Film whole = makeFilm(scene->camera, o2);
    render(*scene, o2, whole, st);
    EXPECT_TRUE(test::sameBits(whole.varianceOfMean(), resumed.varianceOfMean()));
}

TEST(Film, InvalidSamplesAreCountedDroppedAndReported) {
    auto scene = loadSceneFromString(nanScene(), "film.json", {false});
    RenderOptions o;
    o.quiet = true;
    RenderStats st;
    Image img = render(*scene, o, st);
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
