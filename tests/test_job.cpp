// The render-job API (job/job.h): loading from a file, text or JSON value, settings merged
// by their precedence, a callback after each pass that may stop the render, resume, and
// a scene that nothing changes (merges of parts: test_merge.cpp).
#include <gtest/gtest.h>
#include <atomic>
#include <stdexcept>
#include "cameras/camera.h"
#include "helpers.h"
#include "job/job.h"
#include "samplers/sampler.h"

using namespace musa;
using namespace musa::test;

namespace {

const std::string kScene = std::string(MUSA_SOURCE_DIR) + "/scenes/cornell_box.json";

Job smallJob(int spp, long long seed = -1) {
    Job job = Job::fromFile(kScene, {false});
    job.overrides().spp = spp;
    job.overrides().seed = seed;
    job.overrides().width = 40;
    job.overrides().height = 30;
    job.controls().quiet = true;
    return job;
}

}  // namespace

TEST(Job, FromJsonRendersAsFromFile) {
    std::string text = readFile(kScene);
    nlohmann::json value = nlohmann::json::parse(text, nullptr, true, true);
    Job a = smallJob(2);
    Job b = Job::fromJson(value, std::string(MUSA_SOURCE_DIR) + "/scenes", "cornell_box.json", {false});
    b.setOverrides(a.overrides());
    b.setControls(a.controls());
    a.render();
    b.render();
    EXPECT_TRUE(sameBits(a.image(), b.image()));
    EXPECT_NE(a.sceneHash(), b.sceneHash());  // of the text loaded: the value's dump differs from the file
}

TEST(Job, ErrorsOfAJsonValueNameItsPath) {
    nlohmann::json value = {{"camera", {{"vfov", 40}}}, {"surfaces", {{{"type", "shpere"}}}}};
    try {
        Job::fromJson(value, "/tmp", "mine.json", {false});
        FAIL() << "no error";
    } catch (const SceneError &e) {
        std::string m = e.what();
        EXPECT_NE(m.find("mine.json:"), std::string::npos) << m;
        EXPECT_NE(m.find("surfaces[0].type: unknown surface type \"shpere\" (did you mean \"sphere\"?)"), std::string::npos) << m;
    }
}

// Precedence: overrides, then the checkpoint's seed, then the scene file, then defaults.
TEST(Job, SettingsFollowTheirPrecedence) {
    Job job = Job::fromFile(kScene, {false});
    RenderSettings s = job.settings();
    EXPECT_EQ(s.spp, job.scene().sampler->samplesPerPixel());
    EXPECT_EQ(s.seed, (long long)kDefaultSeed);
    EXPECT_EQ(s.width, job.scene().camera.width());
    job.overrides().spp = 3;
    job.overrides().seed = 7;
    job.overrides().width = 20;
    job.overrides().height = 10;
    s = job.settings();
    EXPECT_EQ(s.spp, 3);
    EXPECT_EQ(s.seed, 7);
    EXPECT_EQ(s.width, 20);
    EXPECT_EQ(s.height, 10);
    job.overrides().spp = 0;
    EXPECT_THROW(job.settings(), std::invalid_argument);
    job.overrides().spp = 3;
    job.overrides().crop = true;
    job.overrides().cropX1 = 21;  // wider than the 20-pixel image
    job.overrides().cropY1 = 5;
    EXPECT_THROW(job.settings(), std::invalid_argument);
}

// Overrides change the render, never the loaded scene: a second render at the scene's
// own settings is the first one's image.
TEST(Job, TheSceneIsNotChanged) {
    Job job = Job::fromFile(kScene, {false});
    int w = job.scene().camera.width(), spp = job.scene().sampler->samplesPerPixel();
    uint64_t seed = job.scene().sampler->seed();
    Job small = smallJob(2, 99);
    small.render();
    EXPECT_EQ(small.scene().camera.width(), w);
    EXPECT_EQ(small.scene().sampler->samplesPerPixel(), spp);
    EXPECT_EQ(small.scene().sampler->seed(), seed);
    EXPECT_EQ(small.image().width(), 40);
}

TEST(Job, PassCallbackSeesEachPassAndMayStop) {
    Job job = smallJob(20);
    std::vector<uint32_t> done;
    RenderStats st = job.render([&](const Film &film, const PassReport &r) {
        EXPECT_EQ(film.minCount(), r.sppDone);
        EXPECT_EQ(r.sppTotal, 20u);
        EXPECT_EQ(r.pass, int(done.size()) + 1);
        done.push_back(r.sppDone);
        return true;
    });
    EXPECT_EQ(done, (std::vector<uint32_t>{1, 2, 4, 8, 16, 20}));  // the pass plan (render/renderer.h)
    EXPECT_FALSE(st.interrupted);

    Job stopped = smallJob(8);
    int calls = 0;
    st = stopped.render([&](const Film &, const PassReport &) { return ++calls < 2; });
    EXPECT_EQ(calls, 2);
    EXPECT_TRUE(st.interrupted);
    EXPECT_EQ(stopped.film().minCount(), 2u);
    EXPECT_EQ(stopped.film().maxCount(), 2u);
}

// Stopped after two passes, written, and resumed by another job: the image of a render
// that never stopped, bit for bit.
TEST(Job, ResumeContinuesBitForBit) {
    auto dir = tempDir("job_resume");
    std::string part = (dir / "part.exr").string();
    Job full = smallJob(8, 5);
    full.render();
    Job first = smallJob(8, 5);
    first.render([](const Film &, const PassReport &r) { return r.pass < 2; });
    first.write({part});
    Job second = smallJob(8);  // the seed comes from the checkpoint
    second.resume(part);
    EXPECT_EQ(second.settings().seed, 5);
    EXPECT_EQ(second.film().minCount(), 2u);
    second.render();
    EXPECT_TRUE(sameBits(second.image(), full.image()));

    Job otherSeed = smallJob(8, 6);
    EXPECT_THROW(otherSeed.resume(part), std::runtime_error);
    Job tooFew = smallJob(1);
    EXPECT_THROW(tooFew.resume(part), std::runtime_error);  // it has 2 spp already
}
