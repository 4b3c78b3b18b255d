// Participating media: phase functions, distance sampling (transmittance-proportional and
// equiangular), transmittance, furnaces (inside, outside, inside glass, non-convex
// boundaries) and limits of density.
#include <gtest/gtest.h>
#include <openvdb/openvdb.h>
#include "media/density_grid.h"
#include "media/equiangular.h"
#include "media/medium.h"
#include "media/phase.h"
#include "render/renderer.h"
#include "tests/helpers.h"
#include "tests/stats.h"

using namespace musa;

namespace {

Image renderText(const std::string &text) { return test::renderScene(text, test::tempDir("media").string() + "/m.json"); }

struct Stats {
    double mean, se, sigma;
};
Stats stats(const Image &img) {
    double s = 0, s2 = 0, n = double(img.pixels().size());
    for (auto &c : img.pixels()) {
        s += c.average();
        s2 += c.average() * c.average();
    }
    double m = s / n, sig = std::sqrt(std::max(0.0, s2 / n - m * m));
    return {m, sig / std::sqrt(n), sig};
}

std::string furnace(const std::string &surfaces, const std::string &extra = "", const std::string &camera = "[0, 0, 4]") {
    return R"({"camera": {"transform": {"from": )" + camera + R"(, "at": [0, 0, 0]}, "vfov": 50, "resolution": [20, 20]},
        "sampler": {"type": "independent", "samples": 32}, "background": 1,
        "integrator": {"type": "volpath", "max_bounces": 1000}, )" + extra + R"(
        "surfaces": [)" + surfaces + "]}";
}

// A closed U-shaped prism (non-convex): the outline in xy, extruded along z in [-0.5, 0.5].
std::string writeUMesh(const std::filesystem::path &dir) {
    // Outline (counter-clockwise): outer U with a notch from the top.
    std::vector<Vec2f> o = {{-1, -1}, {1, -1}, {1, 1}, {0.5f, 1}, {0.5f, -0.5f}, {-0.5f, -0.5f}, {-0.5f, 1}, {-1, 1}};
    std::string s;
    for (auto &p : o) s += "v " + std::to_string(p.x) + " " + std::to_string(p.y) + " -0.5\n";
    for (auto &p : o) s += "v " + std::to_string(p.x) + " " + std::to_string(p.y) + " 0.5\n";
    int n = int(o.size());
    for (int i = 0; i < n; ++i) {  // sides, outward for a counter-clockwise outline
        int a = i + 1, b = (i + 1) % n + 1;
        s += "f " + std::to_string(a) + " " + std::to_string(b) + " " + std::to_string(b + n) + " " + std::to_string(a + n) + "\n";
    }
    // Caps as triangles of the U (split into 3 convex quads).
    int quads[3][4] = {{0, 1, 4, 5}, {1, 2, 3, 4}, {5, 6, 7, 0}};
    for (auto &q : quads) {
        s += "f " + std::to_string(q[3] + 1) + " " + std::to_string(q[2] + 1) + " " + std::to_string(q[1] + 1) + " " +
             std::to_string(q[0] + 1) + "\n";
        s += "f " + std::to_string(q[0] + 1 + n) + " " + std::to_string(q[1] + 1 + n) + " " + std::to_string(q[2] + 1 + n) +
             " " + std::to_string(q[3] + 1 + n) + "\n";
    }
    test::writeFile(dir / "u.obj", s);
    return (dir / "u.obj").string();
}

}  // namespace

TEST(Phase, HenyeyGreensteinSamplesMatchEval) {
    for (float g : {0.0f, 0.5f, -0.3f, 0.8f}) {
        HenyeyGreenstein hg(g);
        Vec3f wo = normalize(Vec3f(0.3f, -0.5f, 0.8f));
        auto r = test::chi2Directions(
            [&](PCG32 &rng) -> std::optional<Vec3f> {
                Vec3f wi;
                float pdf = hg.sample(wo, rng.next2D(), wi);
                EXPECT_NEAR(pdf, hg.eval(wo, wi), 1e-3f * pdf);
                return wi;
            },
            [&](const Vec3f &wi) { return double(hg.eval(wo, wi)); }, 300000, 20, 40, 0.01, 4, 1, 32);
        EXPECT_TRUE(r.passed) << "g = " << g << ": " << r.message;
        EXPECT_NEAR(r.integral, 1, 3e-3) << g;
    }
    // g > 0 scatters forward: wi continues along the ray (-wo).
    HenyeyGreenstein fwd(0.7f);
    EXPECT_GT(fwd.eval({0, 0, 1}, {0, 0, -1}), fwd.eval({0, 0, 1}, {0, 0, 1}));
}

// The forced in-scattering point: drawn in proportion to transmittance on [0, tMax), one
// channel at a time, with the pdf averaged over channels (a chromatic medium here).
TEST(Distance, TruncatedTransmittanceSamplingMatchesItsPdf) {
    Medium m(Color3(0.2f, 0.5f, 1.0f), Color3(0.6f, 0.9f, 2.0f), 0);
    for (float tMax : {0.3f, 2.0f, 40.0f}) {
        SCOPED_TRACE(tMax);
        float reported = 0, at = 0;
        auto r = test::chi2Line([&](PCG32 &rng) -> std::optional<double> {
            float t, pdf;
            if (!m.sampleTruncated(tMax, rng.nextFloat(), rng.nextFloat(), t, pdf)) return std::nullopt;
            reported = pdf;
            at = t;
            return t;
        }, [&](double t) { return m.pdfTruncated(tMax, float(t)); }, tMax, 1, 400000, 80, 0.01, 3);
        EXPECT_TRUE(r.passed) << r.message;
        EXPECT_NEAR(r.integral, 1, 2e-3);
        EXPECT_NEAR(reported, m.pdfTruncated(tMax, at), 1e-5f * reported);  // pdf at sampling = pdf()
    }
    EXPECT_EQ(m.pdfTruncated(1, 1.0f), 0.0f);  // outside [0, tMax)
    EXPECT_EQ(m.pdfTruncated(1, -0.1f), 0.0f);
}

// Equiangular sampling toward a point: density proportional to 1 / squared distance along
// the segment, for a point beside the segment, beyond its end, behind its origin, almost
// on the ray, and an unbounded segment.
TEST(Distance, EquiangularMatchesItsPdfAndFollowsInverseSquare) {
    const Vec3f o(0, 0, 0), d(1, 0, 0);
    struct Case {
        Vec3f c;
        float tMax;
    };
    const Case cases[] = {{{1, 0.3f, 0}, 3}, {{5, 1, 0}, 3}, {{-1, 0.5f, 0.5f}, 2}, {{0.5f, 1e-3f, 0}, 1}, {{2, 0.5f, 0}, INFINITY}};
    for (const Case &k : cases) {
        SCOPED_TRACE(testing::Message() << "c = " << k.c.x << "," << k.c.y << "," << k.c.z << " tMax " << k.tMax);
        Equiangular eq(o, d, k.c, k.tMax);
        ASSERT_TRUE(eq.valid());
        float reported = 0, at = 0;
        auto r = test::chi2Line([&](PCG32 &rng) -> std::optional<double> {
            float t, pdf;
            if (!eq.sample(rng.nextFloat(), t, pdf)) return std::nullopt;
            reported = pdf;
            at = t;
            return t;
        }, [&](double t) { return eq.pdf(float(t)); }, k.tMax, 2, 400000, 80, 0.01, 5, 1, 256);
        EXPECT_TRUE(r.passed) << r.message;
        EXPECT_GT(r.accepted, 0.999);
        EXPECT_NEAR(r.integral, 1, 2e-3);
        EXPECT_NEAR(reported, eq.pdf(at), 1e-5f * reported);
        // The shape: pdf(t) |p(t) - c|^2 is constant along the segment.
        auto r2 = [&](float t) { return lengthSquared(o + d * t - k.c); };
        float t0 = 0.1f, t1 = std::isfinite(k.tMax) ? 0.9f * k.tMax : 7.0f;
        EXPECT_NEAR(eq.pdf(t0) * r2(t0), eq.pdf(t1) * r2(t1), 1e-4f * eq.pdf(t0) * r2(t0));
    }
    EXPECT_FALSE(Equiangular(o, d, {1, 1, 0}, 0).valid());  // empty segment
    EXPECT_EQ(Equiangular(o, d, {1, 1, 0}, 2).pdf(2.5f), 0.0f);
}

TEST(Media, TransmittanceThroughSphereSlabAndU) {
    auto dir = test::tempDir("tr");
    std::string u = writeUMesh(dir);
    auto s = loadSceneFromString(R"({"camera": {}, "media": [{"name": "m", "type": "homogeneous", "total": [1.3, 0.5, 2]}],
        "surfaces": [
            {"type": "sphere", "radius": 0.5, "interior": "m", "transform": {"translate": [0, 0, -3]}},
            {"type": "mesh", "filename": ")" + u + R"(", "interior": "m", "transform": {"translate": [5, 0, 0]}}]})",
                                 (dir / "t.json").string(), {false});
    // Through the sphere's centre: chord 1.
    Color3 t = s->transmittance(Ray({0, 0, 0}, {0, 0, -6}, 0, 1), nullptr);
    EXPECT_NEAR(t.r, std::exp(-1.3f), 1e-4f);
    EXPECT_NEAR(t.b, std::exp(-2.0f), 1e-4f);
    // Off-centre: chord 2 sqrt(r^2 - 0.3^2) = 0.8.
    t = s->transmittance(Ray({0.3f, 0, 0}, {0, 0, -6}, 0, 1), nullptr);
    EXPECT_NEAR(t.g, std::exp(-0.5f * 0.8f), 1e-4f);
    // Across both arms of the U at y = 0.5: two pieces of 0.5 each, a gap between.
    t = s->transmittance(Ray({3, 0.5f, 0}, {4, 0, 0}, 0, 1), nullptr);
    EXPECT_NEAR(t.r, std::exp(-1.3f * 1.0f), 1e-4f);
    // Through the base at y = -0.75: 2 units of medium.
    t = s->transmittance(Ray({3, -0.75f, 0}, {4, 0, 0}, 0, 1), nullptr);
    EXPECT_NEAR(t.r, std::exp(-1.3f * 2.0f), 1e-4f);
}

TEST(Media, WhiteMediumUnderWhiteSkyIsWhite) {
    // No absorption: every path leaves eventually, with weight 1 on average.
    Image img = renderText(furnace(R"({"type": "sphere", "radius": 1, "interior": "fog"})",
                                   R"("media": [{"name": "fog", "type": "homogeneous", "total": 3, "albedo": 1,
                                       "phase_function": {"type": "hg", "g": 0.4}}],)"));
    Stats s = stats(img);
    EXPECT_NEAR(s.mean, 1, 4 * s.se + 1e-3) << s.sigma;
}

TEST(Media, DenseWhiteMediumIsWhiteWithoutADepthCap) {
    // sigma_t * radius = 15: walks of hundreds of scattering events. Russian roulette (not
    // max_bounces, here 2) ends them, so the furnace stays white; a cap on medium bounces
    // visibly darkens it, which shows the test can tell.
    std::string text = furnace(R"({"type": "sphere", "radius": 1, "interior": "fog"})",
                               R"("media": [{"name": "fog", "type": "homogeneous", "total": 15, "albedo": 1}],)");
    text.replace(text.find(R"("max_bounces": 1000)"), 19, R"("max_bounces": 2)");
    Stats s = stats(renderText(text));
    EXPECT_NEAR(s.mean, 1, 4 * s.se + 1e-3) << s.sigma;
    text.replace(text.find(R"("max_bounces": 2)"), 16, R"("max_bounces": 2, "max_medium_bounces": 4)");
    Stats capped = stats(renderText(text));
    EXPECT_LT(capped.mean, 0.9) << capped.sigma;
}

TEST(Media, CameraInsideTheMediumIsFound) {
    std::string text = furnace(R"({"type": "sphere", "radius": 3, "interior": "fog"})",
                               R"("media": [{"name": "fog", "type": "homogeneous", "total": [1, 2, 0.5], "albedo": 1}],)",
                               "[0.5, 0.2, 0.3]");
    auto scene = loadSceneFromString(text, "in.json", {false});
    ASSERT_NE(scene->cameraMedium, nullptr);
    Image img = renderText(text);
    Stats s = stats(img);
    EXPECT_NEAR(s.mean, 1, 4 * s.se + 1e-3) << s.sigma;  // chromatic sigma_t, still white
}

TEST(Media, MediumInsideGlassConservesEnergy) {
    Image img = renderText(furnace(R"({"type": "sphere", "radius": 1, "interior": "murk",
                                       "material": {"type": "dielectric", "ior": 1.33}})",
                                   R"("media": [{"name": "murk", "type": "homogeneous", "total": 2, "albedo": 1}],)"));
    Stats s = stats(img);
    EXPECT_NEAR(s.mean, 1, 4 * s.se + 2e-3) << s.sigma;
}

TEST(Media, NonConvexBoundaryHasNoLeaks) {
    auto dir = test::tempDir("u");
    std::string u = writeUMesh(dir);
    Image img = renderText(furnace(R"({"type": "mesh", "filename": ")" + u + R"(", "interior": "fog",
                                       "transform": {"rotate": [30, 1, 1, 0]}})",
                                   R"("media": [{"name": "fog", "type": "homogeneous", "total": 4, "albedo": 1}],)"));
    Stats s = stats(img);
    EXPECT_NEAR(s.mean, 1, 4 * s.se + 1e-3) << s.sigma;
}

TEST(Media, ThinIsInvisibleAndDenseIsOpaque) {
    const char *base = R"({"camera": {"transform": {"from": [0, 0, 4], "at": [0, 0, 0]}, "vfov": 30, "resolution": [16, 16]},
        "sampler": {"type": "independent", "samples": 16}, "background": 1, "integrator": {"type": "volpath"},
        "surfaces": [{"type": "constant_medium", "density": DENSITY,
                      "phase_function": {"type": "isotropic_phase_function", "albedo": 0},
                      "boundary": {"type": "sphere", "radius": 1}}]})";
    auto make = [&](const char *d) {
        std::string t = base;
        t.replace(t.find("DENSITY"), 7, d);
        return t;
    };
    Stats thin = stats(renderText(make("1e-6")));
    EXPECT_NEAR(thin.mean, 1, 1e-4);
    Image dense = renderText(make("1e4"));
    EXPECT_LT(dense.at(8, 8).average(), 1e-6f);  // the centre pixel sees only the black medium
    EXPECT_NEAR(dense.at(0, 0).average(), 1, 1e-6f);  // the corner sees the sky
}

TEST(Media, InwardFacingBoundaryStillHoldsTheMedium) {
    // A box of quads whose normals point inward (easy to write by hand): the medium goes
    // inside it, not into the unbounded outside.
    auto box = [](bool outward) {
        const char *in[] = {R"([{"rotate": [-90, 1, 0, 0]}, {"translate": [0, -1, 0]}])",
                            R"([{"rotate": [90, 1, 0, 0]}, {"translate": [0, 1, 0]}])",
                            R"([{"rotate": [90, 0, 1, 0]}, {"translate": [-1, 0, 0]}])",
                            R"([{"rotate": [-90, 0, 1, 0]}, {"translate": [1, 0, 0]}])",
                            R"([{"rotate": [180, 0, 1, 0]}, {"translate": [0, 0, 1]}])",
                            R"([{"translate": [0, 0, -1]}])"};
        const char *out[] = {R"([{"rotate": [90, 1, 0, 0]}, {"translate": [0, -1, 0]}])",
                             R"([{"rotate": [-90, 1, 0, 0]}, {"translate": [0, 1, 0]}])",
                             R"([{"rotate": [-90, 0, 1, 0]}, {"translate": [-1, 0, 0]}])",
                             R"([{"rotate": [90, 0, 1, 0]}, {"translate": [1, 0, 0]}])",
                             R"([{"translate": [0, 0, 1]}])",
                             R"([{"rotate": [180, 0, 1, 0]}, {"translate": [0, 0, -1]}])"};
        std::string s;
        for (int i = 0; i < 6; ++i)
            s += std::string(i ? "," : "") + R"({"type": "quad", "size": 2, "transform": )" + (outward ? out : in)[i] + "}";
        return R"({"camera": {"transform": {"from": [0, 0, 5]}}, "surfaces": [{"type": "constant_medium", "density": 1,
                   "boundary": {"type": "group", "children": [)" + s + "]}}]}";
    };
    for (bool outward : {true, false}) {
        auto scene = loadSceneFromString(box(outward), "inward.json", {false});
        EXPECT_EQ(scene->cameraMedium, nullptr) << outward;
        EXPECT_NE(scene->mediumAt({0.1f, 0.2f, 0.3f}, nullptr), nullptr) << outward;
        EXPECT_EQ(scene->mediumAt({3, 0.2f, 0.3f}, nullptr), nullptr) << outward;
    }
}

TEST(Media, InwardFacingMeshBoundaryStillHoldsTheMedium) {
    // The same check for an OBJ box whose faces wind inward: the mesh's area sampling
    // must work before the scene is built (meshes that emit nothing get no distribution).
    auto dir = test::tempDir("inwardmesh");
    std::string obj = "v -1 -1 -1\nv 1 -1 -1\nv 1 1 -1\nv -1 1 -1\nv -1 -1 1\nv 1 -1 1\nv 1 1 1\nv -1 1 1\n";
    const char *outwardFaces = "f 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 4 8 7 3\nf 1 5 8 4\nf 2 3 7 6\n";
    const char *inwardFaces = "f 1 2 3 4\nf 5 8 7 6\nf 1 5 6 2\nf 4 3 7 8\nf 1 4 8 5\nf 2 6 7 3\n";
    for (bool outward : {true, false}) {
        test::writeFile(dir / "box.obj", obj + (outward ? outwardFaces : inwardFaces));
        test::writeFile(dir / "s.json", R"({"camera": {"transform": {"from": [0, 0, 5]}}, "surfaces": [
            {"type": "constant_medium", "density": 1, "boundary": {"type": "mesh", "filename": "box.obj"}}]})");
        auto scene = loadScene((dir / "s.json").string(), {false});
        EXPECT_EQ(scene->warnings.size(), outward ? 0u : 1u);
        EXPECT_NE(scene->mediumAt({0.1f, 0.2f, 0.3f}, nullptr), nullptr) << outward;
        EXPECT_EQ(scene->mediumAt({3, 0.2f, 0.3f}, nullptr), nullptr) << outward;
    }
}

namespace {

// A heterogeneous medium for the tracking tests: a random 6x5x4 grid (a corner block
// empty, so the walk crosses blocks with no density) in a rotated, stretched box.
struct GridCase {
    std::shared_ptr<const DensityGrid> grid;
    Transform toWorld;
    Medium medium;
    // sigma_t of channel c at distance t along the unit ray (o, d), from the grid itself.
    Color3 sigmaT(const Vec3f &o, const Vec3f &d, float t) const {
        return medium.sigmaT() * grid->lookup(toWorld.inverse().point(o + d * t));
    }
    static std::vector<float> values() {
        PCG32 rng(5, 9);
        std::vector<float> v(6 * 5 * 4);
        for (int z = 0; z < 4; ++z)
            for (int y = 0; y < 5; ++y)
                for (int x = 0; x < 6; ++x) v[size_t((z * 5 + y) * 6 + x)] = (x < 2 && y < 2) ? 0 : 3 * rng.nextFloat();
        return v;
    }
    static std::shared_ptr<const DensityGrid> makeGrid() { return std::make_shared<const DensityGrid>(6, 5, 4, values()); }
    GridCase(Color3 sigmaA, Color3 sigmaS)
        : grid(makeGrid()),
          toWorld(Transform::translate({-1, -0.5f, -0.8f}) * Transform::rotate(25, {0.3f, 1, 0.2f}) *
                  Transform::scale({2, 1.2f, 1.5f})),
          medium(sigmaA, sigmaS, 0, grid, toWorld) {}
};

// Optical depth from 0 to each of `steps` + 1 points of [0, tMax] (midpoint rule, fine).
std::vector<Color3> opticalDepth(const GridCase &g, const Vec3f &o, const Vec3f &d, double tMax, int steps) {
    std::vector<Color3> tau(size_t(steps) + 1);
    for (int i = 0; i < steps; ++i)
        tau[size_t(i) + 1] = tau[size_t(i)] + g.sigmaT(o, d, float((i + 0.5) * tMax / steps)) * float(tMax / steps);
    return tau;
}

Color3 expTau(const Color3 &tau) { return Color3(std::exp(-tau.r), std::exp(-tau.g), std::exp(-tau.b)); }

}  // namespace

// Trilinear on cell centres (exact at the centres, clamped at the border, 0 outside) and
// every block's maximum bounds the lookups inside the block.
TEST(DensityGrid, LookupInterpolatesCellCentresAndBlocksBoundIt) {
    auto grid = GridCase::makeGrid();
    std::vector<float> v = GridCase::values();
    PCG32 rng(3, 4);
    for (int z = 0; z < 4; ++z)
        for (int y = 0; y < 5; ++y)
            for (int x = 0; x < 6; ++x)
                ASSERT_NEAR(grid->lookup({(float(x) + 0.5f) / 6, (float(y) + 0.5f) / 5, (float(z) + 0.5f) / 4}),
                            v[size_t((z * 5 + y) * 6 + x)], 1e-5f);
    // Halfway between two centres along x: their mean.
    float a = grid->lookup({2.5f / 6, 3.5f / 5, 1.5f / 4}), b = grid->lookup({3.5f / 6, 3.5f / 5, 1.5f / 4});
    EXPECT_NEAR(grid->lookup({3.0f / 6, 3.5f / 5, 1.5f / 4}), 0.5f * (a + b), 1e-5f);
    EXPECT_NEAR(grid->lookup({0.01f / 6, 3.5f / 5, 1.5f / 4}), grid->lookup({0.5f / 6, 3.5f / 5, 1.5f / 4}), 1e-6f);
    EXPECT_EQ(grid->lookup({-0.01f, 0.5f, 0.5f}), 0.0f);
    EXPECT_EQ(grid->lookup({0.5f, 1.01f, 0.5f}), 0.0f);
    EXPECT_EQ(grid->lookup({0.1f, 0.1f, 0.5f}), 0.0f);  // the empty corner
    for (int i = 0; i < 100000; ++i) {
        Vec3f p(rng.nextFloat(), rng.nextFloat(), rng.nextFloat());
        int bx = std::min(grid->blocks(0) - 1, int(p.x * grid->blocks(0)));
        int by = std::min(grid->blocks(1) - 1, int(p.y * grid->blocks(1)));
        int bz = std::min(grid->blocks(2) - 1, int(p.z * grid->blocks(2)));
        ASSERT_LE(grid->lookup(p), grid->blockMax(bx, by, bz)) << p.x << " " << p.y << " " << p.z;
        ASSERT_LE(grid->blockMax(bx, by, bz), grid->maxValue());
    }
    // A .vol file reads back as written.
    VolFile vol{{6, 5, 4}, {}, {-1, 0, 2}, {1, 3, 4}};
    for (int i = 0; i < 120; ++i) vol.values.push_back(float(i) * 0.25f);
    auto path = test::tempDir("vol") / "g.vol";
    writeVolFile(path, vol);
    VolFile back = readVolFile(path);
    EXPECT_EQ(back.resolution, vol.resolution);
    EXPECT_EQ(back.values, vol.values);
    EXPECT_EQ(back.boundsMax.y, 3.0f);
}

// Ratio tracking is an unbiased estimate of exp(-optical depth) per channel, for paths
// that start outside the box, inside it, and end inside it.
TEST(HeterogeneousMedium, RatioTrackingMatchesTheOpticalDepth) {
    // Chromatic, denser, and grey and dense enough for Russian roulette on small estimates.
    for (Color3 scale : {Color3(1), Color3(2.5f), Color3(3.75f, 2.5f, 11.25f)}) {
    SCOPED_TRACE(scale.r);
    GridCase g(Color3(0.4f, 1.2f, 0.1f) * scale, Color3(0.8f, 0.6f, 0.3f) * scale);
    struct Path {
        Vec3f o, d;
        float dist;
    };
    std::vector<Path> paths = {{{-3, 0, 0}, normalize(Vec3f(1, 0.05f, 0.1f)), INFINITY},
                               {{-0.2f, 0.1f, 0.2f}, normalize(Vec3f(0.2f, 1, -0.3f)), INFINITY},
                               {{2, 1.5f, 0.5f}, normalize(Vec3f(-1, -0.6f, -0.2f)), 2.5f}};
    for (const Path &p : paths) {
        double tMax = std::isinf(p.dist) ? 8 : p.dist;  // (the box is well within 8 of the origins)
        Color3 expected = expTau(opticalDepth(g, p.o, p.d, tMax, 40000).back());
        ASSERT_LT(expected.maxComponent(), 0.95f);  // the path crosses real density
        ASSERT_GT(std::min(expected.r, std::min(expected.g, expected.b)), 2e-4f);
        const int n = 100000;
        double s[3] = {}, s2[3] = {};
        PCG32 rng(7, 1);
        for (int k = 0; k < n; ++k) {  // the same path (to 1e-4 radians), seeded differently
            Vec3f jitter(rng.nextFloat() - 0.5f, rng.nextFloat() - 0.5f, rng.nextFloat() - 0.5f);
            Color3 t = g.medium.transmittance(p.o, normalize(p.d + jitter * 2e-4f), p.dist);
            for (int c = 0; c < 3; ++c) s[c] += t[c], s2[c] += double(t[c]) * t[c];
        }
        for (int c = 0; c < 3; ++c) {
            double mean = s[c] / n, se = std::sqrt(std::max(0.0, s2[c] / n - mean * mean) / n);
            EXPECT_NEAR(mean, expected[c], 4.5 * se + 1e-5) << "channel " << c << ", path from " << p.o.x;
        }
    }
    }
}

// Delta tracking with spectral tracking: in a grey medium the scattering distance has
// density sigma_t(t) T(t) (chi-square); in a chromatic one, the weighted events are
// unbiased per channel: E[w 1(scatter in [a, b))] = integral of sigma_s T over [a, b), and
// E[w 1(no scatter before tMax)] = T(tMax).
TEST(HeterogeneousMedium, DeltaTrackingSamplesDistancesInProportionToDensityTimesTransmittance) {
    const Vec3f o(-3, 0.1f, 0), d = normalize(Vec3f(1, 0.05f, 0.1f));
    {
        GridCase g(Color3(0.3f), Color3(0.9f));
        const float tMax = 5.5f;  // ends inside the box
        const int steps = 20000;
        auto tau = opticalDepth(g, o, d, tMax, steps);
        auto r = test::chi2Line([&](PCG32 &rng) -> std::optional<double> {
            MediumSample m = g.medium.sample(Ray(o, d), tMax, rng.nextFloat(), rng.nextFloat());
            if (!m.scattered) return std::nullopt;
            EXPECT_NEAR(m.weight.r, 0.75f, 1e-5f);  // the albedo
            return m.t;
        }, [&](double t) {
            size_t i = std::min(size_t(steps), size_t(t / tMax * steps));
            return double(g.sigmaT(o, d, float(t)).r) * std::exp(-double(tau[i].r));
        }, tMax, 1, 300000, 60, 0.01, 1, 1, 1024);  // (fine: the density jumps where the ray enters the box)
        EXPECT_TRUE(r.passed) << r.message;
        EXPECT_GT(r.accepted, 0.3);
        EXPECT_NEAR(r.integral, 1 - std::exp(-double(tau.back().r)), 2e-3);
    }
    GridCase g(Color3(0.4f, 1.2f, 0.1f), Color3(0.8f, 0.6f, 0.3f));
    const float tMax = INFINITY, span = 8;
    const int steps = 16000, bins = 8, n = 200000;
    auto tau = opticalDepth(g, o, d, span, steps);
    std::vector<Color3> expected(bins + 1);
    for (int i = 0; i < steps; ++i) {
        float t = (float(i) + 0.5f) * span / steps;
        Color3 ss = g.medium.sigmaS() * g.grid->lookup(g.toWorld.inverse().point(o + d * t));
        expected[size_t(i * bins / steps)] += ss * expTau(tau[size_t(i)] * 0.5f + tau[size_t(i) + 1] * 0.5f) * (span / steps);
    }
    expected[bins] = expTau(tau.back());
    std::vector<std::array<double, 3>> s(bins + 1), s2(bins + 1);
    PCG32 rng(17, 3);
    for (int k = 0; k < n; ++k) {
        MediumSample m = g.medium.sample(Ray(o, d), tMax, rng.nextFloat(), rng.nextFloat());
        size_t b = m.scattered ? std::min(size_t(bins - 1), size_t(m.t / span * bins)) : size_t(bins);
        ASSERT_TRUE(!m.scattered || m.t < span);
        for (int c = 0; c < 3; ++c) s[b][size_t(c)] += m.weight[c], s2[b][size_t(c)] += double(m.weight[c]) * m.weight[c];
    }
    for (int b = 0; b <= bins; ++b)
        for (int c = 0; c < 3; ++c) {
            double mean = s[size_t(b)][size_t(c)] / n;
            double se = std::sqrt(std::max(0.0, s2[size_t(b)][size_t(c)] / n - mean * mean) / n);
            EXPECT_NEAR(mean, expected[size_t(b)][c], 4.5 * se + 2e-4) << "bin " << b << " channel " << c;
        }
}

// A grid in a sphere that lets every path out: white, as the homogeneous furnace.
TEST(HeterogeneousMedium, WhiteGridUnderWhiteSkyIsWhite) {
    Image img = renderText(furnace(R"({"type": "sphere", "radius": 1, "interior": "cloud"})",
                                   R"("media": [{"name": "cloud", "type": "heterogeneous", "total": [4, 2, 6], "albedo": 1,
                                       "resolution": [2, 2, 2], "values": [0, 1, 2, 0.5, 1.5, 0, 3, 1],
                                       "bounds": [[-0.8, -0.8, -0.8], [0.8, 0.8, 0.8]],
                                       "phase_function": {"type": "hg", "g": 0.4}}],)"));
    Stats s = stats(img);
    EXPECT_NEAR(s.mean, 1, 4 * s.se + 1e-3) << s.sigma;
}

// An OpenVDB file (as Blender writes smoke): the "density" grid, made dense over its active
// voxels, in the box their cells fill; values at voxel centres come back exactly.
TEST(HeterogeneousMedium, ReadsOpenVdbGrids) {
    openvdb::initialize();
    auto dir = test::tempDir("vdb");
    auto density = openvdb::FloatGrid::create(0.0f);
    density->setName("density");
    // Voxels 0.1 wide, index (0, 0, 0) centred on world (1, 2, 3).
    auto xf = openvdb::math::Transform::createLinearTransform(0.1);
    xf->postTranslate(openvdb::Vec3d(1, 2, 3));
    density->setTransform(xf);
    auto acc = density->getAccessor();
    acc.setValue(openvdb::Coord(-2, 0, 1), 0.5f);
    acc.setValue(openvdb::Coord(3, 4, 1), 2.0f);
    acc.setValue(openvdb::Coord(0, 1, 5), 1.0f);
    auto heat = openvdb::FloatGrid::create(0.0f);
    heat->setName("temperature");
    heat->getAccessor().setValue(openvdb::Coord(0, 0, 0), 7.0f);
    openvdb::io::File out((dir / "smoke.vdb").string());
    out.write({density, heat});
    out.close();

    VolFile vol = readVdbFile(dir / "smoke.vdb", "");
    EXPECT_EQ(vol.resolution, (std::array<int, 3>{6, 5, 5}));  // x -2..3, y 0..4, z 1..5
    EXPECT_NEAR(vol.boundsMin.x, 1 - 0.25f, 1e-6f);
    EXPECT_NEAR(vol.boundsMin.y, 2 - 0.05f, 1e-6f);
    EXPECT_NEAR(vol.boundsMax.z, 3 + 0.55f, 1e-6f);
    auto at = [&](int x, int y, int z) { return vol.values[size_t(((z - 1) * 5 + y) * 6 + (x + 2))]; };
    EXPECT_EQ(at(-2, 0, 1), 0.5f);
    EXPECT_EQ(at(3, 4, 1), 2.0f);
    EXPECT_EQ(at(0, 1, 5), 1.0f);
    EXPECT_EQ(at(0, 0, 1), 0.0f);
    EXPECT_EQ(readVdbFile(dir / "smoke.vdb", "temperature").values, std::vector<float>{7.0f});

    // Through the scene: the medium's density at world points is the grid's.
    test::writeFile(dir / "s.json", R"({"camera": {}, "media": [{"name": "m", "type": "heterogeneous", "filename": "smoke.vdb",
        "total": 2}], "surfaces": [{"type": "sphere", "radius": 5, "interior": "m"}]})");
    auto scene = loadScene((dir / "s.json").string(), {false});
    const Medium &m = *scene->media[0];
    EXPECT_EQ(m.majorant(), 4.0f);
    EXPECT_FALSE(m.homogeneous());
    // Along z through the centre of voxel (3, 4, 1), a corner of the box: the lookup is 2 from
    // the box's face to the voxel's centre, then falls to 0 at the next centre, so the optical
    // depth is 2 (sigma_t) * 2 * 0.1 (one voxel of density 2); a ratio-tracking average of it.
    PCG32 rng(2, 2);
    double sum = 0, sum2 = 0;
    const int n = 20000;
    for (int k = 0; k < n; ++k) {
        Vec3f jitter(rng.nextFloat() - 0.5f, rng.nextFloat() - 0.5f, 0);
        double t = m.transmittance({1.3f, 2.4f, 2}, normalize(Vec3f(0, 0, 1) + jitter * 2e-5f), 3).r;
        sum += t, sum2 += t * t;
    }
    double mean = sum / n, se = std::sqrt((sum2 / n - mean * mean) / n);
    EXPECT_NEAR(mean, std::exp(-0.4), 4.5 * se + 1e-4);
    EXPECT_THROW(readVdbFile(dir / "smoke.vdb", "velocity"), std::runtime_error);
    try {
        readVdbFile(dir / "smoke.vdb", "velocity");
    } catch (const std::runtime_error &e) {
        EXPECT_NE(std::string(e.what()).find("no grid called \"velocity\" (the file has density, temperature)"), std::string::npos)
            << e.what();
    }
}
