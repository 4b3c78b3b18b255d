// Shared helpers for tests: build scene objects from inline JSON.
#pragma once
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>
#include <string>
#include <gtest/gtest.h>
#include "core/image.h"
#include "materials/material.h"
#include "render/renderer.h"
#include "loader/scene_builder.h"
#include "loader/loader.h"
#include "integrators/registry.h"
#include "materials/registry.h"
#include "textures/registry.h"
#include "textures/texture.h"

namespace musa::test {

inline std::shared_ptr<SceneSource> testSource(const std::string &text = "{}") {
    auto src = std::make_shared<SceneSource>();
    src->filename = "test.json";
    src->text = text;
    src->dir = std::filesystem::temp_directory_path();
    src->printWarnings = false;
    return src;
}

/// Whether two images are the same size and the same, bit for bit.
inline bool sameBits(const Image &a, const Image &b) {
    return a.width() == b.width() && a.height() == b.height() &&
           std::memcmp(a.pixels().data(), b.pixels().data(), a.pixels().size() * sizeof(Color3)) == 0;
}

/// Whether two hit records hold the same surface point, bit for bit: position, normals,
/// uv, tangents, shading frame and primitive.
/// Mean of (a - b)^2 / (b^2 + 0.01) over all pixels and channels: the relative squared
/// error of an image against a reference (the denoisers' measure).
inline double relMse(const Image &a, const Image &b) {
    double e = 0;
    for (size_t i = 0; i < a.pixels().size(); ++i)
        for (int k = 0; k < 3; ++k) {
            double d = double(a.pixels()[i][k]) - double(b.pixels()[i][k]);
            e += d * d / (double(b.pixels()[i][k]) * b.pixels()[i][k] + 0.01);
        }
    return e / (3.0 * double(a.pixels().size()));
}

inline bool samePoint(const SurfaceHit &a, const SurfaceHit &b) {
    auto same = [](const Vec3f &x, const Vec3f &y) { return x.x == y.x && x.y == y.y && x.z == y.z; };
    return same(a.p, b.p) && same(a.ng, b.ng) && same(a.ns, b.ns) && a.uv.x == b.uv.x && a.uv.y == b.uv.y &&
           same(a.dpdu, b.dpdu) && same(a.dpdv, b.dpdv) && same(a.shading.s, b.shading.s) &&
           same(a.shading.t, b.shading.t) && same(a.shading.n, b.shading.n) && same(a.pError, b.pError) &&
           a.primId == b.primId;
}

inline MaterialPtr makeMaterial(const std::string &jsonText) {
    static json keep;  // Props refers to the json while the factory runs
    keep = json::parse(jsonText);
    SceneBuilder ctx(testSource(jsonText));
    Props p(keep, ctx.source, {});
    return materialRegistry().create(p, ctx);
}

inline TexturePtr makeTexture(const std::string &jsonText, const std::filesystem::path &dir = {}) {
    static json keep;
    keep = json::parse(jsonText);
    auto src = testSource(jsonText);
    if (!dir.empty()) src->dir = dir;
    SceneBuilder ctx(src);
    Props p(keep, src, {});
    return textureRegistry().create(p, ctx);
}

/// A fresh empty folder under the temp directory.
/// A file musa renders as a scene: darts JSON, Mitsuba 3 XML or glTF.
/// A scene file among the examples: a darts JSON, Mitsuba XML or glTF file, except the
/// fragments that scenes <include>, which live in folders named `include`.
inline bool isSceneFile(const std::filesystem::path &p) {
    const std::string e = p.extension().string();
    if (p.parent_path().filename() == "include") return false;
    return e == ".json" || e == ".xml" || e == ".gltf" || e == ".glb";
}

inline std::filesystem::path tempDir(const std::string &name) {
    auto d = std::filesystem::temp_directory_path() / ("musa_test_" + name + "_" + std::to_string(::getpid()));
    std::filesystem::remove_all(d);
    std::filesystem::create_directories(d);
    return d;
}

inline void writeFile(const std::filesystem::path &p, const std::string &text) {
    std::ofstream(p) << text;
}

inline std::string readFile(const std::filesystem::path &p) {
    std::ifstream f(p, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
}

/// Loads scene text (as if from `filename`) and renders it quietly with all threads.
inline Image renderScene(const std::string &text, const std::string &filename = "render.json", uint64_t seed = 53) {
    auto scene = loadSceneFromString(text, filename, {false});
    RenderSettings o;
    o.seed = (long long)seed;
    o.quiet = true;
    RenderStats st;
    Image img = render(scene, o, st);
    EXPECT_EQ(st.invalidSamples, 0u);
    return img;
}

inline void expectNear(const Vec3f &a, const Vec3f &b, float eps = 1e-5f) {
    EXPECT_NEAR(a.x, b.x, eps);
    EXPECT_NEAR(a.y, b.y, eps);
    EXPECT_NEAR(a.z, b.z, eps);
}

/// A hit with only a position and UV, for evaluating textures.
inline SurfaceHit hitAt(Vec3f p, Vec2f uv = {}) {
    SurfaceHit h;
    h.p = p;
    h.uv = uv;
    return h;
}

}  // namespace musa::test
