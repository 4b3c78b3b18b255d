// Textures: image decoding (sRGB to linear, raw, HDR), bilinear and closest lookup, wrap modes,
// checker and marble patterns, and placement transforms.
#include <gtest/gtest.h>
#include <stb_image_write.h>
#include "core/color.h"
#include "core/half_image.h"
#include "core/rng.h"
#include "tests/helpers.h"

using namespace musa;

namespace {
SurfaceHit at(Vec2f uv, Vec3f p = Vec3f(0)) { return test::hitAt(p, uv); }
}  // namespace

TEST(Color, SrgbCurveRoundTrips) {
    EXPECT_NEAR(srgbToLinear(0.5f), 0.214041f, 1e-5f);
    EXPECT_NEAR(srgbToLinear(0.04f), 0.04f / 12.92f, 1e-7f);
    for (float v = 0; v <= 1; v += 0.01f) EXPECT_NEAR(linearToSrgb(srgbToLinear(v)), v, 1e-5f);
}

TEST(ImageTexture, DecodesSrgbAndLooksUpBilinearly) {
    auto dir = test::tempDir("tex");
    // 2x1 image: left texel 128 grey, right texel white.
    unsigned char px[6] = {128, 128, 128, 255, 255, 255};
    stbi_write_png((dir / "g.png").c_str(), 2, 1, 3, px, 6);
    auto t = test::makeTexture(R"({"type": "image", "filename": "g.png"})", dir);
    float lin = srgbToLinear(128 / 255.0f);
    EXPECT_NEAR(t->eval(at({0.25f, 0.5f})).r, lin, 1e-5f);  // texel centre
    EXPECT_NEAR(t->eval(at({0.75f, 0.5f})).g, 1, 1e-5f);
    EXPECT_NEAR(t->eval(at({0.5f, 0.5f})).b, 0.5f * (lin + 1), 1e-5f);  // halfway
    EXPECT_NEAR(t->eval(at({1.25f, 0.5f})).r, lin, 1e-5f);  // wraps
    EXPECT_NEAR(t->eval(at({-0.75f, 3.5f})).r, lin, 1e-5f);
    auto raw = test::makeTexture(R"({"type": "image", "filename": "g.png", "raw": true})", dir);
    EXPECT_NEAR(raw->eval(at({0.25f, 0.5f})).r, 128 / 255.0f, 1e-5f);
}

// What darts' exporter writes from Blender's Image Texture node: wrap modes per axis
// (repeat, Blender's "CLAMP"/extend, black) and closest-texel lookup.
TEST(ImageTexture, WrapModesAndClosestTexel) {
    auto dir = test::tempDir("texwrap");
    unsigned char px[6] = {0, 0, 0, 255, 255, 255};  // 2x1: black, white
    stbi_write_png((dir / "w.png").c_str(), 2, 1, 3, px, 6);
    auto clamped = test::makeTexture(R"({"type": "image", "filename": "w.png", "raw": true,
        "wrap mode x": "CLAMP", "wrap mode y": "repeat"})", dir);
    EXPECT_NEAR(clamped->eval(at({1.3f, 0.5f})).r, 1, 1e-6f);   // the right edge extends
    EXPECT_NEAR(clamped->eval(at({-0.4f, 7.5f})).r, 0, 1e-6f);  // the left edge extends
    EXPECT_NEAR(clamped->eval(at({0.99f, 0.5f})).r, 1, 1e-6f);  // no wrap to the black texel
    auto black = test::makeTexture(R"({"type": "image", "filename": "w.png", "raw": true, "wrap mode": "black"})", dir);
    EXPECT_NEAR(black->eval(at({1.5f, 0.5f})).r, 0, 1e-6f);
    EXPECT_NEAR(black->eval(at({0.75f, 0.5f})).r, 1, 1e-6f);
    EXPECT_NEAR(black->eval(at({0.75f, 1.5f})).r, 0, 1e-6f);
    EXPECT_NEAR(black->eval(at({0.95f, 0.5f})).r, 0.6f, 1e-5f);  // fades to black past the last centre
    auto repeat = test::makeTexture(R"({"type": "image", "filename": "w.png", "raw": true})", dir);
    EXPECT_NEAR(repeat->eval(at({0.95f, 0.5f})).r, 0.6f, 1e-5f);  // toward the first texel
    EXPECT_NEAR(repeat->eval(at({0.05f, 0.5f})).r, 0.4f, 1e-5f);  // toward the last
    EXPECT_NEAR(black->eval(at({0.05f, 0.5f})).r, 0, 1e-6f);
    EXPECT_NEAR(clamped->eval(at({0.05f, 0.5f})).r, 0, 1e-6f);
    auto closest = test::makeTexture(R"({"type": "image", "filename": "w.png", "raw": true,
        "interpolation": "closest", "projection": "flat", "projection blend": 0, "output": "color"})", dir);
    EXPECT_EQ(closest->eval(at({0.45f, 0.5f})).r, 0);
    EXPECT_EQ(closest->eval(at({0.55f, 0.5f})).r, 1);
    EXPECT_THROW(test::makeTexture(R"({"type": "image", "filename": "w.png", "wrap mode": "mirrored"})", dir), SceneError);
    // Mitsuba 3's spelling, `bitmap` with `wrap_mode` "mirror": every other copy flipped.
    auto mirror = test::makeTexture(R"({"type": "bitmap", "filename": "w.png", "raw": true, "wrap_mode": "mirror"})", dir);
    EXPECT_NEAR(mirror->eval(at({0.95f, 0.5f})).r, 1, 1e-6f);   // the next copy starts white
    EXPECT_NEAR(mirror->eval(at({1.25f, 0.5f})).r, 1, 1e-6f);
    EXPECT_NEAR(mirror->eval(at({1.75f, 0.5f})).r, 0, 1e-6f);
    EXPECT_NEAR(mirror->eval(at({2.25f, 0.5f})).r, 0, 1e-6f);   // and the one after is as the first
    EXPECT_NEAR(mirror->eval(at({-0.25f, 0.5f})).r, 0, 1e-6f);
    EXPECT_NEAR(mirror->eval(at({-0.75f, 0.5f})).r, 1, 1e-6f);
    EXPECT_NEAR(mirror->eval(at({0.5f, 0.5f})).r, 0.5f, 1e-5f);  // inside, as any other mode
    EXPECT_THROW(test::makeTexture(R"({"type": "image", "filename": "w.png", "projection": "box"})", dir), SceneError);
    EXPECT_THROW(test::makeTexture(R"({"type": "image", "filename": "w.png", "output": "alpha"})", dir), SceneError);
}

// The exporter's Mix node: `factor`, "mix" blending, and a result clamped to [0, 1] on request.
TEST(MixTexture, ExporterFactorAndClampedResult) {
    auto t = test::makeTexture(R"({"type": "mix", "blend type": "mix", "factor": 0.25, "a": 2, "b": 6,
                                   "clamp factor": true, "clamp result": false})");
    EXPECT_NEAR(t->eval(at({0, 0})).g, 3, 1e-5f);
    auto c = test::makeTexture(R"({"type": "mix", "factor": 0.25, "a": 2, "b": 6, "clamp result": true})");
    EXPECT_NEAR(c->eval(at({0, 0})).g, 1, 1e-6f);
    EXPECT_THROW(test::makeTexture(R"({"type": "mix", "blend type": "multiply", "a": 1, "b": 1})"), SceneError);
}

TEST(ImageTexture, VIsUpAndRowZeroIsTheTop) {
    auto dir = test::tempDir("texv");
    unsigned char px[6] = {255, 0, 0, 0, 0, 255};  // 1x2: top red, bottom blue
    stbi_write_png((dir / "v.png").c_str(), 1, 2, 3, px, 3);
    auto t = test::makeTexture(R"({"type": "image", "filename": "v.png"})", dir);
    EXPECT_NEAR(t->eval(at({0.5f, 0.75f})).r, 1, 1e-5f);
    EXPECT_NEAR(t->eval(at({0.5f, 0.25f})).b, 1, 1e-5f);
}

TEST(ImageTexture, HdrAndExrAreLinear) {
    auto dir = test::tempDir("texhdr");
    Image img(2, 2, Color3(3.5f, 0.25f, 100));
    img.write((dir / "a.exr").string());
    img.write((dir / "a.hdr").string());
    img.write((dir / "a.pfm").string());
    for (const char *f : {"a.exr", "a.hdr", "a.pfm"}) {
        auto t = test::makeTexture(std::string(R"({"type": "image", "filename": ")") + f + "\"}", dir);
        Color3 c = t->eval(at({0.3f, 0.3f}));
        EXPECT_NEAR(c.r, 3.5f, 0.05f) << f;
        EXPECT_NEAR(c.b, 100, 1) << f;
    }
}

TEST(Checker, FollowsTheSineProduct) {
    auto t = test::makeTexture(R"({"type": "checker", "even": 1, "odd": 0, "scale": 0.5})");
    EXPECT_EQ(t->eval(at({}, {0.5f, 0.5f, 0.5f})).r, 1);    // all sines positive
    EXPECT_EQ(t->eval(at({}, {-0.5f, 0.5f, 0.5f})).r, 0);   // one negative
    EXPECT_EQ(t->eval(at({}, {-0.5f, -0.5f, 0.5f})).r, 1);  // two negative
    EXPECT_EQ(t->eval(at({}, {2.0f, 0.5f, 0.5f})).r, 0);    // x/scale = 4 > pi
}

// The checkerboard over (u, v), in Mitsuba 3's spelling (checks half a unit wide, color0
// where both coordinates' fractions are on the same side of 1/2) and pbrt-v4's (checks
// 1/uscale by 1/vscale, tex1 where floor(s) + floor(t) is even).
TEST(Checkerboard, FollowsEachRenderersConvention) {
    auto mi = test::makeTexture(R"({"type": "checkerboard", "color0": 1, "color1": 0})");
    EXPECT_EQ(mi->eval(at({0.25f, 0.25f})).r, 1);
    EXPECT_EQ(mi->eval(at({0.75f, 0.25f})).r, 0);
    EXPECT_EQ(mi->eval(at({0.75f, 0.75f})).r, 1);
    EXPECT_EQ(mi->eval(at({1.25f, 0.25f})).r, 1);  // repeats every unit
    EXPECT_EQ(mi->eval(at({-0.25f, 0.25f})).r, 0);
    auto def = test::makeTexture(R"({"type": "checkerboard"})");  // Mitsuba 3's defaults
    EXPECT_NEAR(def->eval(at({0.25f, 0.25f})).g, 0.4f, 1e-6f);
    EXPECT_NEAR(def->eval(at({0.75f, 0.25f})).g, 0.2f, 1e-6f);
    auto pb = test::makeTexture(R"({"type": "checkerboard", "tex1": 1, "tex2": 0, "uscale": 4, "vscale": 2})");
    EXPECT_EQ(pb->eval(at({0.1f, 0.1f})).r, 1);
    EXPECT_EQ(pb->eval(at({0.3f, 0.1f})).r, 0);   // s = 1.2
    EXPECT_EQ(pb->eval(at({0.3f, 0.6f})).r, 1);   // s = 1.2, t = 1.2
    EXPECT_EQ(pb->eval(at({-0.1f, 0.1f})).r, 0);  // s = -0.4: floor -1
    auto shifted = test::makeTexture(R"({"type": "checkerboard", "udelta": 0.5})");  // pbrt-v4's defaults: 1 and 0
    EXPECT_EQ(shifted->eval(at({0.25f, 0.25f})).r, 1);
    EXPECT_EQ(shifted->eval(at({0.75f, 0.25f})).r, 0);
    // The placement scales the pattern, as for image textures.
    auto placed = test::makeTexture(R"({"type": "checkerboard", "color0": 1, "color1": 0, "transform": {"scale": 2}})");
    EXPECT_EQ(placed->eval(at({0.75f, 0.25f})).r, 1);
    EXPECT_EQ(placed->eval(at({1.25f, 0.25f})).r, 0);
    EXPECT_NEAR(mi->average().r, 0.5f, 1e-6f);
    EXPECT_THROW(test::makeTexture(R"({"type": "checkerboard", "color0": 1, "tex2": 0})"), SceneError);
}

TEST(Texture, PlacementTransformScalesThePattern) {
    auto t = test::makeTexture(R"({"type": "checker", "even": 1, "odd": 0, "scale": 0.5,
                                   "transform": {"scale": 2}})");
    EXPECT_EQ(t->eval(at({}, {2.0f, 1.0f, 1.0f})).r, 1);  // = unplaced point (1, .5, .5)
    auto m = test::makeTexture(R"({"type": "checker", "even": 1, "odd": 0, "scale": 0.5,
        "mapping": {"type": "transform", "transform": {"translate": [1.5707963, 0, 0]}}})");
    EXPECT_EQ(m->eval(at({}, {2.0f, 0.5f, 0.5f})).r, 1);  // x = 0.43 after the shift
}

TEST(Marble, MixesVeinsAndBaseSmoothly) {
    auto t = test::makeTexture(R"({"type": "marble", "scale": 4, "veins": 0, "base": 1})");
    double lo = 1, hi = 0;
    for (int i = 0; i < 200; ++i) {
        float v = t->eval(at({}, {0.1f * i, 0.37f, 0.05f * i})).r;
        lo = std::min<double>(lo, v);
        hi = std::max<double>(hi, v);
        ASSERT_GE(v, 0);
        ASSERT_LE(v, 1);
    }
    EXPECT_LT(lo, 0.2);
    EXPECT_GT(hi, 0.8);
}

TEST(Image, WriteLeavesNoTemporaryFiles) {
    auto dir = test::tempDir("atomic");
    Image img(4, 4, Color3(0.5f));
    img.write((dir / "o.png").string());
    auto size = std::filesystem::file_size(dir / "o.png");
    EXPECT_GT(size, 0u);
    EXPECT_THROW(img.write((dir / "o.bmp").string()), std::runtime_error);
    for (auto &e : std::filesystem::directory_iterator(dir))
        EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos) << e.path();
    EXPECT_THROW(Image::read((dir / "missing.png").string()), std::runtime_error);
}

// An EXR whose offsets point past the end of the data (here at 2^64 - 1: found by
// fuzz_image) is a clean error, with no read outside the bytes (the sanitizer build checks).
TEST(Image, ExrSeekingPastTheEndIsAnError) {
    std::string bytes = test::readFile(std::string(MUSA_SOURCE_DIR) + "/tests/fuzz/corpus/image/regression_exr_seek_past_end");
    ASSERT_GT(bytes.size(), 1u);
    EXPECT_THROW(Image::decode(bytes.substr(1), ".exr"), std::runtime_error);  // the first byte picks the format
}

namespace {
bool sameTexels(const Image &img, const HalfImage &half) {
    for (int y = 0; y < img.height(); ++y)
        for (int x = 0; x < img.width(); ++x)
            for (int c = 0; c < 3; ++c)
                if (half.at(x, y)[c] != img.at(x, y)[c]) return false;
    return true;
}
}  // namespace

// Half-precision texels are used only where they hold every texel exactly: Radiance
// values (8-bit mantissas) across a wide range, dim and bright maps alike (the
// power-of-two factor moves them into half's range), zeros and half's subnormals.
TEST(HalfImage, KeepsEveryTexelExactlyOrDeclines) {
    PCG32 rng(3, 5);
    Image rgbe(64, 32);
    for (Color3 &c : rgbe.pixels()) {
        int e = int(rng.nextFloat() * 20) - 12;  // shared exponent: values from 2^-12 to 2^16
        for (int k = 0; k < 3; ++k) c[k] = std::ldexp(float(int(rng.nextFloat() * 256)), e - 8);
    }
    rgbe.at(5, 5) = Color3(78848, 0, -0.0f);  // chinese_garden_1k's sun: above half's 65504
    HalfImage half = HalfImage::exactCopy(rgbe);
    ASSERT_FALSE(half.empty());
    EXPECT_EQ(half.bytes(), size_t(64 * 32 * 6));
    EXPECT_TRUE(sameTexels(rgbe, half));
    EXPECT_EQ(half.at(5, 5)[0], 78848.0f);

    Image dim = rgbe;  // the same values 2^-40 as bright: below half's smallest subnormal
    for (Color3 &c : dim.pixels()) c = c * 0x1p-40f;
    half = HalfImage::exactCopy(dim);
    ASSERT_FALSE(half.empty());
    EXPECT_TRUE(sameTexels(dim, half));

    Image sub(3, 1);  // at half's scale (the largest is 65504): 2^-24 and 3 x 2^-20 are subnormals
    sub.at(0, 0) = Color3(65504, 0x1p-24f, 3 * 0x1p-20f);
    half = HalfImage::exactCopy(sub);
    ASSERT_FALSE(half.empty());
    EXPECT_TRUE(sameTexels(sub, half));
    sub.at(1, 0) = Color3(0x1p-25f);  // would round to 0 or 2^-24
    EXPECT_TRUE(HalfImage::exactCopy(sub).empty());

    EXPECT_FALSE(HalfImage::exactCopy(Image(4, 4)).empty());  // all zero
    Image wide = rgbe;  // 2^-30 next to 78848: no power of two fits both in half's range
    wide.at(1, 1) = Color3(0x1p-30f);
    EXPECT_TRUE(HalfImage::exactCopy(wide).empty());
    for (float bad : {1 + 0x1p-12f, 0.05f, -1.0f, INFINITY, NAN}) {  // rounding; sign; not finite
        Image img = rgbe;
        img.at(7, 3)[1] = bad;
        EXPECT_TRUE(HalfImage::exactCopy(img).empty()) << bad;
    }
}
