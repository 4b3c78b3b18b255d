// Intel Open Image Denoise (render/oidn.h, job/denoising.h): closer to the reference than
// the raw render and than musa's own filter, refraction kept sharp, and one-line errors
// for a missing or broken library. Skipped, saying why, where the runtime is not
// installed (make python installs pyoidn into build/venv).
#include <gtest/gtest.h>
#include <cmath>
#include <cstdio>
#include "helpers.h"
#include "job/denoising.h"
#include "job/job.h"
#include "render/oidn.h"

using namespace musa;

namespace {

// OIDN's runtime cannot run under AddressSanitizer: its TBB loads tbbbind with
// RTLD_DEEPBIND, which the sanitizer's runtime refuses (the process stops). The tests that
// load it are skipped there; the release and test builds run them.
#if defined(__has_feature)
#if __has_feature(address_sanitizer)
#define MUSA_TEST_ASAN 1
#endif
#endif
#if defined(__SANITIZE_ADDRESS__) || defined(MUSA_TEST_ASAN)  // gcc's and clang's spellings
constexpr bool kSanitized = true;
#else
constexpr bool kSanitized = false;
#endif

#define REQUIRE_OIDN()                                                                                     \
    do {                                                                                                   \
        if (kSanitized) GTEST_SKIP() << "Open Image Denoise's runtime does not run under AddressSanitizer"; \
        std::string why;                                                                                   \
        if (!oidnAvailable(&why)) GTEST_SKIP() << "no Open Image Denoise runtime: " << why;                 \
    } while (0)

/// Sum of squared differences between horizontal and vertical neighbours (of the mean
/// of the channels) over the window: the energy of the image's edges.
double gradientEnergy(const Image &img, int x0, int y0, int x1, int y1) {
    double e = 0;
    for (int y = y0; y < y1 - 1; ++y)
        for (int x = x0; x < x1 - 1; ++x) {
            double c = img.at(x, y).average(), dx = img.at(x + 1, y).average() - c, dy = img.at(x, y + 1).average() - c;
            e += dx * dx + dy * dy;
        }
    return e;
}

Job jobOf(const std::string &text, int spp, long long seed) {
    Job job = Job::fromText(text, std::string(MUSA_SOURCE_DIR) + "/scenes/oidn.json", {false});
    job.overrides().spp = spp;
    job.overrides().seed = seed;
    job.controls().quiet = true;
    return job;
}

// The Cornell box, small: diffuse walls, two boxes, an area light.
const std::string kBox = test::readFile(std::string(MUSA_SOURCE_DIR) + "/scenes/cornell_box.json");

std::string smallBox() {
    std::string t = kBox;
    size_t at = t.find("\"resolution\"");
    size_t end = t.find(']', at);
    return t.replace(at, end + 1 - at, "\"resolution\": [64, 64]");
}

}  // namespace

// At 4, 16 and 64 spp Open Image Denoise comes closer to a 2048-spp reference (another
// seed) than the raw render and than musa's filter. Measured on this scene (relative MSE):
//   spp   raw      musa's filter   OIDN
//   4     0.0287   0.0326          0.00434   (6.6x better than raw, 7.5x than musa's)
//   16    0.00948  0.00487         0.00242   (3.9x, 2.0x)
//   64    0.00291  0.00176         0.00146   (2.0x, 1.2x)
// (pyoidn 2.5.1, fixed seeds; the margins below leave room for OIDN's kernels on
// another instruction set.)
TEST(Oidn, CloserToTheReferenceThanRawAndOwnFilter) {
    REQUIRE_OIDN();
    std::string scene = smallBox();
    Job ref = jobOf(scene, 2048, 999);
    ref.render();
    Image reference = ref.image();
    struct Case {
        int spp;
        double gainOverRaw, gainOverMusa;  // at least, from the measured values
    };
    for (Case c : {Case{4, 4, 4}, Case{16, 2.5, 1.5}, Case{64, 1.6, 1.1}}) {
        Job job = jobOf(scene, c.spp, 1);
        job.render();
        RenderSettings s = job.settings();
        Denoised oidn = denoiseFilm(job.scene(), s, job.film(), Denoiser::Oidn);
        Denoised own = denoiseFilm(job.scene(), s, job.film(), Denoiser::Musa);
        EXPECT_EQ(oidn.method, "oidn");
        EXPECT_EQ(own.method, "musa");
        double eRaw = test::relMse(job.image(), reference), eMusa = test::relMse(own.image, reference),
               eOidn = test::relMse(oidn.image, reference);
        std::printf("%d spp: raw %.5f, musa %.5f, oidn %.5f\n", c.spp, eRaw, eMusa, eOidn);
        EXPECT_LT(eOidn * c.gainOverRaw, eRaw) << c.spp << " spp";
        EXPECT_LT(eOidn * c.gainOverMusa, eMusa) << c.spp << " spp";
    }
}

// A glass sphere before a checkerboard: the checks seen through the glass keep their
// edges (the features there are those of the checkerboard seen through it, and zero
// normals where rays escape), so the edge energy inside the sphere stays near the
// reference's instead of being smoothed away.
TEST(Oidn, RefractionThroughGlassStaysSharp) {
    REQUIRE_OIDN();
    const std::string scene = R"({"camera": {"resolution": [96, 96], "vfov": 30, "transform": {"from": [0, 0, 5], "at": [0, 0, 0]}},
        "integrator": {"type": "path_tracer_mis", "max_bounces": 8},
        "background": 0.4,
        "surfaces": [
          {"type": "quad", "size": [8, 8], "transform": {"translate": [0, 0, -2]},
           "material": {"type": "lambertian", "albedo": {"type": "checkerboard", "tex1": 0.9, "tex2": 0.05,
                        "uscale": 8, "vscale": 8}}},
          {"type": "sphere", "radius": 0.9, "material": {"type": "dielectric", "ior": 1.5}},
          {"type": "quad", "size": 3, "transform": [{"angle": 90, "axis": [1, 0, 0]}, {"translate": [0, 3, 2]}],
           "material": {"type": "diffuse_light", "emit": 6}}]})";
    Job ref = jobOf(scene, 1024, 7);
    ref.render();
    Job job = jobOf(scene, 16, 1);
    job.render();
    Denoised d = denoiseFilm(job.scene(), job.settings(), job.film(), Denoiser::Oidn);
    // The window inside the sphere's silhouette (radius 0.9 at distance 5, 30 degrees).
    int c = 48, r = int(0.9 / (5 * std::tan(15 * kPi / 180)) * 48 * 0.6);
    double eRef = gradientEnergy(ref.image(), c - r, c - r, c + r, c + r),
           eOut = gradientEnergy(d.image, c - r, c - r, c + r, c + r);
    Image blurred = ref.image();  // what losing the refraction's edges looks like: a 3x3 box blur
    for (int y = 1; y < 95; ++y)
        for (int x = 1; x < 95; ++x) {
            Color3 sum(0);
            for (int dy = -1; dy <= 1; ++dy)
                for (int dx = -1; dx <= 1; ++dx) sum += ref.image().at(x + dx, y + dy);
            blurred.at(x, y) = sum / 9.0f;
        }
    double eBlur = gradientEnergy(blurred, c - r, c - r, c + r, c + r);
    std::printf("edge energy through the glass: reference %.3f, denoised %.3f, 3x3 blur of the reference %.3f\n", eRef,
                eOut, eBlur);
    // Measured: reference 23.7, denoised 20.4 (0.86x), the blur 7.6 (0.32x).
    EXPECT_LT(eBlur, 0.5 * eRef);  // (the measure tells a blur)
    EXPECT_GT(eOut, 0.7 * eRef);
    EXPECT_LT(eOut, 1.3 * eRef);
}

TEST(Oidn, MissingOrBrokenLibraryIsAOneLineError) {
    auto dir = test::tempDir("oidn_missing");
    std::string cmd = std::string(MUSA_BINARY) + " render " + MUSA_SOURCE_DIR + "/scenes/cornell_box.json --spp 1 " +
                      "--resolution 16x16 -q --denoise oidn -o " + (dir / "x.png").string() + " 2>" + (dir / "err").string();
    for (std::string lib : {std::string("/nonexistent/libOpenImageDenoise.so.2"), std::string(MUSA_SOURCE_DIR) + "/README.md"}) {
        int rc = std::system(("MUSA_OIDN_LIBRARY=" + lib + " " + cmd).c_str());
        std::string err = test::readFile(dir / "err");
        EXPECT_NE(rc, 0);
        EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
        EXPECT_EQ(err.rfind("error: Open Image Denoise ", 0), 0u) << err;
        EXPECT_NE(err.find(lib), std::string::npos) << err;
        EXPECT_FALSE(std::filesystem::exists(dir / "x.png")) << "the render ran before the check";
    }
    // "auto" falls back to musa's filter and says so.
    std::string autoCmd = cmd;
    autoCmd.replace(autoCmd.find("--denoise oidn"), 14, "--denoise auto");
    autoCmd.replace(autoCmd.find(" -q "), 4, " ");
    EXPECT_EQ(std::system(("MUSA_OIDN_LIBRARY=/nonexistent.so " + autoCmd).c_str()), 0);
    EXPECT_NE(test::readFile(dir / "err").find("denoised by musa's filter"), std::string::npos);
    EXPECT_TRUE(std::filesystem::exists(dir / "x_denoised.png"));
}

// Cancellation follows the render's flag: set, the filter stops at its next progress
// report and the denoising fails with "denoising interrupted" (the command line then
// keeps the raw image it wrote before denoising and exits 130).
TEST(Oidn, StopsWhenTheRenderIsCancelled) {
    REQUIRE_OIDN();
    Image color(256, 256, Color3(0.5f)), albedo(256, 256, Color3(0.8f)), normal(256, 256, Color3(0, 0, 1));
    std::atomic<bool> cancel{true};
    OidnOptions o;
    o.cancel = &cancel;
    try {
        oidnDenoise(color, albedo, normal, o);
        FAIL() << "not interrupted";
    } catch (const std::runtime_error &e) {
        EXPECT_STREQ(e.what(), "denoising interrupted");
    }
    cancel = false;
    Image out = oidnDenoise(color, albedo, normal, o);  // and runs again afterwards
    EXPECT_NEAR(out.at(128, 128).g, 0.5f, 0.02f);
}
