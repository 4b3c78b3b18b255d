// Scene loading: both darts spellings, and one clear located message per class of bad input.
#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>
#include <gtest/gtest.h>
#include "core/rng.h"
#include "core/warp.h"
#include "integrators/integrator.h"
#include "render/ray_probe.h"
#include "params/json_locate.h"
#include "params/names.h"
#include "integrators/registry.h"
#include "materials/registry.h"
#include "textures/registry.h"
#include "cameras/registry.h"
#include "filters/registry.h"
#include "lights/registry.h"
#include "loader/surfaces.h"
#include "media/registry.h"
#include "samplers/registry.h"
#include "tests/helpers.h"

using namespace musa;

namespace {

std::string loadError(const std::string &text) {
    try {
        loadSceneFromString(text, "bad.json", {false});
    } catch (const SceneError &e) {
        std::string m = e.what();
        EXPECT_EQ(m.find('\n'), std::string::npos) << "message must be one line: " << m;
        return m;
    }
    ADD_FAILURE() << "no error for: " << text;
    return "";
}

std::vector<std::string> loadWarnings(const std::string &text, bool allowUnknownKeys = false) {
    auto s = loadSceneFromString(text, "warn.json", {false, allowUnknownKeys});
    return s->warnings;
}

const char *kCamera = R"("camera": {"resolution": [4, 4]})";

}  // namespace

TEST(SceneErrors, JsonSyntaxNamesLineAndColumn) {
    std::string m = loadError("{\n  \"camera\": {}\n  \"surfaces\": []\n}");
    EXPECT_EQ(m.rfind("bad.json:3:3: ", 0), 0u) << m;  // at the unexpected token
    EXPECT_NE(m.find("expected '}'"), std::string::npos) << m;
}

TEST(SceneErrors, WrongValueNamesJsonPathAndLine) {
    std::string m = loadError(std::string("{") + kCamera + R"(,
        "surfaces": [
            {"type": "sphere"},
            {"type": "sphere", "radius": "big"}
        ]})");
    EXPECT_EQ(m, "bad.json:4:42: surfaces[1].radius: expected a positive number, got \"big\"");
    m = loadError(std::string("{") + kCamera + R"(, "surfaces": [{"type": "sphere", "radius": -1}]})");
    EXPECT_NE(m.find("surfaces[0].radius: expected a positive number, got -1"), std::string::npos) << m;
}

TEST(SceneErrors, UnknownTypeSuggestsNearestName) {
    std::string m = loadError(std::string("{") + kCamera + R"(, "surfaces": [{"type": "quad"}, {"type": "shpere"}]})");
    EXPECT_NE(m.find("surfaces[1].type: unknown surface type \"shpere\" (did you mean \"sphere\"?)"), std::string::npos)
        << m;
    m = loadError(std::string("{") + kCamera + R"(, "materials": [{"name": "a", "type": "lambertain"}]})");
    EXPECT_NE(m.find("materials[0].type: unknown material type \"lambertain\" (did you mean \"lambertian\"?)"),
              std::string::npos)
        << m;
    m = loadError(std::string("{") + kCamera + R"(, "integrator": {"type": "path_tracer_mat"}})");
    EXPECT_NE(m.find("did you mean \"path_tracer_mats\"?"), std::string::npos) << m;
    m = loadError(std::string("{") + kCamera + R"(, "surfaces": [{"type": "sphere", "material": "gold"}],
        "materials": [{"name": "golden", "type": "metal"}]})");
    EXPECT_NE(m.find("no material named \"gold\" in \"materials\" (did you mean \"golden\"?)"), std::string::npos) << m;
}

// An unknown key is an error naming it, with the nearest valid name, as in pbrt-v4 and
// Mitsuba 3; allowed (LoadOptions::allowUnknownKeys, --allow-unknown-keys), each is a
// warning and the scene loads without it.
TEST(SceneErrors, UnknownKeysAreErrorsWithSuggestion) {
    std::string scene = std::string("{") + kCamera + R"(, "surfaces": [{"type": "sphere", "radus": 2,
        "material": {"type": "lambertian"}}], "backgroud": 1})";
    std::string m = loadError(scene);
    EXPECT_EQ(m.rfind("bad.json:1:", 0), 0u) << m;  // at the key
    EXPECT_NE(m.find("surfaces[0].radus: unknown key \"radus\" (did you mean \"radius\"?)"), std::string::npos) << m;
    m = loadError(std::string("{") + kCamera + R"(, "backgroud": 1})");
    EXPECT_NE(m.find("backgroud: unknown key \"backgroud\" (did you mean \"background\"?)"), std::string::npos) << m;
    m = loadError(std::string("{") + kCamera + R"(, "integrator": {"type": "path_tracer_mis", "max_bounce": 3}})");
    EXPECT_NE(m.find("integrator.max_bounce: unknown key \"max_bounce\" (did you mean \"max_bounces\"?)"),
              std::string::npos)
        << m;

    auto w = loadWarnings(scene, true);
    ASSERT_EQ(w.size(), 2u);
    EXPECT_NE(w[0].find("surfaces[0].radus: unknown key \"radus\" ignored (did you mean \"radius\"?)"),
              std::string::npos)
        << w[0];
    EXPECT_NE(w[1].find("backgroud: unknown key \"backgroud\" ignored (did you mean \"background\"?)"),
              std::string::npos)
        << w[1];
}

// A key far from every known one lists the keys the object knows instead (each once, in
// the underscore spelling), so the user need not look them up.
TEST(SceneErrors, UnknownKeysFarFromAnyListTheKnownKeys) {
    std::string m = loadError(std::string("{") + kCamera + R"(, "surfaces": [{"type": "sphere",
        "material": {"type": "lambertian", "albedo": {"type": "wood", "scale": 2}}}]})");
    EXPECT_NE(m.find("surfaces[0].material.albedo.scale: unknown key \"scale\" (known keys here: axis, "), std::string::npos)
        << m;
    EXPECT_NE(m.find(", noise_scale, ring_frequency, "), std::string::npos) << m;
    m = loadError(std::string("{") + kCamera + R"(, "zzzz": 1})");
    EXPECT_NE(m.find("zzzz: unknown key \"zzzz\" (known keys here: accelerator, background, camera, "), std::string::npos)
        << m;
    EXPECT_EQ(didYouMeanOrList("qqqqqq", {"b", "a c", "a_c", "d"}, 2), " (known keys here: a_c, b, ...)");
    EXPECT_EQ(didYouMeanOrList("radus", {"radius", "zzz"}), " (did you mean \"radius\"?)");
}

TEST(SceneErrors, SuggestionsCountSwappedLettersAsOneEdit) {
    EXPECT_EQ(editDistance("fvo", "fov"), 1u);
    EXPECT_EQ(editDistance("ab", "ba"), 1u);
    EXPECT_EQ(editDistance("kitten", "sitting"), 3u);
    EXPECT_EQ(editDistance("", "abc"), 3u);
    EXPECT_EQ(editDistance("ca", "abc"), 3u);  // a swapped pair is not edited again
    EXPECT_EQ(nearestName("fvo", {"vfov", "fov", "resolution"}), "fov");
    EXPECT_EQ(nearestName("lambertain", {"lambertian", "metal"}), "lambertian");
    EXPECT_EQ(nearestName("xyz", {"lambertian", "metal"}), "");
}

// darts' exporter's background object, {"type": "background", "color": <colour or envmap>};
// its homogeneous media's "real fraction" (only 1, all of the density real, is read).
TEST(SceneLoad, ExporterBackgroundAndRealFraction) {
    auto plain = loadSceneFromString(std::string("{") + kCamera + R"(,
        "background": {"type": "background", "color": [0.1, 0.2, 0.3]}})", "bg.json", {false});
    EXPECT_NEAR(plain->background.g, 0.2f, 1e-6f);
    EXPECT_FALSE(plain->environment);
    auto dir = test::tempDir("bgenv");
    Image(4, 2, Color3(0.5f)).write((dir / "sky.exr").string());
    auto env = loadSceneFromString(std::string("{") + kCamera + R"(,
        "background": {"type": "background", "color": {"type": "envmap", "filename": "sky.exr", "output": "color",
                                                         "interpolation": "linear"}}})",
                                   (dir / "bg.json").string(), {false});
    ASSERT_TRUE(env->environment);
    EXPECT_NEAR(env->environment->Le(Vec3f(0, 0, 1)).r, 0.5f, 1e-5f);
    EXPECT_THROW(loadSceneFromString(std::string("{") + kCamera + R"(, "background": {"type": "background"}})", "bg.json",
                                     {false}),
                 SceneError);
    std::string medium = std::string("{") + kCamera + R"(,
        "media": [{"type": "homogeneous", "name": "fog", "total": 1, "real fraction": FRACTION}]})";
    auto with = [&](const char *f) {
        std::string t = medium;
        t.replace(t.find("FRACTION"), 8, f);
        return loadSceneFromString(t, "rf.json", {false});
    };
    EXPECT_NO_THROW(with("1.0"));
    EXPECT_THROW(with("0.5"), SceneError);
}

// A camera looking at a lamp through a tinted `transparent` pane sees the lamp times the
// tint, with every integrator; a shadow ray through the pane carries the tint too.
TEST(SceneLoad, TransparentSurfacesTintWhatCrossesThem) {
    for (const char *integrator : {"path_tracer_mats", "path_tracer_mis"}) {
        Image img = test::renderScene(std::string(R"({"camera": {"resolution": [8, 8], "vfov": 30},
            "sampler": {"samples": 4}, "integrator": {"type": ")") + integrator + R"("},
            "surfaces": [{"type": "quad", "size": 10, "material": {"type": "diffuse_light", "emit": 2},
                          "transform": {"translate": [0, 0, -3]}},
                         {"type": "quad", "size": 10, "material": {"type": "transparent", "color": [0.5, 0.25, 1]},
                          "transform": {"translate": [0, 0, -1]}}]})");
        for (int y = 0; y < 8; ++y)
            for (int x = 0; x < 8; ++x) {
                EXPECT_NEAR(img.at(x, y).r, 1.0f, 1e-5f) << integrator;
                EXPECT_NEAR(img.at(x, y).g, 0.5f, 1e-5f) << integrator;
                EXPECT_NEAR(img.at(x, y).b, 2.0f, 1e-5f) << integrator;
            }
    }
    auto s = loadSceneFromString(std::string("{") + kCamera + R"(,
        "surfaces": [{"type": "quad", "size": 2, "material": {"type": "transparent", "color": [0.5, 0.25, 1]}}]})",
                                 "tr.json", {false});
    EXPECT_TRUE(s->shadowsCrossSurfaces());
    Color3 t = s->transmittance(Ray({0, 0, 1}, {0, 0, -2}, 0, 1), nullptr);
    EXPECT_NEAR(t.r, 0.5f, 1e-6f);
    EXPECT_NEAR(t.g, 0.25f, 1e-6f);
    t = s->transmittance(Ray({3, 0, 1}, {0, 0, -2}, 0, 1), nullptr);  // beside the pane
    EXPECT_EQ(t.g, 1);
}

// Shadow rays ask whether any opaque surface lies on the whole segment, and then walk the
// pass-through surfaces alone. A ray aimed just above the top of an opaque sphere, at a
// grazing slope, after crossing a pane near its start: offsetting the ray past the pane
// (about 1e-4 along the pane's normal) would move its end inside the sphere, and the
// target would be wrongly shadowed.
TEST(SceneLoad, ShadowRaysMeetOpaqueSurfacesOnTheSegmentItself) {
    auto s = loadSceneFromString(std::string("{") + kCamera + R"(,
        "surfaces": [{"type": "quad", "size": 10, "material": {"type": "transparent", "color": [0.5, 1, 1]},
                      "transform": {"translate": [0, 0, -0.01]}},
                     {"type": "sphere", "radius": 1, "transform": {"translate": [2, 0, -1.2]}},
                     {"type": "quad", "size": 1, "transform": {"translate": [-2, 0, -2]}}]})",
                                 "grazing.json", {false});
    // To 2e-5 above the sphere's top (2, 0, -0.2): seen, through the pane.
    Color3 t = s->transmittance(Ray({0, 0, 0}, {2, 0, -0.2f}, 0, 1 - 1e-4f), nullptr);
    EXPECT_NEAR(t.r, 0.5f, 1e-6f);
    EXPECT_NEAR(t.g, 1.0f, 1e-6f);
    // On into the sphere: blocked.
    EXPECT_EQ(s->transmittance(Ray({0, 0, 0}, {2, 0, -0.2f}, 0, 1.5f), nullptr).r, 0);
    // Through the pane onto the small opaque quad behind it: blocked; stopping short: not.
    EXPECT_EQ(s->transmittance(Ray({-2, 0, 1}, {0, 0, -4}, 0, 1), nullptr).r, 0);
    EXPECT_NEAR(s->transmittance(Ray({-2, 0, 1}, {0, 0, -4}, 0, 0.7f), nullptr).r, 0.5f, 1e-6f);
}

// A mesh whose faces are partly pass-through and partly opaque: a shadow ray crosses the
// first kind (tinted) and is stopped by the second.
TEST(SceneLoad, ShadowRaysCrossOnlyThePassThroughFacesOfAMesh) {
    auto dir = test::tempDir("mixedmesh");
    test::writeFile(dir / "two.obj", "v -1 -1 0\nv 1 -1 0\nv 1 1 0\nv -1 1 0\n"
                                     "usemtl pane\nf 1 2 3\nusemtl wall\nf 1 3 4\n");
    auto s = loadSceneFromString(std::string("{") + kCamera + R"(,
        "materials": [{"name": "pane", "type": "transparent", "color": [0.25, 1, 1]},
                      {"name": "wall", "type": "lambertian"}],
        "surfaces": [{"type": "mesh", "filename": ")" + (dir / "two.obj").string() + R"("}]})",
                                 (dir / "s.json").string(), {false});
    EXPECT_TRUE(s->shadowsCrossSurfaces());
    EXPECT_NEAR(s->transmittance(Ray({0.5f, -0.5f, 1}, {0, 0, -2}, 0, 1), nullptr).r, 0.25f, 1e-6f);
    EXPECT_EQ(s->transmittance(Ray({-0.5f, 0.5f, 1}, {0, 0, -2}, 0, 1), nullptr).r, 0);
    EXPECT_EQ(s->transmittance(Ray({3, 0, 1}, {0, 0, -2}, 0, 1), nullptr).r, 1);  // beside it
}

// Blender's cut-outs: a mix of `transparent` and another material lets through the share
// of rays it picks the transparent part for, seen from either side.
TEST(SceneLoad, MixWithTransparentLetsItsShareThrough) {
    for (const char *from : {"[0, 0, 1]", "[0, 0, -5]"}) {
        Image img = test::renderScene(std::string(R"({"camera": {"resolution": [8, 8], "vfov": 20,
            "transform": {"from": )") + from + R"(, "at": [0, 0, -2]}},
            "sampler": {"samples": 256}, "integrator": {"type": "path_tracer_mis"},
            "surfaces": [{"type": "sphere", "radius": 20, "material": {"type": "two sided", "both sides":
                              {"type": "diffuse_light", "emit": 2}}},
                         {"type": "quad", "size": 10, "transform": {"translate": [0, 0, -2]},
                          "material": {"type": "mix", "factor": 0.25, "a": {"type": "transparent", "color": [1, 0.5, 1]},
                                       "b": {"type": "diffuse", "color": 0}}}]})");
        double r = 0, g = 0;
        for (int y = 0; y < 8; ++y)
            for (int x = 0; x < 8; ++x) {
                r += img.at(x, y).r / 64;
                g += img.at(x, y).g / 64;
            }
        // 0.75 of the rays cross (tinted), 0.25 meet black diffuse: a mean of 1.5 (and 0.75
        // in green); per pixel a Bernoulli of 256 draws, so the mean's sigma is 0.0068.
        EXPECT_NEAR(r, 1.5, 0.035) << from;
        EXPECT_NEAR(g, 0.75, 0.02) << from;
    }
}

// darts' exporter names a shape's media in its material ("interior medium"): the shapes
// that use that material, by name or inline, get them; media the surface names win.
TEST(SceneLoad, MaterialsMayNameTheMediaOfTheirShapes) {
    auto scene = loadSceneFromString(std::string("{") + kCamera + R"(,
        "media": [{"type": "homogeneous", "name": "fog", "total": 1},
                  {"type": "homogeneous", "name": "smoke", "total": 2}],
        "materials": [{"name": "glass", "type": "dielectric", "interior medium": "fog"}],
        "surfaces": [{"type": "sphere", "material": "glass"},
                     {"type": "sphere", "material": {"type": "dielectric", "interior_medium": "smoke"}},
                     {"type": "sphere", "material": "glass", "interior": "smoke"},
                     {"type": "sphere", "material": {"type": "dielectric"}}]})",
                                     "media.json", {false});
    ASSERT_EQ(scene->shapes.size(), 4u);
    ASSERT_EQ(scene->media.size(), 2u);
    const Medium *fog = scene->media[0].get(), *smoke = scene->media[1].get();
    EXPECT_EQ(scene->shapes[0]->mediumInterface().inside, fog);
    EXPECT_EQ(scene->shapes[0]->mediumInterface().outside, nullptr);
    EXPECT_TRUE(scene->shapes[0]->mediumInterface().set);
    EXPECT_EQ(scene->shapes[1]->mediumInterface().inside, smoke);
    EXPECT_EQ(scene->shapes[2]->mediumInterface().inside, smoke);
    EXPECT_FALSE(scene->shapes[3]->mediumInterface().set);
}

// A medium whose mean free path is below the spacing of float coordinates where it is
// cannot be walked (a density of 1e30 in a unit sphere, albedo 1, hung the renderer):
// refused at the medium, with the limit for the scene's size. The limit follows the
// coordinates: 2^23 / (largest coordinate) of the shapes it fills, or of the camera for
// the scene-wide medium.
TEST(SceneErrors, MediaDenserThanFloatCoordinatesAreRefused) {
    auto scene = [](const std::string &total, const std::string &translate) {
        return std::string("{") + kCamera + R"(, "media": [{"name": "m", "type": "homogeneous", "total": )" + total +
               R"(}], "surfaces": [{"type": "sphere", "transform": {"translate": )" + translate +
               R"(}, "material": {"type": "transparent", "interior medium": "m"}}]})";
    };
    std::string e = loadError(scene("1e30", "[0, 0, 0]"));
    EXPECT_NE(e.find("bad.json:1:"), std::string::npos) << e;
    EXPECT_NE(e.find("media[0]: a density (sigma_t) of 1e+30 has a mean free path of 1e-30"), std::string::npos) << e;
    EXPECT_NE(e.find("expected a density below 8.39e+06"), std::string::npos) << e;
    EXPECT_NO_THROW(loadSceneFromString(scene("8e6", "[0, 0, 0]"), "ok.json", {false}));  // 1 from the origin
    EXPECT_NO_THROW(loadSceneFromString(scene("[1e6, 1, 1]", "[0, 0, 0]"), "ok.json", {false}));
    // 1001 from the origin, coordinates are 1024 times coarser.
    EXPECT_NO_THROW(loadSceneFromString(scene("8e3", "[1000, 0, 0]"), "ok.json", {false}));
    e = loadError(scene("[1, 1e6, 1]", "[1000, 0, 0]"));
    EXPECT_NE(e.find("expected a density below 8.38e+03"), std::string::npos) << e;
    // The scene-wide medium is where the camera is.
    std::string haze = std::string(R"({"camera": {"resolution": [4, 4], "transform": {"from": [0, 0, 5000]}},
        "medium": {"type": "homogeneous", "total": 1e4}, "surfaces": [{"type": "sphere"}]})");
    e = loadError(haze);
    EXPECT_NE(e.find("medium: a density (sigma_t) of 1e+04"), std::string::npos) << e;
    // A medium nothing uses is never walked.
    EXPECT_NO_THROW(loadSceneFromString(std::string("{") + kCamera +
                                            R"(, "media": [{"name": "m", "type": "homogeneous", "total": 1e30}]})",
                                        "ok.json", {false}));
}

// An OBJ's usemtl materials carry the media they name too; faces that disagree are an error
// (a shape has one inside and one outside medium).
TEST(SceneLoad, ObjMaterialsNameTheMediaOfTheirMesh) {
    auto dir = test::tempDir("objmedia");
    test::writeFile(dir / "two.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\n"
                                     "usemtl glass\nf 1 3 2\nf 1 2 4\nusemtl frosted\nf 1 4 3\nf 2 3 4\n");
    auto load = [&](const std::string &frosted) {
        return loadSceneFromString(std::string("{") + kCamera + R"(,
            "media": [{"type": "homogeneous", "name": "water", "total": 1},
                      {"type": "homogeneous", "name": "ink", "total": 3}],
            "materials": [{"name": "glass", "type": "dielectric", "interior medium": "water"},
                          {"name": "frosted", "type": "rough dielectric", )" + frosted + R"(}],
            "surfaces": [{"type": "mesh", "filename": "two.obj"}]})",
                                   (dir / "m.json").string(), {false});
    };
    auto same = load(R"("interior medium": "water")");
    ASSERT_EQ(same->shapes.size(), 1u);
    EXPECT_TRUE(same->shapes[0]->mediumInterface().set);
    EXPECT_EQ(same->shapes[0]->mediumInterface().inside, same->media[0].get());
    EXPECT_THROW(load(R"("interior medium": "ink")"), SceneError);
    EXPECT_THROW(load(R"("ior": 1.5)"), SceneError);  // only some faces name a medium
}

// Nesting is bounded (the loader recurses through groups, blends and textures): the first
// bracket too deep is found without recursion, past brackets in strings and comments.
TEST(SceneErrors, NestingDeeperThanTheLimitIsAnError) {
    EXPECT_EQ(findNestingDeeperThan("[[[]]]", 3), std::nullopt);
    EXPECT_EQ(findNestingDeeperThan("[[[]]]", 2), std::optional<size_t>(2));
    EXPECT_EQ(findNestingDeeperThan(R"({"a": "[[[[", "b": [1] /* [[[[ */ // [[[[
                                      })", 2), std::nullopt);
    EXPECT_EQ(findNestingDeeperThan(R"({"a\"[": [[0]]})", 2), std::optional<size_t>(10));
    std::string deep = std::string("{") + kCamera + R"(, "surfaces": )";
    for (int i = 0; i < 200; ++i) deep += R"([{"type": "group", "children": )";
    deep += "[]";
    for (int i = 0; i < 200; ++i) deep += "}]";
    deep += "}";
    try {
        loadSceneFromString(deep, "deep.json", {false});
        FAIL() << "no error";
    } catch (const SceneError &e) {
        EXPECT_NE(std::string(e.what()).find("deep.json:1:"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("nested more than 256 levels deep"), std::string::npos) << e.what();
    }
}

TEST(SceneErrors, MissingFileGivesWrittenAndResolvedPath) {
    std::string m = loadError(std::string("{") + kCamera + R"(, "surfaces": [{"type": "mesh", "filename": "nope/x.obj"}]})");
    EXPECT_NE(m.find("surfaces[0].filename: file \"nope/x.obj\" not found (looked for "), std::string::npos) << m;
    EXPECT_NE(m.find("/nope/x.obj)"), std::string::npos) << m;
    m = loadError(std::string("{") + kCamera + R"(, "surfaces": [{"type": "quad", "material":
        {"type": "lambertian", "albedo": {"type": "image", "filename": "missing.png"}}}]})");
    EXPECT_NE(m.find("surfaces[0].material.albedo.filename: file \"missing.png\" not found"), std::string::npos) << m;
    try {
        loadScene("/nonexistent/scene.json");
        ADD_FAILURE();
    } catch (const SceneError &e) {
        EXPECT_EQ(std::string(e.what()), "/nonexistent/scene.json: scene file not found");
    }
}

TEST(SceneErrors, AbsurdValues) {
    EXPECT_NE(loadError(R"({"camera": {"resolution": [0, 10]}})").find("camera.resolution: expected a resolution"),
              std::string::npos);
    EXPECT_NE(loadError(R"({"camera": {"resolution": [20000, 10]}})").find("between 1 and 16384"), std::string::npos);
    EXPECT_NE(loadError(R"({"camera": {"resolution": [10.5, 10]}})").find("whole numbers"), std::string::npos);
    EXPECT_NE(loadError(std::string("{") + kCamera + R"(, "sampler": {"type": "independent", "samples": -4}})")
                  .find("sampler.samples: expected samples between 1"),
              std::string::npos);
    EXPECT_EQ(loadError(R"({"camera": {"vfov": 1e999}})"), "bad.json:1:21: number 1e999 is out of range");
    EXPECT_NE(loadError(R"({"camera": {"vfov": 200}})").find("below 180"), std::string::npos);
    EXPECT_NE(loadError(std::string("{") + kCamera + R"(, "surfaces": [{"type": "sphere", "transform": {"scale": 0}}]})")
                  .find("surfaces[0].transform.scale: scale must not be zero"),
              std::string::npos);
    EXPECT_NE(loadError(std::string("{") + kCamera + R"(, "surfaces": [{"type": "quad", "size": [1, 2, 3]}]})")
                  .find("surfaces[0].size: expected a number or an array of 2 numbers, got [1,2,3]"),
              std::string::npos);
    EXPECT_NE(loadError(R"({"camera": {"resolution": [0, 10]}})").find("per side, got [0,10]"), std::string::npos);
    EXPECT_NE(loadError(std::string("{") + kCamera + R"(, "surfaces": [{"type": "sphere",
                  "transform": {"scale": [10, 11, 12, 13, 14, 15, 16, 17, 18, 19, 20, 21, 22, 23, 24, 25]}}]})")
                  .find("got an array of 16"),
              std::string::npos);
    EXPECT_NE(loadError(R"({"surfaces": []})").find("missing required \"camera\""), std::string::npos);
    EXPECT_NE(loadError(R"([1, 2])").find("expected a JSON object at the top level"), std::string::npos);
    EXPECT_NE(loadError(R"({"type": "tests", "tests": []})").find("darts test file"), std::string::npos);
    EXPECT_NE(loadError(std::string("{") + kCamera + R"(, "integrator": {"type": "path_tracer_mats", "max_bounces": -1}})")
                  .find("integrator.max_bounces"),
              std::string::npos);
}

// The path tracers read the same keys, so a scene switches between them by its integrator's
// type alone; a bad value is an error for each.
TEST(SceneFormat, PathTracersReadTheSameKeys) {
    for (const char *type : {"path_tracer_mats", "path_tracer_nee", "path_tracer_mis", "path_tracer_mixture"}) {
        std::string keys = std::string(R"("type": ")") + type +
                           R"(", "max_bounces": 3, "light_sampler": "uniform", "in_scatter": "forced",
                               "equiangular": false, "regularize": true, "max_medium_bounces": 2, "power": 1)";
        std::string sphere = R"("surfaces": [{"type": "sphere", "material": {"type": "lambertian"}}])";
        EXPECT_TRUE(loadWarnings(std::string("{") + kCamera + ", " + sphere + R"(, "integrator": {)" + keys + "}}").empty())
            << type;
        EXPECT_NE(loadError(std::string("{") + kCamera + R"(, "integrator": {"type": ")" + type +
                            R"(", "light_sampler": "nearest"}})")
                      .find("integrator.light_sampler: expected light_sampler"),
                  std::string::npos)
            << type;
    }
}

TEST(SceneFormat, BothDartsSpellingsAndComments) {
    // 2021: underscores and axis/angle; 2022: spaces and rotate [deg, x, y, z]. Same scene.
    std::string a = R"({ // comment
        "camera": {"transform": {"from": [0, 0, 4], "at": [0, 0, 0]}, "vfov": 30, "fdist": 2, "resolution": [4, 4]},
        "integrator": {"type": "path_tracer_mats", "max_bounces": 3},
        "surfaces": [{"type": "quad", "transform": [{"axis": [0, 1, 0], "angle": 30}, {"translate": [0, 0, -1]}],
                      "material": "m"}],
        /* materials after surfaces are still found */
        "materials": [{"name": "m", "type": "blinn_phong", "exponent": 3}]
    })";
    std::string b = R"({
        "camera": {"transform": {"from": [0, 0, 4], "at": [0, 0, 0]}, "vertical fov": 30, "focus distance": 2,
                   "resolution": [4, 4]},
        "integrator": {"type": "path tracer mats", "max bounces": 3},
        "surfaces": [{"type": "quad", "transform": [{"rotate": [30, 0, 1, 0]}, {"translate": [0, 0, -1]}],
                      "material": "m"}],
        "materials": [{"name": "m", "type": "blinn-phong", "exponent": 3}]
    })";
    auto sa = loadSceneFromString(a, "a.json", {false});
    auto sb = loadSceneFromString(b, "b.json", {false});
    EXPECT_TRUE(sa->warnings.empty());
    EXPECT_TRUE(sb->warnings.empty()) << (sb->warnings.empty() ? "" : sb->warnings[0]);
    SurfaceHit ha, hb;
    Ray r({0.2f, 0.1f, 5}, {0, 0, -1});
    ASSERT_TRUE(sa->intersect(r, ha));
    ASSERT_TRUE(sb->intersect(r, hb));
    EXPECT_NEAR(ha.t, hb.t, 1e-5f);
    EXPECT_NEAR(ha.ng.x, std::sin(radians(30)), 1e-5f);
}

TEST(SceneFormat, TransformArrayAppliesInListedOrder) {
    // scale then translate: the sphere centre is at the translation, radius doubled.
    auto s = loadSceneFromString(std::string("{") + kCamera + R"(, "surfaces": [{"type": "sphere",
        "transform": [{"scale": 2}, {"translate": [0, 0, -10]}]}]})",
                                 "t.json", {false});
    SurfaceHit h;
    ASSERT_TRUE(s->intersect(Ray({0, 0, 0}, {0, 0, -1}), h));
    EXPECT_NEAR(h.t, 8, 1e-4f);
    // matrix (row-major) and frame forms
    auto m = loadSceneFromString(std::string("{") + kCamera + R"(, "surfaces": [
        {"type": "sphere", "transform": {"matrix": [1,0,0,0, 0,1,0,0, 0,0,1,-10, 0,0,0,1]}},
        {"type": "sphere", "transform": {"o": [0, 5, -10], "x": [0.5, 0, 0]}}]})",
                                 "m.json", {false});
    ASSERT_TRUE(m->intersect(Ray({0, 0, 0}, {0, 0, -1}), h));
    EXPECT_NEAR(h.t, 9, 1e-4f);
    ASSERT_TRUE(m->intersect(Ray({-5, 5, -10}, {1, 0, 0}), h));
    EXPECT_NEAR(h.t, 4.5f, 1e-4f);  // x radius 0.5
}

TEST(SceneFormat, DefaultsFollowDarts) {
    auto s = loadSceneFromString(R"({"camera": {}, "surfaces": [{"type": "sphere", "material": {"type": "lambertian"}}]})",
                                 "d.json", {false});
    EXPECT_EQ(s->camera.width(), 512);
    EXPECT_EQ(s->camera.height(), 512);
    EXPECT_FLOAT_EQ(s->camera.vfov(), 90);
    EXPECT_EQ(s->sampler->samplesPerPixel(), 1);
    EXPECT_EQ(s->sampler->seed(), 53u);
    EXPECT_TRUE(s->background.isBlack());
}

TEST(SceneFormat, AcceleratorKeepsDartsKeysAndPicksTheBvhLayout) {
    auto s = loadSceneFromString(R"({"camera": {}, "accelerator": {"type": "bbh", "split_method": "sah", "compact": true},
        "surfaces": [{"type": "sphere", "material": {"type": "lambertian"}}]})", "a.json", {false});
    EXPECT_TRUE(s->warnings.empty());
    EXPECT_TRUE(s->accelerator().compact());
    s = loadSceneFromString(R"({"camera": {}, "accelerator": {"compact": "auto"}, "surfaces": []})", "a.json", {false});
    EXPECT_FALSE(s->accelerator().compact());
    EXPECT_NE(loadError(R"({"camera": {}, "accelerator": {"compact": "yes"}})").find("expected true, false or \"auto\""),
              std::string::npos);
    // The measurement switches: robust traversal off, Embree's own spheres (which find the
    // sphere as the analytic one does: tests/test_shapes.cpp).
    s = loadSceneFromString(R"({"camera": {}, "accelerator": {"robust": false, "spheres": "embree"},
        "surfaces": [{"type": "sphere", "material": {"type": "lambertian"}}]})", "a.json", {false});
    EXPECT_FALSE(s->robustTraversal);
    SurfaceHit h;
    EXPECT_TRUE(s->intersect(Ray(Vec3f(0, 0, 5), Vec3f(0, 0, -1)), h));
    EXPECT_NEAR(h.t, 4, 1e-5f);
    EXPECT_NE(loadError(R"({"camera": {}, "accelerator": {"spheres": "embre"}})").find("did you mean \"embree\""),
              std::string::npos);
}

TEST(RayProbe, TracesRandomRaysThroughTheGeometry) {
    // Inside a closed cube of quads every random ray hits; with the top face gone, some
    // escape.
    auto faces = [](bool top) {
        std::string s;
        const char *xf[] = {R"({"rotate": [90, 1, 0, 0]}, {"translate": [0, -1, 0]})",
                            R"({"rotate": [-90, 1, 0, 0]}, {"translate": [0, 1, 0]})",
                            R"({"translate": [0, 0, -1]})", R"({"rotate": [180, 0, 1, 0]}, {"translate": [0, 0, 1]})",
                            R"({"rotate": [90, 0, 1, 0]}, {"translate": [-1, 0, 0]})",
                            R"({"rotate": [-90, 0, 1, 0]}, {"translate": [1, 0, 0]})"};
        for (int i = 0; i < 6; ++i) {
            if (i == 1 && !top) continue;
            s += std::string(s.empty() ? "" : ",") + R"({"type": "quad", "size": 2, "transform": [)" + xf[i] + "]}";
        }
        return R"({"camera": {}, "surfaces": [)" + s + "]}";
    };
    auto closed = loadSceneFromString(faces(true), "probe.json", {false});
    RayProbeResult r = probeRayThroughput(*closed, 20000, 2);
    EXPECT_GE(r.rays, 20000u);
    EXPECT_GT(r.seconds, 0);
    EXPECT_EQ(r.hitFraction, 1.0);
    auto open = loadSceneFromString(faces(false), "probe.json", {false});
    RayProbeResult o = probeRayThroughput(*open, 20000, 1);
    EXPECT_LT(o.hitFraction, 0.95);
    EXPECT_GT(o.hitFraction, 0.5);
}

// The probe's packets of 8 reach every shape type through Embree's packet traversal,
// including the spheres and quads musa intersects itself (user geometry called with N = 8):
// each ray's hit distance and visibility are the same as traced alone.
TEST(RayProbe, PacketsAgreeWithSingleRays) {
    auto s = loadSceneFromString(R"({"camera": {}, "surfaces": [
        {"type": "sphere", "radius": 0.7, "transform": [{"scale": [1, 2, 1]}, {"translate": [-1, 0, 0]}]},
        {"type": "quad", "size": [1.5, 1], "transform": [{"rotate": [40, 1, 1, 0]}, {"translate": [1, 0.5, 0]}]},
        {"type": "triangle", "positions": [[-2, -1, -1], [2, -1, -1], [0, 2, -1.5]]},
        {"type": "mesh", "filename": ")" + std::string(MUSA_SOURCE_DIR) + R"(/scenes/meshes/cbox/cbox_smallbox.obj",
         "transform": [{"scale": 0.005}, {"translate": [0, -1.2, 0]}]}]})", "packets.json", {false});
    const EmbreeScene &accel = s->accelerator();
    PCG32 rng(5, 7);
    int hits = 0, cutShort = 0, lanes = 0;
    for (int batch = 0; batch < 4000; ++batch) {
        Ray rays[EmbreeScene::kPacket];
        for (Ray &r : rays) {
            Vec3f o(rng.nextFloat() * 4 - 2, rng.nextFloat() * 4 - 2, rng.nextFloat() * 4 - 2);
            float tmax = rng.nextFloat() < 0.3f ? rng.nextFloat() * 4 : INFINITY;  // some shadow rays stop short
            r = Ray(o, warp::squareToUniformSphere(rng.next2D()), 0, tmax);
        }
        float t[EmbreeScene::kPacket];
        bool occ[EmbreeScene::kPacket];
        accel.nearestHitDistances(rays, t);
        accel.occluded(rays, occ);
        for (int k = 0; k < EmbreeScene::kPacket; ++k, ++lanes) {
            float single = accel.nearestHitDistance(rays[k]);
            if (std::isfinite(single)) EXPECT_FLOAT_EQ(t[k], single) << "lane " << k << " of batch " << batch;
            else EXPECT_FALSE(std::isfinite(t[k])) << "lane " << k << " of batch " << batch;
            EXPECT_EQ(occ[k], accel.occluded(rays[k])) << "lane " << k << " of batch " << batch;
            hits += std::isfinite(single);
            cutShort += !occ[k] && std::isfinite(accel.nearestHitDistance(Ray(rays[k].o, rays[k].d)));
        }
    }
    // Hits, misses, and shadow rays that stop short of a surface all occur often.
    EXPECT_GT(hits, lanes / 5);
    EXPECT_LT(hits, lanes * 4 / 5);
    EXPECT_GT(cutShort, lanes / 100);
    for (RayQuery q : {RayQuery::Closest, RayQuery::Any}) {
        RayProbeResult one = probeRayThroughput(*s, 40960, 2, q, false), eight = probeRayThroughput(*s, 40960, 2, q, true);
        EXPECT_EQ(one.hitFraction, eight.hitFraction);
        EXPECT_GT(one.hitFraction, 0.1);
    }
}

namespace {
std::string readFile(const std::filesystem::path &path) {
    std::ifstream f(path);
    return std::string((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
}

/// The names docs/scene-format.md quotes: each `span`, and each "string" (the JSON
/// examples' keys), canonical (separators as underscores).
std::set<std::string> documentedNames(const char *page = "scene-format.md") {
    std::string doc = readFile(std::string(MUSA_SOURCE_DIR) + "/docs/" + page);
    std::set<std::string> quoted;
    for (size_t a = doc.find('`'); a != std::string::npos; a = doc.find('`', a + 1)) {
        size_t b = doc.find('`', a + 1);
        if (b == std::string::npos) break;
        quoted.insert(canonicalName(doc.substr(a + 1, b - a - 1)));
        a = b;
    }
    // (a "string" only of name characters, so that a stray quote in prose costs no pair)
    const char *nameChars = "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789 _-";
    for (size_t a = doc.find('"'); a != std::string::npos; a = doc.find('"', a + 1)) {
        size_t b = doc.find_first_not_of(nameChars, a + 1);
        if (b == std::string::npos || doc[b] != '"' || b == a + 1) continue;
        quoted.insert(canonicalName(doc.substr(a + 1, b - a - 1)));
        a = b;
    }
    return quoted;
}

/// The string literals of each brace list of them passed to a call, {"a", "b"} after a
/// '(' or ',' (how a getter takes a key's spellings), in C++ source text.
std::vector<std::string> braceListStrings(const std::string &src) {
    std::vector<std::string> out;
    for (size_t open = src.find('{'); open != std::string::npos; open = src.find('{', open + 1)) {
        size_t before = src.find_last_not_of(" \t\n", open - 1);
        if (before == std::string::npos || (src[before] != '(' && src[before] != ',')) continue;
        std::vector<std::string> list;
        size_t at = open + 1;
        for (;;) {
            at = src.find_first_not_of(" \t\n", at);
            if (at == std::string::npos || src[at] != '"') break;
            size_t end = src.find('"', at + 1);
            if (end == std::string::npos) break;
            list.push_back(src.substr(at + 1, end - at - 1));
            at = src.find_first_not_of(" \t\n", end + 1);
            if (at != std::string::npos && src[at] == ',') {
                ++at;
                continue;
            }
            if (at != std::string::npos && src[at] == '}') out.insert(out.end(), list.begin(), list.end());
            break;
        }
    }
    return out;
}
}  // namespace

// Every type name a registry accepts, aliases included, is in docs/scene-format.md (as
// `name`, with spaces or underscores), so the reference cannot fall behind the code.
TEST(SceneFormatDocs, EveryRegisteredTypeIsDocumented) {
    std::set<std::string> quoted = documentedNames();
    ASSERT_FALSE(quoted.empty()) << "docs/scene-format.md not found";
    auto check = [&](const char *kind, const std::vector<std::string> &names) {
        EXPECT_FALSE(names.empty()) << kind;
        for (const std::string &n : names) EXPECT_TRUE(quoted.count(n)) << kind << " type \"" << n << "\" is not in docs/scene-format.md";
    };
    check("texture", textureRegistry().allNames());
    check("material", materialRegistry().allNames());
    check("integrator", integratorRegistry().allNames());
    check("medium", mediumRegistry().allNames());
    check("light", lightRegistry().allNames());
    check("background", backgroundRegistry().allNames());
    check("surface", surfaceRegistry().allNames());
    check("camera", cameraRegistry().allNames());
    check("sampler", samplerRegistry().allNames());
    check("pixel filter", filterRegistry().allNames());
}

// Every key the loader reads, in every spelling it accepts, is in docs/scene-format.md too.
// The keys come from the source: a getter takes a key's spellings as a brace list of string
// literals, {"max_bounces", "max_depth"} (the other such lists name types or values, which
// are documented as well). The importers' lists name their formats' elements, types and
// properties and the musa keys they write: each is in the importer's page (Mitsuba XML:
// docs/mitsuba-xml.md, glTF: docs/gltf.md) or in docs/scene-format.md.
TEST(SceneFormatDocs, EveryKeyTheLoaderReadsIsDocumented) {
    std::set<std::string> quoted = documentedNames();
    ASSERT_FALSE(quoted.empty()) << "docs/scene-format.md not found";
    const std::map<std::string, std::string> pages = {{"mitsuba_xml.cpp", "mitsuba-xml.md"}, {"gltf.cpp", "gltf.md"}};
    std::map<std::string, std::set<std::string>> importerNames;
    for (const auto &[file, page] : pages) {
        importerNames[file] = documentedNames(page.c_str());
        ASSERT_FALSE(importerNames[file].empty()) << "docs/" << page << " not found";
    }
    size_t keys = 0;
    for (const auto &e : std::filesystem::recursive_directory_iterator(std::string(MUSA_SOURCE_DIR) + "/src")) {
        std::string ext = e.path().extension().string();
        if (ext != ".cpp" && ext != ".h") continue;
        const std::string file = e.path().filename().string();
        const auto page = pages.find(file);
        for (const std::string &k : braceListStrings(readFile(e.path()))) {
            ++keys;
            const bool inPage = page != pages.end() && importerNames[file].count(canonicalName(k));
            EXPECT_TRUE(quoted.count(canonicalName(k)) || inPage)
                << "\"" << k << "\" (" << file << ") is not in docs/scene-format.md"
                << (page != pages.end() ? " nor docs/" + page->second : "");
        }
    }
    EXPECT_GT(keys, 200u);  // (the scan finds the getters' lists)
}

// Scene::files lists what a render elsewhere needs beside the scene file: the files it
// names (meshes, textures, maps) and those they read (an OBJ's material library and its
// map_Kd), each once.
TEST(SceneLoad, FilesListEverythingTheSceneReads) {
    const std::filesystem::path scenes = std::filesystem::path(MUSA_SOURCE_DIR) / "scenes";
    LoadedScene kitchen = loadScene((scenes / "kitchen" / "kitchen.json").string(), {false});
    const std::vector<std::string> &files = kitchen.scene->files;
    auto has = [&](const std::filesystem::path &p) {
        return std::find(files.begin(), files.end(), p.lexically_normal().string()) != files.end();
    };
    EXPECT_TRUE(has(scenes / "envmaps" / "chinese_garden_1k.hdr"));
    EXPECT_TRUE(has(scenes / "kitchen" / "assets" / "table" / "wooden_table_02.obj"));
    EXPECT_TRUE(has(scenes / "kitchen" / "assets" / "table" / "wooden_table_02.mtl"));
    EXPECT_TRUE(has(scenes / "kitchen" / "assets" / "table" / "textures" / "wooden_table_02_diff_1k.jpg"));
    EXPECT_TRUE(has(scenes / "meshes" / "banana" / "texture_map.png"));
    std::set<std::string> once(files.begin(), files.end());
    EXPECT_EQ(once.size(), files.size());
    for (const auto &f : files) EXPECT_TRUE(std::filesystem::is_regular_file(f)) << f;
}
