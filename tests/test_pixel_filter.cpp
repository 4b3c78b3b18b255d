// Pixel reconstruction filters: their samples follow the filter (chi-square; its absolute
// value where it has negative lobes), the default box is exactly the pixel, the loader
// reads each spelling's defaults, and a rendered edge is blurred (and, by a filter with
// negative lobes, rung) by exactly the filter's profile.
#include <gtest/gtest.h>
#include <cmath>
#include "core/rng.h"
#include "filters/pixel_filter.h"
#include "render/renderer.h"
#include "loader/loader.h"
#include "tests/helpers.h"
#include "tests/stats.h"

using namespace musa;

namespace {
/// Chi-square of sampleOffset's offsets against the filter's own values (absolute), integrated over
/// a grid of cells across its square by the midpoint rule on a finer grid; and the density
/// integrating to 1 and agreeing with |evaluate()| up to a constant; and filmPosition's
/// sign being the filter's at the drawn offset.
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
                    expected[size_t(j * cells + i)] += std::abs(f.evaluate(o)) * area;
                    total += std::abs(f.evaluate(o)) * area;
                    pdfIntegral += f.pdf(o) * area;
                }
    EXPECT_NEAR(pdfIntegral, 1, 2e-3);
    for (double &e : expected) e *= samples / total;
    PCG32 rng(7, 11);
    int negatives = 0;
    for (int s = 0; s < samples; ++s) {
        Vec2f u = rng.next2D(), o = f.sampleOffset(u);
        bool negative;
        Vec2f p = f.filmPosition(5, 9, u, negative);
        ASSERT_NEAR(p.x - 5.5f, o.x, 1e-6f);
        ASSERT_NEAR(p.y - 9.5f, o.y, 1e-6f);
        ASSERT_EQ(negative, f.evaluate(o) < 0);
        negatives += negative;
        ASSERT_TRUE(std::abs(o.x) <= r && std::abs(o.y) <= r) << o.x << " " << o.y;
        int i = std::min(cells - 1, int((o.x + r) / cell)), j = std::min(cells - 1, int((o.y + r) / cell));
        observed[size_t(j * cells + i)] += 1;
    }
    test::Chi2Result res = test::chi2FromCounts(observed, expected, samples, 0.01, 5);
    EXPECT_TRUE(res.passed) << res.message;
    EXPECT_EQ(negatives > 0, f.hasNegativeLobes());
    // The sampled density is the filter's absolute value normalised (tabulations are within
    // 1e-4 of the peak, the gaussian's 1 - exp(-radius^2 / (2 sigma^2)); but where |f| has
    // a kink, at a zero of the filter, it is cut off within the table's step).
    float norm = f.pdf(Vec2f(0, 0)) / f.evaluate(Vec2f(0, 0));
    float step = 1.0f / 256;
    auto nearZero = [&](float v) { return f.evaluate(Vec2f(v - step, 0)) * f.evaluate(Vec2f(v + step, 0)) <= 0; };
    for (int k = 0; k <= 2000; ++k) {
        float t = -r + 2 * r * float(k) / 2000;
        for (Vec2f o : {Vec2f(t, 0), Vec2f(t, 0.37f * t)}) {
            if (f.hasNegativeLobes() && (nearZero(o.x) || nearZero(o.y))) continue;
            ASSERT_NEAR(f.pdf(o) / norm, std::abs(f.evaluate(o)), 1e-4 * f.evaluate(Vec2f(0, 0))) << o.x << " " << o.y;
        }
    }
}

LoadedScene load(const std::string &text) { return loadSceneFromString(text, "test.json", {false}); }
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
    checkFilter(PixelFilter::mitchell(2, 1.0f / 3, 1.0f / 3));
    checkFilter(PixelFilter::mitchell(1.5f, 0, 0.5f));  // Catmull-Rom, narrowed
    checkFilter(PixelFilter::lanczosSinc(3, 3));
    checkFilter(PixelFilter::lanczosSinc(4, 3));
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
    // Filters with negative lobes: each renderer's defaults, read back through the profile.
    PixelFilter m = filter(R"("mitchell")");  // B = C = 1/3, radius 2: 8/9 at the centre
    EXPECT_EQ(m.type(), PixelFilter::Type::Mitchell);
    EXPECT_EQ(m.radius(), 2.0f);
    EXPECT_FLOAT_EQ(m.evaluate(Vec2f(0, 0)), (8.0f / 9) * (8.0f / 9));
    PixelFilter cr = filter(R"("catmullrom")");  // B = 0, C = 1/2: 1 at the centre, 0 at 1
    EXPECT_FLOAT_EQ(cr.evaluate(Vec2f(0, 0)), 1);
    EXPECT_NEAR(cr.evaluate(Vec2f(1, 0)), 0, 1e-6f);
    PixelFilter mb = filter(R"({"type": "mitchell", "B": 0, "C": 0.5, "radius": 3})");
    EXPECT_NEAR(mb.evaluate(Vec2f(1.5f, 0)), 0, 1e-6f);  // Catmull-Rom stretched to 3
    PixelFilter l = filter(R"("lanczos")");  // Mitsuba 3: 3 lobes
    EXPECT_EQ(l.type(), PixelFilter::Type::LanczosSinc);
    EXPECT_EQ(l.radius(), 3.0f);
    const float pi = 3.14159265f;
    EXPECT_NEAR(l.evaluate(Vec2f(1.5f, 0)), -1 / (1.5f * pi) * (1 / (0.5f * pi)), 1e-6f);  // sinc(1.5) sinc(0.5)
    EXPECT_EQ(filter(R"({"type": "lanczos", "lobes": 2})").radius(), 2.0f);
    EXPECT_EQ(filter(R"("sinc")").radius(), 4.0f);  // pbrt-v4: radius 4, tau 3
    EXPECT_NEAR(filter(R"({"type": "sinc", "tau": 2, "radius": 2})").evaluate(Vec2f(0.5f, 0)),
                (2 / pi) * (0.7071068f * 4 / pi), 1e-6f);  // sinc(0.5) sinc(0.25)
    // Bad values and names: errors that say what was expected.
    auto error = [&](const std::string &f) {
        try {
            load(head + f + "}}");
        } catch (const std::exception &e) {
            return std::string(e.what());
        }
        return std::string("(no error)");
    };
    for (auto [f, expected] : std::vector<std::pair<std::string, std::string>>{
             {R"({"type": "lanczos", "lobes": 0})", "expected 1 to 32 lobes, got 0"},
             {R"({"type": "mitchell", "B": 4})", "is not positive at its centre"},
             {R"({"type": "sinc", "tau": -1})", "tau"},
             {R"("mitchel")", "did you mean \"mitchell\""}})
        EXPECT_NE(error(f).find(expected), std::string::npos) << error(f);
}

// An emitter filling the right half of the view, its edge on a pixel boundary: with the
// box each column is 0 or 1; with another filter, a column at distance e from the edge
// (its centre's) sees the emitter in the share of the filter's x-profile beyond -e, and
// columns farther than the radius are untouched, exactly (with negative lobes too, up to
// rounding: the pixel is its samples' signed mean). Tolerance: 4.5 sigmas of the column's mean, binomial
// for a filter without negative lobes; with them, of the weighted mean: its samples are 1
// with probability q (the share of |profile| beyond -e), s1 is the profile's integral over
// its absolute value's, and the variance of the signed mean p is about
// (q (1 - p)^2 + (1 - q) p^2) / (s1^4 N) (the 2D filter's mean weight is s1^2).
TEST(PixelFilter, RenderedEdgeIsBlurredByTheProfile) {
    const int w = 16, h = 8, spp = 1024;
    for (const char *filter : {R"("box")", R"("tent")", R"("triangle")", R"("gaussian")", R"("mitchell")",
                               R"("catmullrom")", R"("lanczos")", R"("sinc")"}) {
        SCOPED_TRACE(filter);
        std::string text = std::string(R"({"camera": {"resolution": [16, 8], "vfov": 90, "filter": )") + filter +
                           R"(}, "sampler": {"type": "independent", "samples": 1024},
            "integrator": {"type": "path_tracer_mats", "max_bounces": 0},
            "surfaces": [{"type": "quad", "size": [20, 20], "transform": {"translate": [10, 0, -1]},
                          "material": {"type": "diffuse_light", "emit": 1}}]})";
        auto scene = load(text);
        const PixelFilter &f = scene->camera.filter();
        RenderSettings opts;
        opts.threads = 2;
        opts.quiet = true;
        RenderStats stats;
        Image img = render(scene, opts, stats);
        std::vector<double> column(w, 0);
        for (int x = 0; x < w; ++x) {
            double e = x + 0.5 - w / 2;  // the column centre's distance past the edge
            double inside = 0, all = 0, absInside = 0, absAll = 0;  // the x-profile's integrals beyond -e, and in all
            for (int k = 0; k < 20000; ++k) {
                float o = -f.radius() + 2 * f.radius() * (float(k) + 0.5f) / 20000;
                float v = f.evaluate(Vec2f(o, 0));
                all += v;
                absAll += std::abs(v);
                if (o > -e) {
                    inside += v;
                    absInside += std::abs(v);
                }
            }
            double p = inside / all, q = absInside / absAll, s1 = all / absAll;
            double var = (q * (1 - p) * (1 - p) + (1 - q) * p * p) / (s1 * s1 * s1 * s1 * h * spp);
            double tol = 4.5 * std::sqrt(std::max(var, 1e-12));
            double mean = 0;
            for (int y = 0; y < h; ++y) mean += img.at(x, y).g / h;
            column[size_t(x)] = mean;
            if (inside == 0 || inside == all) {
                // (signed sums: exact but for the rounding of a sample's 1 to 1 - 6e-8)
                EXPECT_NEAR(mean, p, f.hasNegativeLobes() ? 1e-6 : 0) << "column " << x;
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
        if (f.hasNegativeLobes()) {
            // Ringing: the negative lobes darken the dark side next to the edge below 0 and
            // lift the bright side above 1 (by 0.0076 and more, 6 sigmas and more).
            EXPECT_LT(column[6], 0);
            EXPECT_GT(column[9], 1);
        }
    }
}
