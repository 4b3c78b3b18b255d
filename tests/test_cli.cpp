// The musa command: help and version, default outputs, bad input exits non-zero with
// one line, and a failed render leaves an earlier image untouched.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <tuple>
#include "core/image.h"
#include "render/film.h"
#include "render/gbuffer.h"
#include "tests/helpers.h"

using namespace musa;

namespace {
struct Result {
    int code;
    std::string out;  // stdout and stderr
};

Result run(const std::string &args) {
    std::string cmd = std::string(MUSA_BINARY) + " " + args + " 2>&1";
    Result r{0, ""};
    FILE *p = popen(cmd.c_str(), "r");
    std::array<char, 4096> buf;
    while (size_t n = fread(buf.data(), 1, buf.size(), p)) r.out.append(buf.data(), n);
    int status = pclose(p);
    r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    return r;
}

const char *kScene = R"({"camera": {"resolution": [16, 8]}, "sampler": {"type": "cmj", "samples": 4},
    "background": 0.5, "surfaces": [{"type": "sphere", "transform": {"translate": [0, 0, -3]},
    "material": {"type": "lambertian", "albedo": 0.5}}]})";
}  // namespace

TEST(Cli, HelpAndVersion) {
    Result h = run("--help");
    EXPECT_EQ(h.code, 0);
    EXPECT_NE(h.out.find("render"), std::string::npos);
    Result rh = run("render --help");
    for (const char *opt : {"--spp", "--threads", "--seed", "--resolution", "--crop", "--quiet", "--exposure", "-o",
                            "--samples", "--preview", "--preview-bind", "--preview-hold", "--tev"})
        EXPECT_NE(rh.out.find(opt), std::string::npos) << opt;
    Result v = run("--version");
    EXPECT_EQ(v.code, 0);
    EXPECT_EQ(v.out.rfind("musa ", 0), 0u) << v.out;
}

TEST(Cli, DefaultOutputsBesideTheScene) {
    auto dir = test::tempDir("cli");
    test::writeFile(dir / "s.json", kScene);
    Result r = run((dir / "s.json").string() + " --quiet");
    EXPECT_NE(r.code, 0);  // "render" subcommand is required
    r = run("render " + (dir / "s.json").string() + " --quiet");
    ASSERT_EQ(r.code, 0) << r.out;
    EXPECT_EQ(r.out, "");  // --quiet prints nothing
    Image exr = Image::read((dir / "s.exr").string());
    EXPECT_EQ(exr.width(), 16);
    EXPECT_EQ(exr.height(), 8);
    EXPECT_TRUE(std::filesystem::exists(dir / "s.png"));
    // Overrides: resolution, crop, other formats.
    r = run("render " + (dir / "s.json").string() + " --resolution 20x10 --crop 2,1,12,6 --spp 2 --seed 7 --threads 1 " +
            "-o " + (dir / "c.pfm").string() + " -o " + (dir / "c.hdr").string());
    ASSERT_EQ(r.code, 0) << r.out;
    EXPECT_NE(r.out.find("samples/s"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("rays/s"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("peak memory"), std::string::npos) << r.out;
    Image pfm = Image::read((dir / "c.pfm").string());
    EXPECT_EQ(pfm.width(), 10);
    EXPECT_EQ(pfm.height(), 5);
    // The other spellings of a resolution and a crop: "W,H", an upper-case X, spaces.
    for (const char *args : {"--resolution 12,6", "--resolution 12X6", "--resolution ' 12 x 6 '",
                             "--resolution 12x6 --crop ' 0 , 0 , 12 , 6 '"}) {
        Result g = run("render " + (dir / "s.json").string() + " --spp 1 --quiet " + args + " -o " +
                       (dir / "g.pfm").string());
        ASSERT_EQ(g.code, 0) << args << ": " << g.out;
        Image gi = Image::read((dir / "g.pfm").string());
        EXPECT_EQ(gi.width(), 12) << args;
        EXPECT_EQ(gi.height(), 6) << args;
    }
    EXPECT_NEAR(pfm.at(0, 0).r, 0.5f, 1e-6f);  // the corner sees the background
}

TEST(Cli, StatsAreWrittenAsJson) {
    auto dir = test::tempDir("clistats");
    test::writeFile(dir / "s.json", kScene);
    Result r = run("render " + (dir / "s.json").string() + " --spp 3 -q -o " + (dir / "s.exr").string() + " --stats " +
                   (dir / "st.json").string());
    ASSERT_EQ(r.code, 0) << r.out;
    nlohmann::json j = nlohmann::json::parse(test::readFile(dir / "st.json"));
    EXPECT_EQ(j["spp"], 3);
    EXPECT_EQ(j["spp_done"], 3);
    EXPECT_EQ(j["samples"].get<uint64_t>(), 3u * j["width"].get<uint64_t>() * j["height"].get<uint64_t>());
    EXPECT_GT(j["seconds"].get<double>(), 0);
    EXPECT_FALSE(j["interrupted"].get<bool>());
}

TEST(Cli, DenoiseWritesACopyBesideEachOutput) {
    auto dir = test::tempDir("clidn");
    test::writeFile(dir / "s.json", kScene);
    std::string exr = (dir / "s.exr").string(), png = (dir / "s.png").string();
    Result r = run("render " + (dir / "s.json").string() + " --denoise -o " + exr + " -o " + png);
    ASSERT_EQ(r.code, 0) << r.out;
    EXPECT_NE(r.out.find("denoised by musa's filter in"), std::string::npos) << r.out;  // (the default denoiser)
    // The feature pass takes its samples whatever the render's count (kFeatureSpp).
    EXPECT_NE(r.out.find("(features at " + std::to_string(kFeatureSpp) + " spp)"), std::string::npos) << r.out;
    Image raw = Image::read(exr), dn = Image::read((dir / "s_denoised.exr").string());
    EXPECT_EQ(dn.width(), raw.width());
    EXPECT_EQ(dn.height(), raw.height());
    EXPECT_TRUE(std::filesystem::exists(dir / "s_denoised.png"));
    // A finished image holds no variance: resuming it with --denoise says so and writes none.
    std::filesystem::remove(dir / "s_denoised.png");
    r = run("render " + (dir / "s.json").string() + " --denoise --resume " + exr + " -o " + png);
    ASSERT_EQ(r.code, 0) << r.out;
    EXPECT_NE(r.out.find("not denoised"), std::string::npos) << r.out;
    EXPECT_FALSE(std::filesystem::exists(dir / "s_denoised.png"));
    // --features on a crop: the denoiser's inputs beside the float outputs, for that window.
    std::string pfm = (dir / "c.pfm").string();
    r = run("render " + (dir / "s.json").string() + " --features --crop 2,1,12,6 -o " + pfm + " -o " +
            (dir / "c.png").string());
    ASSERT_EQ(r.code, 0) << r.out;
    Image albedo = Image::read((dir / "c_albedo.pfm").string());
    EXPECT_EQ(albedo.width(), 10);
    EXPECT_EQ(albedo.height(), 5);
    EXPECT_NEAR(albedo.at(0, 0).g, 1.0f, 1e-6f);  // the corner sees the background
    EXPECT_NEAR(albedo.at(6, 3).g, 0.5f, 1e-5f);  // the sphere's lambertian
    EXPECT_TRUE(std::filesystem::exists(dir / "c_normal.pfm"));
    EXPECT_TRUE(std::filesystem::exists(dir / "c_variance.pfm"));
    EXPECT_FALSE(std::filesystem::exists(dir / "c_albedo.png"));
    EXPECT_FALSE(std::filesystem::exists(dir / "c_denoised.pfm"));
}

TEST(Cli, BadInputIsOneLineAndNonZero) {
    auto dir = test::tempDir("clibad");
    test::writeFile(dir / "bad.json", "{\"camera\": {}, \"surfaces\": [{\"type\": \"shpere\"}]}");
    Result r = run("render " + (dir / "bad.json").string() + " -o " + (dir / "x.exr").string());
    EXPECT_EQ(r.code, 1);
    EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << r.out;
    EXPECT_NE(r.out.find("bad.json:1:38: surfaces[0].type: unknown surface type \"shpere\" (did you mean \"sphere\"?)"),
              std::string::npos)
        << r.out;
    EXPECT_EQ(run("render " + (dir / "none.json").string()).code, 1);
    test::writeFile(dir / "s.json", kScene);
    for (const char *args : {"--spp -3", "--spp 0", "--resolution 0x5", "--resolution 99999x2", "--resolution abc",
                             "--resolution 8x4x2", "--resolution 1234567x2", "--resolution 8x", "--resolution x4",
                             "--resolution '8 4'", "--resolution -8x4", "--crop 5,5,2,2", "--crop 0,0,100,100",
                             "--crop 1,2,3", "--crop 1,1,4,4,", "--crop 1x1x4x4", "--threads -1", "-o out.bmp"}) {
        Result b = run("render " + (dir / "s.json").string() + " " + args);
        EXPECT_NE(b.code, 0) << args;
        EXPECT_NE(b.out.find("error"), std::string::npos) << args << ": " << b.out;
    }
}

// An unknown key stops the render with one line and no image; --allow-unknown-keys renders
// with a warning.
TEST(Cli, UnknownKeysFailUnlessAllowed) {
    auto dir = test::tempDir("clikeys");
    std::string scene = kScene;
    scene.insert(1, "\"integrater\": {\"type\": \"path_tracer_mis\"}, ");
    test::writeFile(dir / "k.json", scene);
    Result r = run("render " + (dir / "k.json").string() + " -o " + (dir / "k.pfm").string());
    EXPECT_EQ(r.code, 1);
    EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << r.out;
    EXPECT_NE(r.out.find("integrater: unknown key \"integrater\" (did you mean \"integrator\"?)"), std::string::npos) << r.out;
    EXPECT_FALSE(std::filesystem::exists(dir / "k.pfm"));
    r = run("render " + (dir / "k.json").string() + " --allow-unknown-keys -o " + (dir / "k.pfm").string());
    EXPECT_EQ(r.code, 0) << r.out;
    EXPECT_NE(r.out.find("warning: "), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("unknown key \"integrater\" ignored"), std::string::npos) << r.out;
    EXPECT_TRUE(std::filesystem::exists(dir / "k.pfm"));
    EXPECT_EQ(run("raybench " + (dir / "k.json").string() + " --rays 1000").code, 1);
    EXPECT_EQ(run("raybench " + (dir / "k.json").string() + " --rays 1000 --allow-unknown-keys").code, 0);
}

TEST(Cli, FailedRenderKeepsEarlierImage) {
    auto dir = test::tempDir("clikeep");
    test::writeFile(dir / "s.json", kScene);
    ASSERT_EQ(run("render " + (dir / "s.json").string() + " --quiet -o " + (dir / "o.exr").string()).code, 0);
    auto before = std::filesystem::file_size(dir / "o.exr");
    test::writeFile(dir / "s.json", "{\"camera\": {\"resolution\": [0, 0]}}");
    EXPECT_NE(run("render " + (dir / "s.json").string() + " --quiet -o " + (dir / "o.exr").string()).code, 0);
    EXPECT_EQ(std::filesystem::file_size(dir / "o.exr"), before);
    Image img = Image::read((dir / "o.exr").string());
    EXPECT_EQ(img.width(), 16);
}

namespace {
const char *kSlowScene = R"({"camera": {"resolution": [128, 96]}, "sampler": {"type": "independent", "samples": 4000},
    "integrator": {"type": "path_tracer_mis", "max_bounces": 3}, "background": 0.5,
    "surfaces": [{"type": "sphere", "transform": {"translate": [0, 0, -3]},
    "material": {"type": "lambertian", "albedo": 0.5}}]})";

/// Runs `musa render ARGS` in the background, sends `signal` after `seconds`, and
/// returns the exit status ("status=N") and output.
std::string runAndSignal(const std::string &args, double seconds, const char *signal) {
    std::string cmd = "sh -c '" + std::string(MUSA_BINARY) + " render " + args + " & pid=$!; sleep " +
                      std::to_string(seconds) + "; kill -" + signal + " $pid; wait $pid; echo status=$?' 2>&1";
    FILE *p = popen(cmd.c_str(), "r");
    std::array<char, 256> buf{};
    std::string text;
    while (size_t n = fread(buf.data(), 1, buf.size(), p)) text.append(buf.data(), n);
    pclose(p);
    return text;
}
}  // namespace

TEST(Cli, InterruptSavesWhatIsRenderedAndResumeFinishesIt) {
    auto dir = test::tempDir("cliint");
    test::writeFile(dir / "slow.json", kSlowScene);
    std::string scene = (dir / "slow.json").string(), out = (dir / "i.exr").string();
    // Far more samples than any machine finishes before the signal.
    std::string text = runAndSignal(scene + " --threads 2 --spp 1000000 -o " + out, 1.0, "INT");
    EXPECT_NE(text.find("status=130"), std::string::npos) << text;
    EXPECT_NE(text.find("continue with --resume " + out), std::string::npos) << text;
    Image partial = Image::read(out);  // a complete, valid EXR of the full size
    EXPECT_EQ(partial.width(), 128);
    for (const auto &c : partial.pixels()) ASSERT_TRUE(c.isFinite());
    EXPECT_GT(partial.at(64, 48).r, 0.05f);  // every pixel has samples (passes, not tiles)

    // Resuming (to a few passes beyond what was saved) gives the image of an uninterrupted
    // render, bit for bit.
    RenderRecord rec;
    Film saved = Film::readCheckpoint(out, rec);
    EXPECT_EQ(rec.targetSpp, 1000000);
    EXPECT_GT(saved.minCount(), 0u);  // passes, not tiles: every pixel has samples
    std::string spp = std::to_string(saved.maxCount() + 100);
    Result r = run("render " + scene + " --quiet --threads 1 --spp " + spp + " --resume " + out + " -o " + out);
    ASSERT_EQ(r.code, 0) << r.out;
    std::string ref = (dir / "ref.exr").string();
    ASSERT_EQ(run("render " + scene + " --quiet --spp " + spp + " -o " + ref).code, 0);
    Image a = Image::read(out), b = Image::read(ref);
    EXPECT_TRUE(test::sameBits(a, b));

    // A resume that does not match is refused with a reason.
    Result m = run("render " + scene + " --quiet --seed 9 --resume " + out);
    EXPECT_EQ(m.code, 1);
    EXPECT_NE(m.out.find("rendered with seed 53, not 9"), std::string::npos) << m.out;
    m = run("render " + scene + " --quiet --resolution 64x48 --resume " + out);
    EXPECT_NE(m.out.find("it is 128x96, the camera now 64x48"), std::string::npos) << m.out;
    test::writeFile(dir / "other.json", std::string(kSlowScene) + " ");
    m = run("render " + (dir / "other.json").string() + " --quiet --resume " + out);
    EXPECT_NE(m.out.find("different scene file"), std::string::npos) << m.out;
}

// musa render --samples A:B writes parts that musa merge adds into the whole render's
// image; a part that does not fit is refused in one line naming its file.
TEST(Cli, PartsMergeIntoTheWholeRender) {
    auto dir = test::tempDir("climerge");
    test::writeFile(dir / "s.json", kScene);
    std::string scene = (dir / "s.json").string(), d = dir.string();
    ASSERT_EQ(run("render " + scene + " --quiet --spp 8 -o " + d + "/full.exr").code, 0);
    Result p = run("render " + scene + " --spp 8 --samples 0:4 -o " + d + "/a.exr");
    ASSERT_EQ(p.code, 0) << p.out;
    EXPECT_NE(p.out.find("at samples 0:4 of 8 spp"), std::string::npos) << p.out;
    ASSERT_EQ(run("render " + scene + " --quiet --spp 8 --samples 4:8 -o " + d + "/b.exr").code, 0);
    Result m = run("merge " + d + "/b.exr " + d + "/a.exr -o " + d + "/merged.exr -o " + d + "/merged.png");
    ASSERT_EQ(m.code, 0) << m.out;
    EXPECT_NE(m.out.find("merged 2 parts: 16x8 at 8 spp"), std::string::npos) << m.out;
    EXPECT_TRUE(test::sameBits(Image::read(d + "/merged.exr"), Image::read(d + "/full.exr")));
    RenderRecord rec;
    Film::readCheckpoint(d + "/merged.exr", rec);
    EXPECT_FALSE(rec.partial());

    ASSERT_EQ(run("render " + scene + " --quiet --spp 8 --samples 2:8 -o " + d + "/c.exr").code, 0);
    Result bad = run("merge " + d + "/a.exr " + d + "/c.exr -o " + d + "/bad.exr");
    EXPECT_EQ(bad.code, 1);
    EXPECT_EQ(bad.out, "error: " + d + "/c.exr: cannot merge: its samples 2:8 overlap " + d + "/a.exr's 0:4\n");
    EXPECT_FALSE(std::filesystem::exists(d + "/bad.exr"));
    for (const char *range : {"4:2", "0:9", "x:4", "3", "-1:2"}) {
        Result r = run("render " + scene + " --quiet --spp 8 --samples " + range + " -o " + d + "/r.exr");
        EXPECT_EQ(r.code, 1) << range;
        EXPECT_NE(r.out.find("--samples: expected A:B"), std::string::npos) << range << ": " << r.out;
    }
    Result missing = run("merge " + d + "/nothere.exr -o " + d + "/x.exr");
    EXPECT_EQ(missing.code, 1);
    EXPECT_EQ(missing.out.rfind("error: " + d + "/nothere.exr: ", 0), 0u) << missing.out;
}

// --preview prints the page's address and serves it while the render runs; an address
// that is not loopback needs --preview-bind.
TEST(Cli, PreviewPrintsItsAddressAndBindsLoopback) {
    auto dir = test::tempDir("clipreview");
    test::writeFile(dir / "s.json", kScene);
    std::string scene = (dir / "s.json").string(), out = (dir / "p.exr").string();
    Result r = run("render " + scene + " --spp 4 --preview -o " + out);
    ASSERT_EQ(r.code, 0) << r.out;
    EXPECT_NE(r.out.find("preview: http://127.0.0.1:"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("/?token="), std::string::npos) << r.out;
    Result remote = run("render " + scene + " --spp 4 --preview 0.0.0.0:0 -o " + out);
    EXPECT_EQ(remote.code, 1);
    EXPECT_NE(remote.out.find("error: --preview: 0.0.0.0 is not a loopback address; --preview-bind 0.0.0.0 serves"),
              std::string::npos) << remote.out;
    Result port = run("render " + scene + " --spp 4 --preview 127.0.0.1:70000 -o " + out);
    EXPECT_EQ(port.code, 1);
    EXPECT_NE(port.out.find("--preview: expected HOST:PORT"), std::string::npos) << port.out;
    Result tev = run("render " + scene + " --spp 4 --tev 127.0.0.1:1 -q -o " + out);  // no viewer there
    EXPECT_EQ(tev.code, 0) << tev.out;
}

TEST(Cli, ResumingAtAnotherSppWarnsWhereThePatternDependsOnIt) {
    // cmj's pattern depends on spp, zsobol's on spp rounded up to a power of two, sobol's
    // not at all: a render continued to more spp warns only where the pattern changes.
    auto dir = test::tempDir("clipat");
    for (auto [type, from, to, warns] : {std::tuple{"cmj", 3, 4, true}, std::tuple{"zsobol", 2, 8, true},
                                         std::tuple{"zsobol", 3, 4, false}, std::tuple{"sobol", 2, 8, false}}) {
        std::string text = kScene;
        text.replace(text.find("\"cmj\""), 5, std::string("\"") + type + "\"");
        test::writeFile(dir / "s.json", text);
        std::string scene = (dir / "s.json").string(), exr = (dir / "s.exr").string();
        ASSERT_EQ(run("render " + scene + " --spp " + std::to_string(from) + " -o " + exr).code, 0);
        Result r = run("render " + scene + " --spp " + std::to_string(to) + " --resume " + exr + " -o " + exr);
        ASSERT_EQ(r.code, 0) << r.out;
        EXPECT_EQ(r.out.find(std::string("the ") + type + " pattern depends on spp") != std::string::npos, warns)
            << type << " from " << from << " to " << to << " spp: " << r.out;
    }
}

TEST(Cli, CheckpointsNeverLeaveABrokenImage) {
    auto dir = test::tempDir("clicp");
    test::writeFile(dir / "slow.json", kSlowScene);
    std::string scene = (dir / "slow.json").string(), out = (dir / "c.exr").string();
    ASSERT_EQ(run("render " + scene + " --quiet --spp 1 -o " + out).code, 0);
    // Killed (no chance to clean up) at moments that fall inside checkpoint writes: the
    // output is always the old image or a newer complete one.
    for (double t : {0.3, 0.55, 0.8, 1.05}) {
        std::string text = runAndSignal(scene + " --quiet --spp 1000000 --checkpoint 0.02 -o " + out, t, "KILL");
        Image img = Image::read(out);
        EXPECT_EQ(img.width(), 128) << t;
        for (const auto &c : img.pixels()) ASSERT_TRUE(c.isFinite());
    }
    // The last checkpoint can be resumed.
    RenderRecord rec;
    Film saved = Film::readCheckpoint(out, rec);
    Result r = run("render " + scene + " --quiet --spp " + std::to_string(saved.maxCount() + 8) + " --resume " + out +
                   " -o " + out);
    EXPECT_EQ(r.code, 0) << r.out;
}

// The environment-map diagnostics: the density as an image (a PNG reads like a black and
// white photograph of the map, a float image holds the density per steradian) and drawn
// samples marked in red.
TEST(Cli, EnvmapDiagnostics) {
    auto dir = test::tempDir("clienv");
    const int w = 64, h = 32, sunX = 40, sunY = 10;
    Image map(w, h);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) map.at(x, y) = Color3(0.02f + 0.2f * float(x) / w);
    map.at(sunX, sunY) = Color3(5000);
    map.write((dir / "map.pfm").string());
    const std::string m = (dir / "map.pfm").string();

    ASSERT_EQ(run("envmap-pdf " + m + " -o " + (dir / "pdf.png").string()).code, 0);
    Image png = Image::read((dir / "pdf.png").string());
    ASSERT_EQ(png.width(), w);
    std::vector<float> v;
    for (const auto &c : png.pixels()) v.push_back(c.g);
    std::nth_element(v.begin(), v.begin() + long(v.size() / 2), v.end());
    EXPECT_NEAR(v[v.size() / 2], 0.18f, 0.01f) << "the median texel is mid-grey";
    EXPECT_FLOAT_EQ(png.at(sunX, sunY).g, 1) << "the sun clips";
    // Away from the sun, the density follows the luminance (ratio 0.16 / 0.06 here).
    EXPECT_NEAR(png.at(45, 25).g / png.at(12, 25).g, (0.02f + 0.2f * 45 / w) / (0.02f + 0.2f * 12 / w), 0.05f);
    ASSERT_EQ(run("envmap-pdf " + m + " --exposure -1 -o " + (dir / "dark.png").string()).code, 0);
    EXPECT_NEAR(Image::read((dir / "dark.png").string()).at(12, 25).g, png.at(12, 25).g / 2, 0.01f);

    // In a float image, the density per steradian integrates to 1 over the sphere.
    auto integral = [&](const Image &density) {
        double sum = 0;
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x)
                sum += double(density.at(x, y).r) * std::sin(M_PI * (y + 0.5) / h) * (2 * M_PI / w) * (M_PI / h);
        return sum;
    };
    ASSERT_EQ(run("envmap-pdf " + m + " -o " + (dir / "pdf.pfm").string()).code, 0);
    Image pdf = Image::read((dir / "pdf.pfm").string());
    EXPECT_NEAR(integral(pdf), 1, 0.02);

    // --compensated: the distribution of the luminance above the mean, which this sun
    // raises above the whole sky (mean about 3.4): only the sun's cells are left.
    ASSERT_EQ(run("envmap-pdf " + m + " --compensated -o " + (dir / "comp.pfm").string()).code, 0);
    Image comp = Image::read((dir / "comp.pfm").string());
    EXPECT_NEAR(integral(comp), 1, 0.02);
    EXPECT_EQ(comp.at(12, 25).r, 0);
    EXPECT_GT(comp.at(sunX, sunY).r, pdf.at(sunX, sunY).r);
    ASSERT_EQ(run("envmap-samples " + m + " --compensated --count 500 -o " + (dir / "cs.png").string()).code, 0);
    Image cs = Image::read((dir / "cs.png").string());
    int marked = 0, nearSun = 0;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            if (cs.at(x, y).r == 1 && cs.at(x, y).g == 0 && cs.at(x, y).b == 0) {
                ++marked;
                nearSun += std::abs(x - sunX) <= 1 && std::abs(y - sunY) <= 1;
            }
    EXPECT_GT(marked, 0);
    EXPECT_EQ(nearSun, marked) << "compensated samples fall in the sun's cells only";

    ASSERT_EQ(run("envmap-samples " + m + " --count 2000 -o " + (dir / "s.png").string()).code, 0);
    Image s = Image::read((dir / "s.png").string());
    int red = 0;
    for (const auto &c : s.pixels()) red += c.r == 1 && c.g == 0 && c.b == 0;
    EXPECT_GT(red, 20);
    EXPECT_EQ(s.at(sunX, sunY).r, 1) << "the sun is drawn";
    EXPECT_EQ(s.at(sunX, sunY).g, 0);

    Result bad = run("envmap-pdf " + (dir / "none.exr").string() + " -o " + (dir / "x.png").string());
    EXPECT_NE(bad.code, 0);
    EXPECT_EQ(bad.out.rfind("error: ", 0), 0u) << bad.out;
    EXPECT_EQ(std::count(bad.out.begin(), bad.out.end(), '\n'), 1) << bad.out;
}
