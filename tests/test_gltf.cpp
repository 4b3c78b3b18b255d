// The glTF 2.0 importer: node transforms, strips and fans, the camera, and the material
// mapping seen in rendered pixels (alpha masks, emission and its strength, texture
// transforms, vertex colours). Its refusals are in the bad-input suite, its images against
// equivalent darts scenes in python/tests/test_gltf.py.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <cstring>
#include <filesystem>
#include <fstream>
#include "cameras/camera.h"
#include "loader/loader.h"
#include "render/renderer.h"
#include "samplers/sampler.h"
#include "tests/helpers.h"

using namespace musa;
using namespace musa::test;
using json = nlohmann::json;

namespace {

std::string base64(const std::string &bytes) {
    static const char *k = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string r;
    size_t i = 0;
    for (; i + 2 < bytes.size(); i += 3) {
        uint32_t v = uint32_t((unsigned char)bytes[i]) << 16 | uint32_t((unsigned char)bytes[i + 1]) << 8 | (unsigned char)bytes[i + 2];
        for (int s = 18; s >= 0; s -= 6) r += k[(v >> s) & 63];
    }
    if (i < bytes.size()) {
        uint32_t v = uint32_t((unsigned char)bytes[i]) << 16 | (i + 1 < bytes.size() ? uint32_t((unsigned char)bytes[i + 1]) << 8 : 0);
        r += k[(v >> 18) & 63];
        r += k[(v >> 12) & 63];
        r += i + 1 < bytes.size() ? k[(v >> 6) & 63] : '=';
        r += '=';
    }
    return r;
}

template <class T>
void append(std::string &blob, std::initializer_list<T> values) {
    for (T v : values) blob.append(reinterpret_cast<const char *>(&v), sizeof v);
}

/// A glTF document with one buffer, to which meshes are added.
struct Gltf {
    json doc = {{"asset", {{"version", "2.0"}}}, {"scene", 0}, {"scenes", {{{"nodes", json::array()}}}},
                {"nodes", json::array()}, {"meshes", json::array()}, {"accessors", json::array()},
                {"bufferViews", json::array()}, {"materials", json::array()}};
    std::string blob;

    int view(const std::string &bytes) {
        while (blob.size() % 4) blob += '\0';
        doc["bufferViews"].push_back({{"buffer", 0}, {"byteOffset", blob.size()}, {"byteLength", bytes.size()}});
        blob += bytes;
        return int(doc["bufferViews"].size()) - 1;
    }
    int accessor(const std::string &bytes, int component, const char *type, size_t count) {
        doc["accessors"].push_back({{"bufferView", view(bytes)}, {"componentType", component}, {"count", count}, {"type", type}});
        return int(doc["accessors"].size()) - 1;
    }
    /// A square of side 2 in z = 0 facing +z, uvs (0,0) at the top left (glTF's), with an
    /// optional colour per vertex; `mode` 4 (triangles), 5 (strip) or 6 (fan).
    int square(int material, bool colors = false, int mode = 4) {
        std::string p, uv, c, idx;
        append<float>(p, {-1, 1, 0, 1, 1, 0, 1, -1, 0, -1, -1, 0});
        append<float>(uv, {0, 0, 1, 0, 1, 1, 0, 1});
        append<float>(c, {1, 0, 0, 1, 0, 0, 1, 0, 0, 1, 0, 0});
        if (mode == 4) append<uint16_t>(idx, {0, 3, 2, 0, 2, 1});
        if (mode == 5) append<uint16_t>(idx, {0, 3, 1, 2});  // 0 3 1, then 3 2 1 (turned)
        if (mode == 6) append<uint16_t>(idx, {0, 3, 2, 1});
        json attrs = {{"POSITION", accessor(p, 5126, "VEC3", 4)}, {"TEXCOORD_0", accessor(uv, 5126, "VEC2", 4)}};
        if (colors) attrs["COLOR_0"] = accessor(c, 5126, "VEC3", 4);
        json prim = {{"attributes", attrs}, {"indices", accessor(idx, 5123, "SCALAR", idx.size() / 2)}, {"mode", mode}};
        if (material >= 0) prim["material"] = material;
        doc["meshes"].push_back({{"primitives", {prim}}});
        return int(doc["meshes"].size()) - 1;
    }
    int node(json n, bool root = true) {
        doc["nodes"].push_back(n);
        int i = int(doc["nodes"].size()) - 1;
        if (root) doc["scenes"][0]["nodes"].push_back(i);
        return i;
    }
    /// An 8-bit RGBA PNG of w x h pixels (stored, not compressed: zlib's "stored" blocks).
    int image(int w, int h, const std::vector<uint8_t> &rgba) {
        auto crc = [](const std::string &s) {
            uint32_t c = 0xFFFFFFFFu;
            for (unsigned char b : s) {
                c ^= b;
                for (int k = 0; k < 8; ++k) c = c & 1 ? 0xEDB88320u ^ (c >> 1) : c >> 1;
            }
            return c ^ 0xFFFFFFFFu;
        };
        auto be = [](uint32_t v) { return std::string{char(v >> 24), char(v >> 16), char(v >> 8), char(v)}; };
        auto chunk = [&](const std::string &tag, const std::string &data) { return be(uint32_t(data.size())) + tag + data + be(crc(tag + data)); };
        std::string raw;
        for (int y = 0; y < h; ++y) {
            raw += '\0';
            raw.append(reinterpret_cast<const char *>(&rgba[size_t(y) * w * 4]), size_t(w) * 4);
        }
        uint32_t a = 1, b = 0;
        for (unsigned char ch : raw) a = (a + ch) % 65521, b = (b + a) % 65521;
        std::string z = "\x78\x01";
        z += '\x01';  // one final stored block
        z += char(raw.size() & 0xFF), z += char(raw.size() >> 8), z += char(~raw.size() & 0xFF), z += char((~raw.size() >> 8) & 0xFF);
        z += raw + be(b << 16 | a);
        std::string ihdr = be(uint32_t(w)) + be(uint32_t(h)) + std::string("\x08\x06\x00\x00\x00", 5);
        std::string png = std::string("\x89PNG\r\n\x1a\n", 8) + chunk("IHDR", ihdr) + chunk("IDAT", z) + chunk("IEND", "");
        doc["images"].push_back({{"bufferView", view(png)}, {"mimeType", "image/png"}});
        doc["textures"].push_back({{"source", int(doc["images"].size()) - 1}});
        return int(doc["textures"].size()) - 1;
    }
    std::string write(const std::string &name) {
        json d = doc;
        d["buffers"] = {{{"byteLength", blob.size()}, {"uri", "data:application/octet-stream;base64," + base64(blob)}}};
        if (d["materials"].empty()) d.erase("materials");
        auto dir = tempDir("gltf");
        std::ofstream(dir / name) << d.dump(1);
        return (dir / name).string();
    }
};

/// A camera 3 units in front of the square (z = 3), looking at it with a 40 degree field.
json frontCamera(Gltf &g) {
    g.doc["cameras"] = {{{"type", "perspective"}, {"perspective", {{"yfov", 40 * kPi / 180}, {"aspectRatio", 1.0}, {"znear", 0.1}}}}};
    return {{"camera", 0}, {"translation", {0, 0, 3}}};
}

Image renderFile(const std::string &path, int spp = 4, int res = 32) {
    auto s = loadScene(path, {false});
    RenderSettings o;
    o.quiet = true;
    o.spp = spp;
    o.width = res, o.height = res;
    RenderStats st;
    return render(s, o, st);
}

}  // namespace

TEST(Gltf, PlacesMeshesByTheirNodesTransforms) {
    Gltf g;
    int m = g.square(-1);
    // A parent moved by (1, 2, 3) and turned a quarter about z; a child scaled by 2 with a
    // matrix (column-major), moved by (0, 0, -1) in the parent's frame.
    int child = g.node({{"mesh", m}, {"matrix", {2, 0, 0, 0, 0, 2, 0, 0, 0, 0, 2, 0, 0, 0, -1, 1}}}, false);
    g.node({{"children", {child}}, {"translation", {1, 2, 3}}, {"rotation", {0, 0, std::sin(kPi / 4), std::cos(kPi / 4)}}});
    auto s = loadScene(g.write("placed.gltf"), {false});
    ASSERT_EQ(s->shapes.size(), 1u);
    Bounds3 b = s->shapes[0]->bounds();
    expectNear(b.lo, Vec3f(-1, 0, 2), 1e-4f);  // the square of side 4, turned (its x along y)
    expectNear(b.hi, Vec3f(3, 4, 2), 1e-4f);
    EXPECT_EQ(s->shapes[0]->primitiveCount(), 2u);
}

TEST(Gltf, ReadsStripsAndFansAsTriangles) {
    for (int mode : {5, 6}) {
        Gltf g;
        g.node({{"mesh", g.square(-1, false, mode)}});
        auto s = loadScene(g.write("strip.gltf"), {false});
        ASSERT_EQ(s->shapes.size(), 1u);
        EXPECT_EQ(s->shapes[0]->primitiveCount(), 2u) << mode;
        EXPECT_NEAR(s->shapes[0]->area(0) + s->shapes[0]->area(1), 4, 1e-4) << mode;  // no overlap, no gap
    }
}

TEST(Gltf, TakesItsCameraOrFramesTheScene) {
    Gltf g;
    g.node({{"mesh", g.square(-1)}});
    g.node(frontCamera(g));
    auto s = loadScene(g.write("camera.gltf"), {false});
    EXPECT_EQ(s->camera.width(), 720);
    EXPECT_EQ(s->camera.height(), 720);
    EXPECT_EQ(s->sampler->samplesPerPixel(), 64);
    Ray r = s->camera.generateRay(Vec2f(360, 360), Vec2f(0.5f, 0.5f));
    expectNear(r.o, Vec3f(0, 0, 3), 1e-4f);
    EXPECT_LT(r.d.z, -0.999);
    // Without one: a camera that sees the whole square, and a white environment.
    Gltf bare;
    bare.node({{"mesh", bare.square(-1)}});
    auto t = loadScene(bare.write("bare.gltf"), {false});
    Ray c = t->camera.generateRay(Vec2f(480, 360), Vec2f(0.5f, 0.5f));
    float along = -dot(c.o, c.d);  // the centre ray passes the origin (the square's centre)
    expectNear(c.o + c.d * along, Vec3f(0), 1e-3f);
    EXPECT_FALSE(t->warnings.empty());
}

TEST(Gltf, EmissionIsItsFactorTimesItsStrength) {
    Gltf g;
    g.doc["materials"].push_back({{"pbrMetallicRoughness", {{"baseColorFactor", {0, 0, 0, 1}}, {"metallicFactor", 0}}},
                                  {"emissiveFactor", {0.2, 0.4, 0.6}},
                                  {"extensions", {{"KHR_materials_emissive_strength", {{"emissiveStrength", 5}}}}}});
    g.doc["extensionsUsed"] = {"KHR_materials_emissive_strength"};
    g.node({{"mesh", g.square(0)}, {"scale", {4, 4, 1}}});  // fills the picture
    g.node(frontCamera(g));
    Image img = renderFile(g.write("emissive.gltf"));
    const Color3 c = img.at(16, 16);
    EXPECT_NEAR(c.r, 1, 1e-3);
    EXPECT_NEAR(c.g, 2, 2e-3);
    EXPECT_NEAR(c.b, 3, 3e-3);
}

TEST(Gltf, AlphaMaskCutsOutWhereAlphaIsBelowTheCutoffAndBlendMixes) {
    for (const char *mode : {"MASK", "BLEND"}) {
        const bool mask = std::strcmp(mode, "MASK") == 0;
        Gltf g;
        // A 2x1 image: alpha 0.3 in its left texel, 0.7 in its right one; nearest filtering.
        int tex = g.image(2, 1, {255, 255, 255, 77, 255, 255, 255, 178});
        g.doc["samplers"] = {{{"magFilter", 9728}, {"minFilter", 9728}}};
        g.doc["textures"][size_t(tex)]["sampler"] = 0;
        g.doc["materials"].push_back({{"pbrMetallicRoughness", {{"baseColorTexture", {{"index", tex}}}, {"baseColorFactor", {0, 0, 0, 1}}, {"metallicFactor", 0}}},
                                      {"emissiveFactor", {0.5, 0.5, 0.5}},
                                      {"alphaMode", mode}});
        g.node({{"mesh", g.square(0)}, {"scale", {4, 4, 1}}});
        g.node(frontCamera(g));
        // No lights in the file but emission: a black background behind what is cut out.
        Image img = renderFile(g.write("alpha.gltf"), mask ? 4 : 256);
        double left = 0, right = 0;
        for (int y = 8; y < 24; ++y)
            for (int x = 4; x < 12; ++x) left += img.at(x, y).r / 128, right += img.at(x + 16, y).r / 128;
        if (mask) {  // cut at alphaCutoff 0.5: gone, and whole
            EXPECT_NEAR(left, 0, 1e-6);
            EXPECT_NEAR(right, 0.5, 1e-3);
        } else {  // the emission times the alpha, on average
            EXPECT_NEAR(left, 0.5 * 77 / 255, 0.01);
            EXPECT_NEAR(right, 0.5 * 178 / 255, 0.01);
        }
    }
}

TEST(Gltf, TextureTransformAndWrapPlaceTheImage) {
    // A 2x2 emissive image (red, green over blue, white), moved by half its width: the
    // left half of the square shows the image's right column.
    Gltf g;
    int tex = g.image(2, 2, {255, 0, 0, 255, 0, 255, 0, 255, 0, 0, 255, 255, 255, 255, 255, 255});
    g.doc["samplers"] = {{{"magFilter", 9728}, {"minFilter", 9728}}};
    g.doc["textures"][size_t(tex)]["sampler"] = 0;
    json info = {{"index", tex}, {"extensions", {{"KHR_texture_transform", {{"offset", {0.5, 0}}}}}}};
    g.doc["materials"].push_back({{"pbrMetallicRoughness", {{"baseColorFactor", {0, 0, 0, 1}}, {"metallicFactor", 0}}},
                                  {"emissiveFactor", {1, 1, 1}}, {"emissiveTexture", info}});
    g.doc["extensionsUsed"] = {"KHR_texture_transform"};
    g.node({{"mesh", g.square(0)}, {"scale", {4, 4, 1}}});
    g.node(frontCamera(g));
    Image img = renderFile(g.write("transform.gltf"));
    auto near = [](Color3 a, Color3 b) { return std::abs(a.r - b.r) + std::abs(a.g - b.g) + std::abs(a.b - b.b) < 1e-3f; };
    // Top left of the picture: uv (0.25, 0.25) in glTF's space, + 0.5: the top right texel.
    EXPECT_TRUE(near(img.at(8, 8), Color3(0, 1, 0))) << img.at(8, 8).r << " " << img.at(8, 8).g << " " << img.at(8, 8).b;
    EXPECT_TRUE(near(img.at(24, 8), Color3(1, 0, 0)));   // wrapped around: the top left texel
    EXPECT_TRUE(near(img.at(8, 24), Color3(1, 1, 1)));   // bottom right (white, sRGB 255 is 1)
    EXPECT_TRUE(near(img.at(24, 24), Color3(0, 0, 1)));  // bottom left
}

TEST(Gltf, VertexColoursMultiplyTheBaseColour) {
    Gltf g;
    g.doc["materials"].push_back({{"pbrMetallicRoughness", {{"baseColorFactor", {0.5, 0.5, 0.5, 1}}, {"metallicFactor", 0}, {"roughnessFactor", 1}}}});
    g.node({{"mesh", g.square(0, true)}, {"scale", {4, 4, 1}}});
    g.node(frontCamera(g));
    Image img = renderFile(g.write("colours.gltf"), 16);  // lit by the white environment
    const Color3 c = img.at(16, 16);
    EXPECT_GT(c.r, 0.2);
    EXPECT_LT(c.g, 0.05 * c.r);  // the vertex colours are red: only the specular is grey
    EXPECT_LT(c.b, 0.05 * c.r);
}

TEST(Gltf, KhrLightsAreLights) {
    Gltf g;
    g.node({{"mesh", g.square(-1)}});
    g.doc["extensionsUsed"] = {"KHR_lights_punctual"};
    g.doc["extensions"] = {{"KHR_lights_punctual", {{"lights", {{{"type", "point"}, {"intensity", 3}},
                                                                {{"type", "spot"}, {"spot", {{"outerConeAngle", 0.5}}}},
                                                                {{"type", "directional"}, {"color", {1, 0.5, 0.25}}}}}}}};
    for (int i = 0; i < 3; ++i) g.node({{"translation", {0, 0, 2}}, {"extensions", {{"KHR_lights_punctual", {{"light", i}}}}}});
    auto s = loadScene(g.write("lights.gltf"), {false});
    EXPECT_EQ(s->lights.size(), 3u);
    for (const std::string &w : s->warnings) EXPECT_EQ(w.find("uniform white environment"), std::string::npos) << w;
}
