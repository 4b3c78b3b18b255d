// Pixel reconstruction filters: their samples follow the filter (chi-square), the default
// box is exactly the pixel, the loader reads each spelling's defaults, and a rendered
// edge is blurred by exactly the filter's profile.
#include <gtest/gtest.h>
#include <cmath>
#include "core/rng.h"
#include "render/pixel_filter.h"
#include "render/renderer.h"
#include "scene/loader.h"
#include "tests/helpers.h"
#include "tests/stats.h"

using namespace musa;

namespace {
/// Chi-square of sampleOffset's offsets against the filter's own values, integrated over
/// a grid of cells across its square by the midpoint rule on a finer grid; and the density
/// integrating to 1 and agreeing with evaluate() up to a constant.
void checkFilter(const PixelFilter &f) {
    SCOPED_TRACE(f.describe());
    const int cells = 24, sub = 16, samples = 400000;
    const float r = f.radius(), cell = 2 * r / float(cells);
    std::vector<double> observed(cells * cells, 0), expected(cells * cells, 0);
    double total = 0, pdfIntegral = 0;
    for (int j = 0; j < cells; ++j)
        for (int i = 0; i < cells; ++i)
            for (int b = 0; b < sub; ++b)
                for (int a = 0; a < sub; ++a) {
                    Vec2f o(-r + (float(i) + (float(a) + 0.5f) / sub) * cell, -r + (float(j) + (float(b) + 0.5f) / sub) * cell);
                    double area = double(cell) * cell / (sub * sub);
                    expected[size_t(j * cells + i)] += f.evaluate(o) * area;
                    total += f.evaluate(o) * area;
                    pdfIntegral += f.pdf(o) * area;
                }
    EXPECT_NEAR(pdfIntegral, 1, 2e-3);
    for (double &e : expected) e *= samples / total;
    PCG32 rng(7, 11);
    for (int s = 0; s < samples; ++s) {
        Vec2f o = f.sampleOffset(rng.next2D());
        ASSERT_TRUE(std::abs(o.x) <= r && std::abs(o.y) <= r) << o.x << " " << o.y;
        int i = std::min(cells - 1, int((o.x + r) / cell)), j = std::min(cells - 1, int((o.y + r) / cell));
        observed[size_t(j * cells + i)] += 1;
    }
    test::Chi2Result res = test::chi2FromCounts(observed, expected, samples, 0.01, 5);
    EXPECT_TRUE(res.passed) << res.message;
    // The sampled density is the filter normalised (the gaussian's tabulation is within 1e-4
    // of its peak, 1 - exp(-radius^2 / (2 sigma^2))).
    float norm = f.pdf(Vec2f(0, 0)) / f.evaluate(Vec2f(0, 0));
    for (int k = 0; k <= 2000; ++k) {
        float t = -r + 2 * r * float(k) / 2000;
        for (Vec2f o : {Vec2f(t, 0), Vec2f(t, 0.37f * t)})
            ASSERT_NEAR(f.pdf(o) / norm, f.evaluate(o), 1e-4 * f.evaluate(Vec2f(0, 0))) << o.x << " " << o.y;
    }
}

std::unique_ptr<Scene> load(const std::string &text) { return loadSceneFromString(text, "test.json", {false}); }
}  // namespace

TEST(PixelFilter, SamplesFollowTheFilter) {
    checkFilter(PixelFilter::box(0.5f));
    checkFilter(PixelFilter::box(1.5f));
    checkFilter(PixelFilter::tent(1));
    checkFilter(PixelFilter::tent(2));
    checkFilter(PixelFilter::gaussian(0.5f, 1.5f));
    checkFilter(PixelFilter::gaussian(0.5f, 2));
    checkFilter(PixelFilter::gaussian(1.2f, 1));  // cut well inside one sigma
    checkFilter(PixelFilter::gaussian(0.1f, 3));  // 30 sigma: tabulated finer
}

TEST(PixelFilter, DefaultBoxIsThePixel) {
    PixelFilter f;
    EXPECT_EQ(f.type(), PixelFilter::Type::Box);
    PCG32 rng(1, 2);
    for (int k = 0; k < 1000; ++k) {
        Vec2f u = rng.next2D();
        Vec2f p = f.filmPosition(17, 3, u);
        EXPECT_EQ(p.x, 17.0f + u.x);  // bit for bit what the film used before filters
        EXPECT_EQ(p.y, 3.0f + u.y);
    }
    // Other filters centre their samples on the pixel's centre.
    PixelFilter g = PixelFilter::gaussian(0.5f, 1.5f);
    Vec2f c = g.filmPosition(17, 3, Vec2f(0.5f, 0.5f));
    EXPECT_NEAR(c.x, 17.5f, 1e-5f);
    EXPECT_NEAR(c.y, 3.5f, 1e-5f);
}

TEST(PixelFilter, LoaderReadsEachSpellingsDefaults) {
    const std::string head = R"({"camera": {"resolution": [8, 8], "filter": )";
    auto filter = [&](const std::string &f) { return load(head + f + "}}")->camera.filter(); };
    EXPECT_EQ(load(R"({"camera": {"resolution": [8, 8]}})")->camera.filter().type(), PixelFilter::Type::Box);
    EXPECT_EQ(filter(R"("box")").radius(), 0.5f);
    EXPECT_EQ(filter(R"("tent")").radius(), 1.0f);     // Mitsuba 3
    EXPECT_EQ(filter(R"("triangle")").radius(), 2.0f); // pbrt-v4
    EXPECT_EQ(filter(R"({"type": "triangle", "radius": 1.5})").radius(), 1.5f);
    PixelFilter g = filter(R"("gaussian")");  // pbrt-v4: sigma 0.5, radius 1.5
    EXPECT_EQ(g.type(), PixelFilter::Type::Gaussian);
    EXPECT_EQ(g.radius(), 1.5f);
    EXPECT_EQ(filter(R"({"type": "gaussian", "sigma": 0.4})").radius(), 1.2f);
    EXPECT_EQ(filter(R"({"type": "gaussian", "stddev": 0.5})").radius(), 2.0f);  // Mitsuba 3: 4 stddev
    EXPECT_EQ(filter(R"({"type": "gaussian", "stddev": 0.5, "radius": 1})").radius(), 1.0f);
    EXPECT_EQ(load(R"({"camera": {"resolution": [8, 8], "rfilter": {"type": "tent"}}})")->camera.filter().type(),
              PixelFilter::Type::Tent);
}

// An emitter filling the right half of the view, its edge on a pixel boundary: with the
// box each column is 0 or 1; with another filter, a column at distance e from the edge
// (its centre's) sees the emitter in the share of the filter's x-profile beyond -e, and
// columns farther than the radius are untouched. Tolerance: 4.5 binomial sigmas.
TEST(PixelFilter, RenderedEdgeIsBlurredByTheProfile) {
    const int w = 16, h = 8, spp = 256;
    for (const char *filter : {R"("box")", R"("tent")", R"("triangle")", R"("gaussian")"}) {
        SCOPED_TRACE(filter);
        std::string text = std::string(R"({"camera": {"resolution": [16, 8], "vfov": 90, "filter": )") + filter +
                           R"(}, "sampler": {"type": "independent", "samples": 256},
            "integrator": {"type": "path_tracer_mats", "max_bounces": 0},
            "surfaces": [{"type": "quad", "size": [20, 20], "transform": {"translate": [10, 0, -1]},
                          "material": {"type": "diffuse_light", "emit": 1}}]})";
        auto scene = load(text);
        const PixelFilter &f = scene->camera.filter();
        RenderOptions opts;
        opts.threads = 2;
        opts.quiet = true;
        RenderStats stats;
        Image img = render(*scene, opts, stats);
        for (int x = 0; x < w; ++x) {
            double e = x + 0.5 - w / 2;  // the column centre's distance past the edge
            double inside = 0, all = 0;  // the x-profile's integral beyond -e, and in all
            for (int k = 0; k < 20000; ++k) {
                float o = -f.radius() + 2 * f.radius() * (float(k) + 0.5f) / 20000;
                float v = f.evaluate(Vec2f(o, 0));
                all += v;
                if (o > -e) inside += v;
            }
            double p = inside / all, tol = 4.5 * std::sqrt(std::max(p * (1 - p), 1e-12) / (h * spp));
            double mean = 0;
            for (int y = 0; y < h; ++y) mean += img.at(x, y).g / h;
            if (p == 0 || p == 1) {
                EXPECT_EQ(mean, p) << "column " << x;
            } else {
                EXPECT_NEAR(mean, p, tol) << "column " << x;
                EXPECT_NE(f.type(), PixelFilter::Type::Box) << "column " << x;
            }
        }
        if (f.type() == PixelFilter::Type::Gaussian) {
            // Radius 1.5: the columns beside the edge are blurred, the next ones are not.
            EXPECT_GT(img.at(7, 4).g, 0.02f);
            EXPECT_LT(img.at(8, 4).g, 0.98f);
        }
    }
}
