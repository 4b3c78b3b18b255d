// The denoiser and what feeds it: the film's per-pixel variance (and its checkpoint),
// the feature pass (albedo and normal of the first non-specular surface), and the
// feature-guided non-local-means filter itself, on synthetic images whose noise is known
// and on a render judged against a high-spp reference.
#include <gtest/gtest.h>
#include <cmath>
#include "core/rng.h"
#include "render/denoise.h"
#include "render/film.h"
#include "render/gbuffer.h"
#include "render/renderer.h"
#include "loader/loader.h"
#include "tests/helpers.h"

using namespace musa;

namespace {

struct Synthetic {
    Image clean, noisy, var, albedo, albedoVar, normal, normalVar;
};

/// A smooth irradiance ramp with a hard shadow edge at x = w/2, times a checker albedo
/// of 8-pixel squares, plus Gaussian noise of standard deviation sigma (relative to the
/// clean value) whose variance the denoiser is told. Features are exact (variance 0).
Synthetic synthetic(int w, int h, float sigma, uint64_t seed) {
    Synthetic s;
    s.clean = s.noisy = s.var = s.albedo = s.albedoVar = s.normal = s.normalVar = Image(w, h);
    PCG32 rng(seed, 3);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            float irradiance = (0.5f + 0.5f * float(y) / float(h)) * (x < w / 2 ? 1.0f : 0.25f);
            float a = ((x / 8 + y / 8) % 2) ? 0.8f : 0.2f;
            Color3 albedo(a, 0.5f * a + 0.1f, 0.3f);
            Color3 c = albedo * irradiance;
            s.clean.at(x, y) = c;
            // Box-Muller, one normal deviate per channel
            Color3 n;
            for (int k = 0; k < 3; ++k) {
                float u1 = std::max(rng.nextFloat(), 1e-7f), u2 = rng.nextFloat();
                n[k] = std::sqrt(-2 * std::log(u1)) * std::cos(6.2831853f * u2);
            }
            Color3 sd = c * sigma;
            s.noisy.at(x, y) = c + sd * n;
            s.var.at(x, y) = sd * sd;
            s.albedo.at(x, y) = albedo;
            s.normal.at(x, y) = Color3(0, 0, 1);
        }
    return s;
}

Image run(const Synthetic &s, const Image &color, DenoiseOptions o = {}) {
    DenoiseInput in{&color, &s.var, &s.albedo, &s.albedoVar, &s.normal, &s.normalVar};
    return denoise(in, o);
}

double rmse(const Image &a, const Image &b, int x0 = 0, int x1 = -1) {
    double e = 0;
    size_t n = 0;
    if (x1 < 0) x1 = a.width();
    for (int y = 0; y < a.height(); ++y)
        for (int x = x0; x < x1; ++x)
            for (int k = 0; k < 3; ++k) {
                double d = double(a.at(x, y)[k]) - double(b.at(x, y)[k]);
                e += d * d;
                ++n;
            }
    return std::sqrt(e / double(n));
}

}  // namespace

TEST(Film, VarianceOfMeanFromTheSumsOfSquares) {
    Film f(0, 0, 2, 1);
    const float xs[] = {1, 2, 4, 7};  // sample variance 7, over 4 samples: 1.75
    for (float x : xs) {
        f.sum(0) += Color3(x, 2 * x, 0);
        f.sumSq(0) += Color3(x * x, 4 * x * x, 0);
    }
    f.count(0) = 4;
    f.sum(1) = Color3(3, 6, 0);  // one sample: half its squared difference from its neighbour's mean
    f.sumSq(1) = Color3(9, 36, 0);
    f.count(1) = 1;
    Image v = f.varianceOfMean();
    EXPECT_NEAR(v.at(0, 0).r, 1.75f, 1e-5f);
    EXPECT_NEAR(v.at(0, 0).g, 7.0f, 1e-5f);
    EXPECT_EQ(v.at(0, 0).b, 0.0f);
    EXPECT_NEAR(v.at(1, 0).r, 0.5f * 0.5f * 0.5f, 1e-6f);  // (3.5 - 3)^2 / 2
    EXPECT_NEAR(v.at(1, 0).g, 0.5f, 1e-6f);                 // (7 - 6)^2 / 2
    Film lone(0, 0, 1, 1);  // no neighbour: its mean squared stands in
    lone.sum(0) = Color3(3);
    lone.sumSq(0) = Color3(9);
    lone.count(0) = 1;
    EXPECT_EQ(lone.varianceOfMean().at(0, 0).r, 9.0f);
}

TEST(Film, OneSampleVarianceEstimatesTheSamplesSpread) {
    // One sample per pixel, each of a smooth ramp plus Gaussian noise of variance s2: the
    // estimates average to s2 plus half the ramp's squared step (here 2e-5 of it). Half a
    // squared difference of two such samples is s2 times a chi-square of one degree,
    // whose standard deviation is sqrt(2) s2; over 64x64 pixels (each difference shared
    // by two) the mean's is under 0.04 s2, so 0.15 s2 is four of them. The mean squared,
    // the stand-in before, would read 11 to 44 times s2 here.
    const int w = 64, h = 64;
    const float sigma = 0.3f, s2 = sigma * sigma;
    Film f(0, 0, w, h);
    PCG32 rng(11, 2);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            float u1 = std::max(rng.nextFloat(), 1e-7f), u2 = rng.nextFloat();
            float value = 1 + float(x) / w + sigma * std::sqrt(-2 * std::log(u1)) * std::cos(6.2831853f * u2);
            size_t i = f.index(x, y);
            f.sum(i) = Color3(value);
            f.sumSq(i) = Color3(value * value);
            f.count(i) = 1;
        }
    Image v = f.varianceOfMean();
    double mean = 0;
    for (const Color3 &p : v.pixels()) mean += p.r / double(v.pixels().size());
    EXPECT_NEAR(mean, s2, 0.15 * s2);
}

TEST(Film, CheckpointKeepsTheSumsOfSquares) {
    auto dir = test::tempDir("film_sq");
    Film f(0, 0, 3, 2);
    PCG32 rng(4, 5);
    for (size_t i = 0; i < f.pixelCount(); ++i) {
        f.sum(i) = Color3(rng.nextFloat(), rng.nextFloat(), rng.nextFloat());
        f.sumSq(i) = Color3(rng.nextFloat(), rng.nextFloat() * 1e-6f, rng.nextFloat() * 1e6f);
        f.count(i) = 5;
    }
    RenderRecord rec{1, 8, "ab", 3, 2};
    std::string path = (dir / "cp.exr").string();
    f.write({path}, rec, 0);
    RenderRecord back;
    Film g = Film::readCheckpoint(path, back);
    EXPECT_TRUE(g.hasVariance());
    for (size_t i = 0; i < f.pixelCount(); ++i)
        EXPECT_EQ(std::memcmp(&g.sumSq(i), &f.sumSq(i), sizeof(Color3)), 0) << i;
    // A finished image stores only the mean: no variance to denoise with.
    for (size_t i = 0; i < f.pixelCount(); ++i) f.count(i) = 8;
    f.write({path}, rec, 0);
    EXPECT_FALSE(Film::readCheckpoint(path, back).hasVariance());
}

TEST(Film, RenderAccumulatesSquares) {
    // Background only: every sample is exactly 0.3, so the variance is 0.
    auto scene = loadSceneFromString(R"({"camera": {"resolution": [4, 4]}, "sampler": {"samples": 6},
        "background": 0.3, "surfaces": []})", "bg.json", {false});
    RenderSettings o;
    o.quiet = true;
    Film film = makeFilm(scene->camera, o);
    RenderStats st;
    render(scene, o, film, st);
    EXPECT_NEAR(film.sumSq(5).g, 6 * 0.09f, 1e-6f);
    EXPECT_NEAR(film.varianceOfMean().at(1, 1).g, 0.0f, 1e-7f);
}

TEST(Denoise, LeavesANoiseFreeImageAlone) {
    Synthetic s = synthetic(48, 40, 0, 1);
    for (auto &v : s.var.pixels()) v = Color3(0);
    Image out = run(s, s.clean);
    for (size_t i = 0; i < out.pixels().size(); ++i)
        for (int k = 0; k < 3; ++k)
            ASSERT_NEAR(out.pixels()[i][k], s.clean.pixels()[i][k], 1e-5f * (1 + s.clean.pixels()[i][k])) << i;
}

TEST(Denoise, RemovesTheNoiseItsVarianceExplainsAndKeepsEdges) {
    const int w = 96, h = 64;
    Synthetic s = synthetic(w, h, 0.3f, 2);
    Image out = run(s, s.noisy);
    double before = rmse(s.noisy, s.clean), after = rmse(out, s.clean);
    EXPECT_LT(after, before / 4) << before << " -> " << after;
    // The shadow edge (no feature shows it) is kept: columns next to it are not pulled
    // toward the other side by more than a fraction of the step.
    for (int dx : {-3, 2}) {
        int x = w / 2 + dx;
        double bias = 0;
        for (int y = 0; y < h; ++y) bias += double(out.at(x, y).g) - double(s.clean.at(x, y).g);
        bias /= h;
        double step = 0.75 * 0.5 * 0.75;  // the edge's jump in g, at mid height, for the mean albedo
        EXPECT_LT(std::abs(bias), 0.1 * step) << "column " << x << " bias " << bias;
    }
    // The albedo checker is kept exactly where the irradiance is smooth.
    EXPECT_LT(rmse(out, s.clean, 4, w / 2 - 4), before / 4);
}

TEST(Denoise, TrustsItsVarianceEstimate) {
    // Told that the noise is 10x smaller than it is, the filter must smooth far less:
    // the colour term is what keeps real detail, and it scales with the variance.
    Synthetic s = synthetic(64, 48, 0.3f, 3);
    Image honest = run(s, s.noisy);
    for (auto &v : s.var.pixels()) v = v * 0.01f;
    Image misled = run(s, s.noisy);
    EXPECT_GT(rmse(misled, s.clean), 2 * rmse(honest, s.clean));
}

/// A faint edge (0.5 against 0.6) buried in noise of sd 0.15, where the normal turns by 90
/// degrees; the albedo is the same on both sides.
Synthetic faintNormalEdge(int w, int h) {
    Synthetic s = synthetic(w, h, 0, 5);
    PCG32 rng(6, 7);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            float c = x < w / 2 ? 0.5f : 0.6f;
            s.clean.at(x, y) = Color3(c);
            float u1 = std::max(rng.nextFloat(), 1e-7f), u2 = rng.nextFloat();
            s.noisy.at(x, y) = Color3(c + 0.15f * std::sqrt(-2 * std::log(u1)) * std::cos(6.2831853f * u2));
            s.var.at(x, y) = Color3(0.15f * 0.15f);
            s.albedo.at(x, y) = Color3(1);
            s.normal.at(x, y) = x < w / 2 ? Color3(0, 0, 1) : Color3(1, 0, 0);
        }
    return s;
}

/// Mean error of column x.
double columnBias(const Image &out, const Image &clean, int x) {
    double b = 0;
    for (int y = 0; y < out.height(); ++y) b += double(out.at(x, y).g) - double(clean.at(x, y).g);
    return b / out.height();
}

TEST(Denoise, FeaturesKeepAnEdgeTheNoiseHides) {
    const int w = 64, h = 96;
    Synthetic s = faintNormalEdge(w, h);
    Image out = run(s, s.noisy);
    for (int x : {w / 2 - 1, w / 2})
        EXPECT_LT(std::abs(columnBias(out, s.clean, x)), 0.02) << "column " << x;
    // Without the features (a huge tolerance), the colour alone cannot keep it.
    DenoiseOptions blind;
    blind.kFeature = 1e4f;
    Image blurred = run(s, s.noisy, blind);
    EXPECT_GT(std::abs(columnBias(blurred, s.clean, w / 2 - 1)), 0.02);
}

TEST(Denoise, RejectsMismatchedSizes) {
    Synthetic s = synthetic(16, 16, 0.1f, 4);
    Image small(8, 8);
    DenoiseInput in{&s.noisy, &s.var, &small, &s.albedoVar, &s.normal, &s.normalVar};
    EXPECT_THROW(denoise(in), std::invalid_argument);
}

namespace {
// Left half: a lambertian quad in front of a mirror; right half: the mirror, which shows
// a second lambertian quad behind the camera.
const char *kFeatureScene = R"({"camera": {"resolution": [24, 16], "vfov": 30},
    "sampler": {"type": "independent", "samples": 8},
    "background": 0.25,
    "surfaces": [
      {"type": "quad", "size": [4, 4], "transform": {"translate": [-2, 0, -4]},
       "material": {"type": "lambertian", "albedo": [0.2, 0.4, 0.6]}},
      {"type": "quad", "size": 20, "transform": {"translate": [0, 0, -6]},
       "material": {"type": "metal", "albedo": [0.9, 0.5, 0.5], "roughness": 0}},
      {"type": "quad", "size": 20, "transform": [{"angle": 180, "axis": [0, 1, 0]}, {"translate": [0, 0, 2]}],
       "material": {"type": "lambertian", "albedo": [0.3, 0.6, 0.3]}}]})";
}

TEST(GBuffer, AlbedoAndNormalOfTheFirstDiffuseSurface) {
    auto scene = loadSceneFromString(kFeatureScene, "features.json", {false});
    const Camera &cam = scene->camera;
    GBuffer g = renderGBuffer(*scene, 0, 0, cam.width(), cam.height(), 8, 0);
    Color3 a = g.albedo.at(4, 8), n = g.normal.at(4, 8);
    EXPECT_NEAR(a.r, 0.2f, 1e-5f);
    EXPECT_NEAR(a.g, 0.4f, 1e-5f);
    EXPECT_NEAR(a.b, 0.6f, 1e-5f);
    EXPECT_NEAR(g.albedoVar.at(4, 8).g, 0.0f, 1e-9f);
    EXPECT_NEAR(n.b, 1.0f, 1e-5f);  // +z, toward the camera
    // The mirror is followed: its tint times the albedo of the quad it shows.
    Color3 m = g.albedo.at(20, 8), mn = g.normal.at(20, 8);
    EXPECT_NEAR(m.r, 0.9f * 0.3f, 0.02f) << m.r;
    EXPECT_NEAR(m.g, 0.5f * 0.6f, 0.02f) << m.g;
    EXPECT_NEAR(m.b, 0.5f * 0.3f, 0.02f) << m.b;
    EXPECT_NEAR(mn.b, -1.0f, 1e-3f);  // the quad behind the camera faces -z
    // Nothing hit: albedo 1, normal 0.
    auto empty = loadSceneFromString(R"({"camera": {"resolution": [4, 4]}, "background": 1, "surfaces": []})",
                                     "empty.json", {false});
    GBuffer e = renderGBuffer(*empty, 0, 0, 4, 4, 2, 1);
    EXPECT_EQ(e.albedo.at(2, 2), Color3(1));
    EXPECT_EQ(e.normal.at(2, 2), Color3(0));
}

TEST(GBuffer, GoesOnPastTheRendersSamplesInItsSamplersPattern) {
    // The feature pass takes kFeatureSpp samples whatever the render's count. Past a
    // render's fewer samples, each sampler lays its pattern out for the feature pass's
    // count: the features of a 1-spp scene are those of a 16-spp one, bit for bit. (A
    // sphere, whose normal varies across each pixel, in rough metal, whose albedo
    // estimate depends on its BSDF samples: stratified and Sobol' patterns depend on the
    // count, and without that, cmj's and zsobol's features differ.)
    for (const std::string type : {"independent", "cmj", "sobol", "zsobol"}) {
        auto features = [&](int spp) {
            auto scene = loadSceneFromString(R"({"camera": {"resolution": [12, 10], "vfov": 30},
                "sampler": {"type": ")" + type + R"(", "samples": )" + std::to_string(spp) + R"(},
                "surfaces": [{"type": "sphere", "transform": {"translate": [0, 0, -4]},
                  "material": {"type": "rough_conductor", "roughness": 0.5}}]})",
                                             "features.json", {false});
            EXPECT_EQ(scene->sampler->samplesPerPixel(), spp);
            return renderGBuffer(*scene, 0, 0, scene->camera.width(), scene->camera.height(), 16, 1);
        };
        GBuffer one = features(1), sixteen = features(16);
        EXPECT_TRUE(test::sameBits(one.albedo, sixteen.albedo)) << type;
        EXPECT_TRUE(test::sameBits(one.normal, sixteen.normal)) << type;
        EXPECT_TRUE(test::sameBits(one.albedoVar, sixteen.albedoVar)) << type;
    }
}

// The feature pass runs on the renderer's tile loop: its images do not depend on the
// thread count (a buffer shared between tiles once made 19 of 6912 values differ).
TEST(GBuffer, FeaturesDoNotDependOnTheThreadCount) {
    auto scene = loadScene(std::string(MUSA_SOURCE_DIR) + "/scenes/cornell_box.json", {false});
    RenderSettings one, four;
    one.width = four.width = 96;
    one.height = four.height = 72;
    one.threads = 1;
    four.threads = 4;
    GBuffer a = renderGBuffer(*scene, one, 0, 0, 96, 72, kFeatureSpp), b = renderGBuffer(*scene, four, 0, 0, 96, 72, kFeatureSpp);
    EXPECT_TRUE(test::sameBits(a.albedo, b.albedo));
    EXPECT_TRUE(test::sameBits(a.normal, b.normal));
    EXPECT_TRUE(test::sameBits(a.albedoVar, b.albedoVar));
    EXPECT_TRUE(test::sameBits(a.normalVar, b.normalVar));
}

TEST(GBuffer, HazeMixesItsAlbedoByTransmittance) {
    // A grey quad 2 units away in a scattering-only haze of extinction 0.5: the feature is
    // e^-1 of the quad's albedo and 1 - e^-1 of the haze's (1); the normal fades by e^-1.
    auto scene = loadSceneFromString(R"({"camera": {"resolution": [3, 3], "vfov": 5},
        "media": [{"name": "haze", "type": "homogeneous", "total": 0.5, "albedo": 1}], "medium": "haze",
        "surfaces": [{"type": "quad", "size": 10, "transform": {"translate": [0, 0, -2]},
                      "material": {"type": "lambertian", "albedo": 0.5}}]})", "haze.json", {false});
    GBuffer g = renderGBuffer(*scene, 0, 0, 3, 3, 4, 1);
    float t = std::exp(-1.0f);
    EXPECT_NEAR(g.albedo.at(1, 1).g, t * 0.5f + (1 - t), 2e-3f);
    EXPECT_NEAR(g.normal.at(1, 1).b, t, 2e-3f);
}

TEST(Denoise, RenderIsCloserToTheReference) {
    // On a real render, the denoised image is closer (relative MSE) to a 1024-spp
    // reference of another seed than the raw one, in three regimes:
    // - noisy, at 16 spp: NEE, whose light samples go mostly to the grey background,
    //   which holds most of the scene's power (relative MSE 0.15);
    // - clean, at 16 spp: MIS, which leaves the background to BSDF samples (0.0025);
    // - few samples, MIS at 1 and 2 spp, where the pixels' own variances are estimated
    //   from their neighbour's mean or from two samples, and the features have more
    //   samples than the render.
    const std::string scene = R"({"camera": {"resolution": [64, 48], "vfov": 45},
        "sampler": {"type": "independent", "samples": 16},
        "integrator": {"type": "INTEGRATOR", "max_bounces": 4},
        "background": 0.1,
        "surfaces": [
          {"type": "sphere", "radius": 1, "transform": {"translate": [0, 0, -4]},
           "material": {"type": "lambertian", "albedo": {"type": "checker", "even": 0.8, "odd": 0.2, "scale": 0.15}}},
          {"type": "quad", "size": [20, 20], "transform": [{"angle": -90, "axis": [1, 0, 0]}, {"translate": [0, -1, -4]}],
           "material": {"type": "lambertian", "albedo": 0.6}},
          {"type": "quad", "size": 1.5, "transform": [{"angle": 90, "axis": [1, 0, 0]}, {"translate": [1, 3, -3]}],
           "material": {"type": "diffuse_light", "emit": 8}}]})";
    // Measured (relative MSE raw -> denoised; features at kFeatureSpp):
    // - NEE 16 spp: 0.157 -> 0.023 (6.9x);
    // - MIS 16 spp: 0.0024 -> 0.0012 (2.0x);
    // - MIS 2 spp: 0.018 -> 0.0054 (3.4x); 1.0x with each pixel's own variance used
    //   unaveraged;
    // - MIS 1 spp: 0.038 -> 0.0062 (6.3x); 0.6x (worse than raw) with the mean squared
    //   standing in for a one-sample pixel's variance, 2.2x with features of one sample.
    struct Case {
        const char *integrator;
        int spp;
        double minRaw, minGain;
    };
    const Case cases[] = {{"path_tracer_nee", 16, 0.05, 4},
                          {"path_tracer_mis", 16, 0.001, 1.3},
                          {"path_tracer_mis", 2, 0.005, 2.2},
                          {"path_tracer_mis", 1, 0.01, 3.5}};
    std::string refFor;
    Image ref;
    for (const Case &c : cases) {
        std::string text = scene;
        text.replace(text.find("INTEGRATOR"), 10, c.integrator);
        auto s = loadSceneFromString(text, "dn.json", {false});
        RenderSettings o;
        o.quiet = true;
        RenderStats st;
        if (refFor != c.integrator) {
            s->sampler->setSamplesPerPixel(1024);
            s->sampler->setSeed(99);
            ref = render(s, o, st);
            refFor = c.integrator;
        }
        s->sampler->setSamplesPerPixel(c.spp);
        s->sampler->setSeed(0);
        Film film = makeFilm(s->camera, o);
        render(s, o, film, st);
        Image raw = film.image(), var = film.varianceOfMean();
        GBuffer g = renderGBuffer(*s, 0, 0, film.width(), film.height(), kFeatureSpp, 0);
        DenoiseInput in{&raw, &var, &g.albedo, &g.albedoVar, &g.normal, &g.normalVar};
        Image out = denoise(in);
        double eRaw = test::relMse(raw, ref), eOut = test::relMse(out, ref);
        EXPECT_GT(eRaw, c.minRaw) << c.integrator << " at " << c.spp
                                  << " spp: the raw render's error is not what this test is about";
        EXPECT_LT(eOut, eRaw / c.minGain) << c.integrator << " at " << c.spp << " spp: " << eRaw << " -> " << eOut;
        std::printf("%s at %d spp, relative MSE: raw %.5f, denoised %.5f (%.1fx)\n", c.integrator, c.spp, eRaw, eOut,
                    eRaw / eOut);
    }
}
