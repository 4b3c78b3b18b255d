// Parts of a render and their merge (job/merge.h): sample ranges that merged give the
// whole render, bit for bit along the renderer's pass plan and up to rounding otherwise,
// through EXR files; parts of another render refused with the file named; a part resumes
// with its own range.
#include <gtest/gtest.h>
#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>
#include "helpers.h"
#include "job/job.h"
#include "job/merge.h"
#include "render/renderer.h"

using namespace musa;
using namespace musa::test;

namespace {

const std::string kScene = std::string(MUSA_SOURCE_DIR) + "/scenes/cornell_box.json";

/// The Cornell box at 40x30 with `sampler` (every kind lays its samples out by spp).
Job job(const std::string &sampler, int spp, long long seed = 5) {
    nlohmann::json value = nlohmann::json::parse(readFile(kScene), nullptr, true, true);
    value["sampler"]["type"] = sampler;
    Job j = Job::fromJson(value, std::string(MUSA_SOURCE_DIR) + "/scenes", "cornell_box.json", {false});
    j.overrides().spp = spp;
    j.overrides().seed = seed;
    j.overrides().width = 40;
    j.overrides().height = 30;
    j.controls().quiet = true;
    return j;
}

/// Renders samples [a, b) of `full`'s render and writes them to DIR/NAME.exr; returns the file.
std::string renderPart(Job &full, int a, int b, const std::filesystem::path &dir, const std::string &name) {
    Job part = Job::fromScene(full.sharedScene(), full.integrator(), full.sceneHash(), full.sceneName());
    part.setOverrides(full.overrides());
    part.setControls(full.controls());
    part.overrides().sampleBegin = a;
    part.overrides().sampleEnd = b;
    part.render();
    std::string path = (dir / (name + ".exr")).string();
    part.write({path});
    return path;
}

std::vector<RenderPart> readParts(const std::vector<std::string> &paths) {
    std::vector<RenderPart> parts;
    for (const auto &p : paths) parts.push_back(readRenderPart(p));
    return parts;
}

std::string mergeError(std::vector<RenderPart> parts) {
    try {
        mergeParts(std::move(parts));
    } catch (const std::runtime_error &e) {
        return e.what();
    }
    return "no error";
}

}  // namespace

TEST(Merge, ThePassPlanIsFixedBySampleIndex) {
    const uint32_t at[][2] = {{0, 1}, {1, 2}, {2, 4}, {3, 4}, {4, 8}, {15, 16}, {16, 32}, {31, 32}, {32, 48},
                              {100, 112}, {127, 128}, {128, 144}, {1000, 1008}};
    for (auto [s, end] : at) EXPECT_EQ(passEnd(s), end) << s;
}

// Parts that follow the pass plan (any first part, then single passes: [4,8) [8,16) and
// then passes of 16) merge,
// in any order and through files, into the whole render's film bit for bit: sums, squares
// and counts, for every kind of sampler.
TEST(Merge, PartsAlongThePassPlanGiveTheWholeRenderBitForBit) {
    auto dir = tempDir("merge_plan");
    for (const char *sampler : {"independent", "sobol", "zsobol", "cmj"}) {
        SCOPED_TRACE(sampler);
        Job full = job(sampler, 192);
        full.render();
        std::vector<std::string> files;
        const int cuts[] = {0, 4, 8, 16, 32, 48, 64, 80, 96, 112, 128, 144, 160, 176, 192};
        for (int k = 0; k + 1 < int(std::size(cuts)); ++k)
            files.push_back(renderPart(full, cuts[k], cuts[k + 1], dir, std::string(sampler) + std::to_string(k)));
        std::shuffle(files.begin(), files.end(), std::mt19937(7));
        RenderPart merged = mergeParts(readParts(files));
        EXPECT_FALSE(merged.record.partial());
        EXPECT_EQ(merged.record.targetSpp, 192);
        ASSERT_EQ(merged.film.pixelCount(), full.film().pixelCount());
        for (size_t i = 0; i < merged.film.pixelCount(); ++i) {
            ASSERT_EQ(merged.film.count(i), 192u);
            ASSERT_EQ(merged.film.sum(i), full.film().sum(i)) << "pixel " << i;
            ASSERT_EQ(merged.film.sumSq(i), full.film().sumSq(i)) << "pixel " << i;
        }
        EXPECT_TRUE(sameBits(merged.film.image(), full.image()));

        // Written as the whole render writes itself: the same image read back.
        std::string a = (dir / "merged.exr").string(), b = (dir / "full.exr").string();
        merged.film.write({a}, merged.record, 0);
        full.write({b});
        EXPECT_TRUE(sameBits(Image::read(a), Image::read(b)));
    }
}

// Parts cut elsewhere hold the same samples (the counts agree, and the means to float
// rounding of their sums: far below the noise a wrong sample index would leave).
TEST(Merge, UnalignedPartsAgreeUpToRounding) {
    auto dir = tempDir("merge_unaligned");
    Job full = job("sobol", 192);
    full.render();
    std::vector<std::string> files = {renderPart(full, 0, 50, dir, "a"), renderPart(full, 50, 130, dir, "b"),
                                      renderPart(full, 130, 192, dir, "c")};
    RenderPart merged = mergeParts(readParts(files));
    Image m = merged.film.image(), f = full.image();
    double worst = 0;
    bool anyDiffers = false;
    for (size_t i = 0; i < m.pixels().size(); ++i)
        for (int c = 0; c < 3; ++c) {
            float x = m.pixels()[i][c], y = f.pixels()[i][c];
            anyDiffers |= x != y;
            worst = std::max(worst, std::abs(double(x) - y) / std::max(1e-3, double(std::abs(y))));
        }
    EXPECT_LT(worst, 2e-6);  // a few float ulps
    // (Whether any pixel differs depends on rounding; report it, do not require it.)
    RecordProperty("bitIdentical", anyDiffers ? "no" : "yes");

    // The same parts with the middle one's indices shifted (samples 0:80 drawn instead of
    // 50:130) are far off: the tolerance above can fail.
    Job shifted = Job::fromScene(full.sharedScene(), full.integrator(), full.sceneHash(), full.sceneName());
    shifted.setOverrides(full.overrides());
    shifted.setControls(full.controls());
    shifted.overrides().spp = 192;
    shifted.overrides().sampleBegin = 0;
    shifted.overrides().sampleEnd = 80;
    shifted.render();
    Film wrong = readRenderPart(files[0]).film;
    wrong.add(shifted.film());
    wrong.add(readRenderPart(files[2]).film);
    double off = 0;
    Image w = wrong.image();
    for (size_t i = 0; i < w.pixels().size(); ++i)
        off = std::max(off, std::abs(double(w.pixels()[i].r) - f.pixels()[i].r) / std::max(1e-3, double(f.pixels()[i].r)));
    EXPECT_GT(off, 1e-3);
}

TEST(Merge, PartsOfAnotherRenderAreRefusedNamingTheFile) {
    auto dir = tempDir("merge_refuse");
    Job full = job("sobol", 8);
    std::string a = renderPart(full, 0, 4, dir, "a"), b = renderPart(full, 4, 8, dir, "b");
    auto expectRefused = [&](const std::vector<std::string> &files, const std::string &culprit, const std::string &why) {
        std::string m = mergeError(readParts(files));
        EXPECT_EQ(m.rfind(culprit + ": cannot merge: ", 0), 0u) << m;
        EXPECT_NE(m.find(why), std::string::npos) << m;
        EXPECT_EQ(m.find('\n'), std::string::npos) << m;
    };

    Job seed = job("sobol", 8, 6);
    expectRefused({a, renderPart(seed, 4, 8, dir, "seed")}, (dir / "seed.exr").string(), "its seed is 6");
    Job spp = job("sobol", 16);
    expectRefused({a, renderPart(spp, 4, 8, dir, "spp")}, (dir / "spp.exr").string(), "part of a 16-spp render");
    Job size = job("sobol", 8);
    size.overrides().width = 20;
    expectRefused({a, renderPart(size, 4, 8, dir, "size")}, (dir / "size.exr").string(), "it is 20x30");
    Job crop = job("sobol", 8);
    crop.overrides().crop = true;
    crop.overrides().cropX1 = crop.overrides().cropY1 = 10;
    expectRefused({a, renderPart(crop, 4, 8, dir, "crop")}, (dir / "crop.exr").string(), "pixel window differs");
    nlohmann::json other = nlohmann::json::parse(readFile(kScene), nullptr, true, true);
    other["sampler"]["type"] = "sobol";
    other["camera"]["vfov"] = 30;
    Job otherScene = Job::fromJson(other, std::string(MUSA_SOURCE_DIR) + "/scenes", "other.json", {false});
    otherScene.setOverrides(full.overrides());
    otherScene.setControls(full.controls());
    expectRefused({a, renderPart(otherScene, 4, 8, dir, "scene")}, (dir / "scene.exr").string(), "another scene file");
    expectRefused({a, renderPart(full, 2, 8, dir, "overlap")}, (dir / "overlap.exr").string(),
                  "samples 2:8 overlap " + a + "'s 0:4");
    expectRefused({a, renderPart(full, 6, 8, dir, "gap")}, (dir / "gap.exr").string(), "samples 4:6 between it and");

    // An unfinished part: stopped after its first pass.
    Job stopped = Job::fromScene(full.sharedScene(), full.integrator(), full.sceneHash(), full.sceneName());
    stopped.setOverrides(full.overrides());
    stopped.setControls(full.controls());
    stopped.overrides().sampleBegin = 1;  // passes [1,2) [2,4) [4,8)
    stopped.overrides().sampleEnd = 8;
    stopped.render([](const Film &, const PassReport &) { return false; });
    std::string unfinished = (dir / "unfinished.exr").string();
    stopped.write({unfinished});
    expectRefused({a, unfinished}, unfinished, "it is unfinished (1 to 1 of its 7 samples per pixel)");

    // A file that is no render's.
    Image img(4, 4);
    std::string plain = (dir / "plain.exr").string();
    img.write(plain);
    try {
        readRenderPart(plain);
        FAIL() << "no error";
    } catch (const std::runtime_error &e) {
        EXPECT_EQ(std::string(e.what()).rfind(plain + ": ", 0), 0u) << e.what();
    }
    EXPECT_NO_THROW(mergeParts(readParts({b, a})));
}

// A part stopped midway resumes with its own range and spp (from the checkpoint), and
// ends bit for bit as the part rendered straight through; another range is refused.
TEST(Merge, APartResumesWithItsRange) {
    auto dir = tempDir("merge_resume");
    Job full = job("sobol", 256);
    std::string straight = renderPart(full, 64, 256, dir, "straight");
    Job stopped = job("sobol", 256);
    stopped.overrides().sampleBegin = 64;
    stopped.overrides().sampleEnd = 256;
    stopped.render([](const Film &, const PassReport &r) { return r.sppDone < 64; });
    EXPECT_EQ(stopped.film().minCount(), 64u);
    std::string saved = (dir / "saved.exr").string();
    stopped.write({saved});

    Job resumed = job("sobol", -1);
    resumed.overrides().spp = -1;
    resumed.resume(saved);
    EXPECT_EQ(resumed.settings().spp, 256);
    EXPECT_EQ(resumed.settings().sampleBegin, 64);
    EXPECT_EQ(resumed.settings().sampleEnd, 256);
    resumed.render();
    EXPECT_TRUE(sameBits(resumed.image(), readRenderPart(straight).film.image()));

    Job other = job("sobol", 256);
    other.overrides().sampleBegin = 0;
    other.overrides().sampleEnd = 128;
    EXPECT_THROW(other.resume(saved), std::runtime_error);
    Job range = job("sobol", 256);
    range.overrides().sampleBegin = 64;
    range.overrides().sampleEnd = 300;
    EXPECT_THROW(range.settings(), std::invalid_argument);  // past the spp
}
