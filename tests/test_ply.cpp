// The PLY reader: the three formats give the same mesh, polygons are fanned, what musa does
// not use is read past, and every malformed file is refused with a message that says where.
#include <gtest/gtest.h>
#include <algorithm>
#include <cstring>
#include "shapes/ply_loader.h"
#include "tests/helpers.h"

using namespace musa;

namespace {

// A quad and a triangle with normals, uvs and 8-bit colours, and properties and an element
// that musa does not read (a per-vertex confidence, a per-face list, an edge element).
const char *kHeader =
    "ply\n"
    "format %s 1.0\n"
    "comment written by the test\n"
    "element vertex 5\n"
    "property float x\nproperty float y\nproperty float z\n"
    "property float confidence\n"
    "property float nx\nproperty float ny\nproperty float nz\n"
    "property float u\nproperty float v\n"
    "property uchar red\nproperty uchar green\nproperty uchar blue\n"
    "element face 2\n"
    "property list uchar int vertex_indices\n"
    "property list uchar float texcoord\n"
    "element edge 1\n"
    "property int vertex1\nproperty int vertex2\n"
    "end_header\n";

struct Vertex {
    float p[3], confidence, n[3], uv[2];
    unsigned char c[3];
};
const Vertex kVertices[5] = {{{0, 0, 0}, 1, {0, 0, 1}, {0, 0}, {255, 0, 0}},
                             {{1, 0, 0}, 1, {0, 0, 1}, {1, 0}, {0, 255, 0}},
                             {{1, 1, 0}, 1, {0, 0, 1}, {1, 1}, {0, 0, 255}},
                             {{0, 1, 0}, 1, {0, 0, 1}, {0, 1}, {51, 102, 153}},
                             {{2, 0, 0.5f}, 1, {0, 1, 0}, {0.5f, 0.5f}, {0, 0, 0}}};
const std::vector<std::vector<int>> kFaces = {{0, 1, 2, 3}, {1, 4, 2}};

std::string header(const char *format) {
    char buf[1024];
    std::snprintf(buf, sizeof buf, kHeader, format);
    return buf;
}

std::string ascii() {
    std::string s = header("ascii");
    char buf[256];
    for (const Vertex &v : kVertices) {
        std::snprintf(buf, sizeof buf, "%g %g %g %g %g %g %g %g %g %d %d %d\n", v.p[0], v.p[1], v.p[2], v.confidence,
                      v.n[0], v.n[1], v.n[2], v.uv[0], v.uv[1], v.c[0], v.c[1], v.c[2]);
        s += buf;
    }
    for (const auto &f : kFaces) {
        s += std::to_string(f.size());
        for (int i : f) s += " " + std::to_string(i);
        s += " 2 0.5 0.25\n";
    }
    return s + "0 2\n";
}

template <class T>
void put(std::string &s, T v, bool big) {
    char b[sizeof(T)];
    std::memcpy(b, &v, sizeof(T));
    if (big) std::reverse(b, b + sizeof(T));
    s.append(b, sizeof(T));
}

std::string binary(bool big) {
    std::string s = header(big ? "binary_big_endian" : "binary_little_endian");
    for (const Vertex &v : kVertices) {
        for (float x : v.p) put(s, x, big);
        put(s, v.confidence, big);
        for (float x : v.n) put(s, x, big);
        for (float x : v.uv) put(s, x, big);
        for (unsigned char c : v.c) put(s, c, big);
    }
    for (const auto &f : kFaces) {
        put(s, (unsigned char)f.size(), big);
        for (int i : f) put(s, int32_t(i), big);
        put(s, (unsigned char)2, big);
        put(s, 0.5f, big);
        put(s, 0.25f, big);
    }
    put(s, int32_t(0), big);
    put(s, int32_t(2), big);
    return s;
}

std::string error(const std::string &bytes) {
    try {
        parsePly(bytes);
    } catch (const std::runtime_error &e) {
        return e.what();
    }
    return "(no error)";
}

}  // namespace

TEST(Ply, TheThreeFormatsGiveTheSameMesh) {
    for (const std::string &bytes : {ascii(), binary(false), binary(true)}) {
        PlyData d = parsePly(bytes);
        EXPECT_TRUE(d.warnings.empty()) << d.warnings.size();
        ASSERT_EQ(d.mesh.positions.size(), 5u);
        ASSERT_EQ(d.mesh.normals.size(), 5u);
        ASSERT_EQ(d.mesh.uvs.size(), 5u);
        ASSERT_EQ(d.mesh.colors.size(), 5u);
        EXPECT_EQ(d.polygons, 2u);
        for (int i = 0; i < 5; ++i) {
            const Vertex &v = kVertices[i];
            EXPECT_EQ(d.mesh.positions[size_t(i)], Vec3f(v.p[0], v.p[1], v.p[2]));
            EXPECT_EQ(d.mesh.normals[size_t(i)], Vec3f(v.n[0], v.n[1], v.n[2]));
            EXPECT_EQ(d.mesh.uvs[size_t(i)].x, v.uv[0]);
            EXPECT_EQ(d.mesh.uvs[size_t(i)].y, v.uv[1]);
            for (int c = 0; c < 3; ++c) EXPECT_FLOAT_EQ(d.mesh.colors[size_t(i)][c], v.c[c] / 255.0f);
        }
        // The quad fans into 0 1 2 and 0 2 3, as Mitsuba 3 splits it; then the triangle.
        EXPECT_EQ(d.mesh.indices, (std::vector<uint32_t>{0, 1, 2, 0, 2, 3, 1, 4, 2}));
    }
}

TEST(Ply, PolygonsAreFannedAndShortFacesSkipped) {
    std::string s = "ply\nformat ascii 1.0\nelement vertex 5\nproperty double x\nproperty double y\nproperty double z\n"
                    "element face 3\nproperty list ushort uint vertex_index\nend_header\n"
                    "0 0 0\n1 0 0\n1.5 1 0\n0.5 1.5 0\n-0.5 1 0\n5 0 1 2 3 4\n2 0 1\n3 0 0 1\n";
    PlyData d = parsePly(s);
    EXPECT_EQ(d.mesh.indices, (std::vector<uint32_t>{0, 1, 2, 0, 2, 3, 0, 3, 4}));
    EXPECT_TRUE(d.mesh.normals.empty());
    EXPECT_TRUE(d.mesh.uvs.empty());
    ASSERT_EQ(d.warnings.size(), 2u);
    EXPECT_NE(d.warnings[0].find("1 faces with fewer than 3 vertices"), std::string::npos) << d.warnings[0];
    EXPECT_NE(d.warnings[1].find("1 triangles that repeat a vertex"), std::string::npos) << d.warnings[1];
    // Windows line ends, s/t texture coordinates, faces before vertices.
    std::string t = "ply\r\nformat ascii 1.0\r\nelement face 1\r\nproperty list uchar int vertex_indices\r\n"
                    "element vertex 3\r\nproperty float x\r\nproperty float y\r\nproperty float z\r\n"
                    "property float s\r\nproperty float t\r\nend_header\r\n3 2 1 0\r\n0 0 0 0 0\r\n1 0 0 1 0\r\n0 1 0 0 1\r\n";
    PlyData e = parsePly(t);
    EXPECT_EQ(e.mesh.indices, (std::vector<uint32_t>{2, 1, 0}));
    ASSERT_EQ(e.mesh.uvs.size(), 3u);
    EXPECT_EQ(e.mesh.uvs[2].x, 0);
    EXPECT_EQ(e.mesh.uvs[2].y, 1);
    EXPECT_NE(error("ply\nformat ascii 1.0\nelement face 1\nproperty list uchar int vertex_indices\nelement vertex 3\n"
                    "property float x\nproperty float y\nproperty float z\nend_header\n3 0 1 3\n0 0 0\n1 0 0\n0 1 0\n")
                  .find("element face, item 0: vertex index 3 is out of range (the file has 3 vertices)"),
              std::string::npos);
}

TEST(Ply, MalformedFilesSayWhere) {
    const std::string a = ascii();
    // A binary triangle's header and vertices; the same with a float after each face's list.
    std::string head = "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                       "property float z\nelement face 1\nproperty list uchar int vertex_indices\n";
    std::string triangle = head + "end_header\n", withQuality = head + "property float quality\nend_header\n";
    for (std::string *s : {&triangle, &withQuality})
        for (float x : {0.f, 0.f, 0.f, 1.f, 0.f, 0.f, 0.f, 1.f, 0.f}) put(*s, x, false);
    struct Case {
        std::string bytes, expect;
    };
    const std::vector<Case> cases = {
        {"", "not a PLY file"},
        {"plyx\n", "not a PLY file"},
        {"ply\nformat ascii 1.0\n", "no end_header"},
        {"ply\nelement vertex 3\nproperty float x\nend_header\n", "no format line"},
        {"ply\nformat ascii 2.0\nend_header\n", "header line 2: format version \"2.0\" (expected 1.0)"},
        {"ply\nformat ascii 1.0\nproperty float x\nend_header\n", "header line 3: a property before any element"},
        {"ply\nformat ascii 1.0\nelement vertex 1\nproperty half x\nend_header\n", "header line 4: unknown property type \"half\""},
        {"ply\nformat ascii 1.0\nelement vertex 18446744073709551616\nend_header\n", "header line 3: expected \"element NAME COUNT\""},
        {"ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nbogus\nend_header\n", "header line 5: unknown keyword \"bogus\""},
        {"ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nelement face 0\n"
         "property list uchar int vertex_indices\nend_header\n0 0\n0 0\n0 0\n",
         "header line 3: the vertex element has no x, y and z properties"},
        {"ply\nformat ascii 1.0\nelement vertex 0\nproperty float x\nproperty float y\nproperty float z\nelement face 0\n"
         "property list uchar int corners\nend_header\n",
         "header line 7: the face element has no vertex_indices list"},
        {"ply\nformat ascii 1.0\nelement vertex 0\nproperty float x\nproperty float y\nproperty float z\nelement face 0\n"
         "property list uchar float vertex_indices\nend_header\n",
         "header line 7: vertex_indices must be a list of integers"},
        {"ply\nformat ascii 1.0\nelement vertex 0\nproperty float x\nproperty float y\nproperty float z\nelement face 0\n"
         "property list uchar int vertex_indices\nelement nothing 5\nend_header\n",
         "header line 9: element nothing has items but no properties"},
        // Counts beyond what the file holds, in the header and in a list.
        {a.substr(0, a.find("end_header")) + "end_header\n", "header line 4: element vertex has 5 items, more than the file's 0 bytes"},
        {triangle + "\xc8" + std::string(12, '\0'), "element face, item 0 (byte " + std::to_string(triangle.size() + 1) +
                                                         "): the list vertex_indices has 200 entries, more than the rest"},
        {withQuality + std::string(1, '\3') + std::string(12, '\0') + std::string(2, '\0'),
         "element face, item 0 (byte " + std::to_string(withQuality.size() + 13) + "): the file ends inside it"},
        // Values.
        {"ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nelement face 1\n"
         "property list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 inf\n3 0 1 2\n",
         "line 12, element vertex, item 2"},
        {"ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nelement face 1\n"
         "property list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2.5\n",
         "line 13, element face, item 0 (byte 178): expected an integer, got \"2.5\""},
        {"ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nelement face 1\n"
         "property list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n-3 0 1 2\n",
         "the list vertex_indices has a length of -3"},
        {"ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nelement face 1\n"
         "property list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 -2\n",
         "vertex index -2 is out of range"},
    };
    for (const Case &c : cases) {
        std::string got = error(c.bytes);
        EXPECT_NE(got.find(c.expect), std::string::npos) << "expected \"" << c.expect << "\", got \"" << got << "\"";
        EXPECT_EQ(got.find('\n'), std::string::npos) << got;
    }
}

TEST(Ply, AMeshSurfaceRendersAsTheSameObj) {
    // The same triangles as OBJ and as binary PLY, with the same normals: the same image.
    auto dir = test::tempDir("ply_render");
    std::string obj, plyBody;
    const Vec3f p[4] = {{-1, -1, 0}, {1, -1, 0}, {1, 1, 0.3f}, {-1, 1, 0.3f}};
    const Vec3f n[4] = {{0, 0, 1}, {0.2f, 0, 1}, {0.2f, 0.2f, 1}, {0, 0.2f, 1}};
    std::string ply = "ply\nformat binary_big_endian 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
                      "property float z\nproperty float nx\nproperty float ny\nproperty float nz\nelement face 1\n"
                      "property list uchar uint vertex_indices\nend_header\n";
    char buf[128];
    for (int i = 0; i < 4; ++i) {
        std::snprintf(buf, sizeof buf, "v %.9g %.9g %.9g\nvn %.9g %.9g %.9g\n", p[i].x, p[i].y, p[i].z, n[i].x, n[i].y, n[i].z);
        obj += buf;
        for (int k = 0; k < 3; ++k) put(ply, p[i][k], true);
        for (int k = 0; k < 3; ++k) put(ply, n[i][k], true);
    }
    obj += "f 1//1 2//2 3//3 4//4\n";
    put(ply, (unsigned char)4, true);
    for (uint32_t i = 0; i < 4; ++i) put(ply, i, true);
    test::writeFile(dir / "quad.obj", obj);
    test::writeFile(dir / "quad.ply", ply);
    auto scene = [&](const char *file) {
        return std::string(R"({"camera": {"resolution": [24, 16], "transform": {"from": [0.3, -0.5, 3], "at": [0, 0, 0]}},
            "sampler": {"type": "independent", "samples": 4}, "background": 1,
            "surfaces": [{"type": "mesh", "filename": ")") + file + R"(", "material": {"type": "metal", "albedo": 0.8, "roughness": 0.2}}]})";
    };
    Image fromObj = test::renderScene(scene("quad.obj"), (dir / "a.json").string());
    Image fromPly = test::renderScene(scene("quad.ply"), (dir / "b.json").string());
    EXPECT_TRUE(test::sameBits(fromObj, fromPly));
    double mean = 0;
    for (int y = 0; y < fromPly.height(); ++y)
        for (int x = 0; x < fromPly.width(); ++x) mean += fromPly.at(x, y).average();
    EXPECT_GT(mean / (24 * 16), 0.05);  // the quad is seen, not only the background
}

TEST(Ply, VertexColoursReachTheVertexColorTexture) {
    // A quad with a colour at each corner, placed twice (the second an instance of the
    // first, moved and scaled), and a sphere without colours.
    auto dir = test::tempDir("ply_colours");
    test::writeFile(dir / "quad.ply", "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
                                      "property float z\nproperty uchar red\nproperty uchar green\nproperty uchar blue\n"
                                      "element face 1\nproperty list uchar int vertex_indices\nend_header\n"
                                      "0 0 0 255 0 0\n1 0 0 0 255 0\n1 1 0 0 0 255\n0 1 0 255 255 255\n4 0 1 2 3\n");
    auto scene = loadSceneFromString(R"({"camera": {"resolution": [4, 4]}, "surfaces": [
        {"type": "mesh", "filename": "quad.ply", "material": {"type": "lambertian", "albedo": {"type": "vertex_color"}}},
        {"type": "mesh", "filename": "quad.ply", "transform": [{"scale": 2}, {"translate": [5, 0, 0]}],
         "material": {"type": "lambertian", "albedo": {"type": "vertex_color"}}},
        {"type": "sphere", "radius": 0.5, "transform": {"translate": [10, 0, 0]}}]})",
                                     (dir / "scene.json").string(), {false});
    TexturePtr tex = test::makeTexture(R"({"type": "vertex_color", "default": [0.1, 0.2, 0.3]})");
    auto colourAt = [&](Vec3f p) {
        SurfaceHit h;
        EXPECT_TRUE(scene->intersect(Ray(p + Vec3f(0, 0, 3), Vec3f(0, 0, -1)), h)) << p.x << " " << p.y;
        return tex->eval(h);
    };
    // (0.75, 0.25) is in the triangle 0 1 2 at barycentrics 0.25, 0.5, 0.25.
    for (Vec3f p : {Vec3f(0.75f, 0.25f, 0), Vec3f(6.5f, 0.5f, 0)}) {
        Color3 c = colourAt(p);
        EXPECT_NEAR(c.r, 0.25f, 1e-5f);
        EXPECT_NEAR(c.g, 0.5f, 1e-5f);
        EXPECT_NEAR(c.b, 0.25f, 1e-5f);
    }
    // (0.25, 0.75) is in the triangle 0 2 3 at 0.25, 0.25, 0.5: white's half and red's quarter.
    Color3 c = colourAt({0.25f, 0.75f, 0});
    EXPECT_NEAR(c.r, 0.75f, 1e-5f);
    EXPECT_NEAR(c.g, 0.5f, 1e-5f);
    EXPECT_NEAR(c.b, 0.75f, 1e-5f);
    Color3 none = colourAt({10, 0, 0});
    EXPECT_FLOAT_EQ(none.r, 0.1f);
    EXPECT_FLOAT_EQ(none.b, 0.3f);
}
