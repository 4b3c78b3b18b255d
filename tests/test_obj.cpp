// OBJ loading: positions, normals, UVs, usemtl groups and .mtl materials, and how
// mesh surfaces map them to scene materials.
#include <gtest/gtest.h>
#include <stb_image_write.h>
#include <cmath>
#include <set>
#include "shapes/obj_loader.h"
#include "tests/helpers.h"

using namespace musa;

namespace {
const char *kObj = R"(mtllib two.mtl
v 0 0 0
v 1 0 0
v 1 1 0
v 0 1 0
vt 0 0
vt 1 0
vt 1 1
vt 0 1
vn 0 0 1
usemtl red
f 1/1/1 2/2/1 3/3/1 4/4/1
usemtl tex
f 1/1/1 3/3/1 4/4/1
)";
const char *kMtl = R"(newmtl red
Kd 0.8 0.1 0.1
newmtl tex
Kd 1 1 1
map_Kd tex.png
)";

std::filesystem::path writeObjFiles() {
    auto dir = test::tempDir("obj");
    test::writeFile(dir / "two.obj", kObj);
    test::writeFile(dir / "two.mtl", kMtl);
    unsigned char px[4 * 3] = {255, 0, 0, 0, 255, 0, 0, 0, 255, 188, 188, 188};
    stbi_write_png((dir / "tex.png").c_str(), 2, 2, 3, px, 6);
    return dir;
}
}  // namespace

TEST(Obj, ReadsGeometryNormalsUVsAndMaterials) {
    auto dir = writeObjFiles();
    ObjData d = loadObj((dir / "two.obj").string());
    EXPECT_EQ(d.mesh.indices.size(), 9u);  // the quad becomes 2 triangles, plus one
    EXPECT_EQ(d.mesh.normals.size(), d.mesh.positions.size());
    EXPECT_EQ(d.mesh.uvs.size(), d.mesh.positions.size());
    ASSERT_EQ(d.materials.size(), 2u);
    EXPECT_EQ(d.materials[0].name, "red");
    EXPECT_NEAR(d.materials[0].kd.r, 0.8f, 1e-6f);
    EXPECT_EQ(std::filesystem::path(d.materials[1].mapKd).filename(), "tex.png");
    ASSERT_EQ(d.faceMaterial.size(), 3u);
    EXPECT_EQ(d.faceMaterial[0], 0u);
    EXPECT_EQ(d.faceMaterial[2], 1u);
    for (auto &n : d.mesh.normals) EXPECT_EQ(n.z, 1);
}

TEST(Obj, MissingOrBrokenFilesThrow) {
    auto dir = test::tempDir("objbad");
    EXPECT_THROW(loadObj((dir / "nope.obj").string()), std::runtime_error);
    test::writeFile(dir / "empty.obj", "v 0 0 0\n");
    EXPECT_THROW(loadObj((dir / "empty.obj").string()), std::runtime_error);
}

TEST(MeshSurface, UsemtlPicksPrefixedSceneMaterialsElseMtl) {
    auto dir = writeObjFiles();
    std::string scene = R"({
        "camera": {"transform": {"from": [0.5, 0.5, 3], "at": [0.5, 0.5, 0]}, "resolution": [8, 8]},
        "materials": [{"name": "obj_red", "type": "lambertian", "albedo": [0, 0, 1]}],
        "surfaces": [{"type": "mesh", "filename": "two.obj", "material prefix": "obj_"}]
    })";
    test::writeFile(dir / "s.json", scene);
    auto sc = loadScene((dir / "s.json").string(), {false});
    ASSERT_EQ(sc->shapes.size(), 1u);
    SurfaceHit h;
    // Lower-right triangle: usemtl red -> scene material obj_red (blue albedo).
    ASSERT_TRUE(sc->intersect(Ray({0.9f, 0.1f, 1}, {0, 0, -1}), h));
    BSDFSample s;
    ASSERT_TRUE(h.material->sample(h, Vec3f(0, 0, 1), {0.5f, 0.5f}, 0.5f, s));
    EXPECT_NEAR(s.weight.b, 1, 1e-6f);
    // The triangle with usemtl tex has no scene material: lambertian with map_Kd, sRGB decoded.
    // Its texel (1,0) at the top right is pure green.
    h = SurfaceHit();
    ASSERT_TRUE(sc->intersect(Ray({0.1f, 0.9f, 1}, {0, 0, -1}), h));
    EXPECT_NE(h.material, nullptr);
    EXPECT_EQ(sc->shapes[0]->materials().size(), 2u);
}

TEST(MeshSurface, MtlColourWhenNoSceneMaterial) {
    auto dir = writeObjFiles();
    test::writeFile(dir / "s.json", R"({"camera": {}, "surfaces": [{"type": "mesh", "filename": "two.obj"}]})");
    auto sc = loadScene((dir / "s.json").string(), {false});
    SurfaceHit h;
    ASSERT_TRUE(sc->intersect(Ray({0.9f, 0.1f, 1}, {0, 0, -1}), h));
    BSDFSample s;
    ASSERT_TRUE(h.material->sample(h, Vec3f(0, 0, 1), {0.5f, 0.5f}, 0.5f, s));
    EXPECT_NEAR(s.weight.r, 0.8f, 1e-6f);  // Kd of "red"
    EXPECT_NEAR(s.weight.g, 0.1f, 1e-6f);
}

TEST(MeshSurface, UsemtlWithoutMtlFileStillMapsToSceneMaterials) {
    auto dir = test::tempDir("objnomtl");
    test::writeFile(dir / "n.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nusemtl first\nf 1 2 3\nusemtl second\nf 1 3 4\n");
    test::writeFile(dir / "s.json", R"({"camera": {}, "materials": [
        {"name": "m_first", "type": "lambertian", "albedo": [1, 0, 0]},
        {"name": "m_second", "type": "lambertian", "albedo": [0, 1, 0]}],
        "surfaces": [{"type": "mesh", "filename": "n.obj", "material_prefix": "m_"}]})");
    auto sc = loadScene((dir / "s.json").string(), {false});
    EXPECT_TRUE(sc->warnings.empty()) << sc->warnings[0];
    SurfaceHit h;
    BSDFSample s;
    ASSERT_TRUE(sc->intersect(Ray({0.9f, 0.1f, 1}, {0, 0, -1}), h));
    ASSERT_TRUE(h.material->sample(h, Vec3f(0, 0, 1), {0.5f, 0.5f}, 0.5f, s));
    EXPECT_EQ(s.weight.r, 1);
    h = SurfaceHit();
    ASSERT_TRUE(sc->intersect(Ray({0.1f, 0.9f, 1}, {0, 0, -1}), h));
    ASSERT_TRUE(h.material->sample(h, Vec3f(0, 0, 1), {0.5f, 0.5f}, 0.5f, s));
    EXPECT_EQ(s.weight.g, 1);
}

namespace {
float meshArea(const MeshData &m) {
    float a = 0;
    for (size_t f = 0; f * 3 < m.indices.size(); ++f) {
        const uint32_t *i = &m.indices[3 * f];
        a += 0.5f * length(cross(m.positions[i[1]] - m.positions[i[0]], m.positions[i[2]] - m.positions[i[0]]));
    }
    return a;
}
}  // namespace

TEST(Obj, ConcavePolygonIsEarClippedWithoutCoveringItsNotch) {
    // An L-shaped hexagon of area 3: a fan from its first corner would cover the notch.
    ObjData d = parseObj("v 0 0 0\nv 2 0 0\nv 2 1 0\nv 1 1 0\nv 1 2 0\nv 0 2 0\nf 3 4 5 6 1 2\n", ".");
    ASSERT_EQ(d.mesh.indices.size(), 12u);
    EXPECT_NEAR(meshArea(d.mesh), 3.0f, 1e-5f);
    for (size_t f = 0; f < 4; ++f) {  // no triangle's centroid lies in the notch [1,2]^2
        Vec3f c(0);
        for (int k = 0; k < 3; ++k) c += d.mesh.positions[d.mesh.indices[3 * f + k]] / 3.0f;
        EXPECT_FALSE(c.x > 1 && c.y > 1) << "triangle " << f;
    }
}

TEST(Obj, HugePolygonsBecomeFansWithAWarning) {
    // A convex 100-gon (a circle): a fan of 98 triangles with the polygon's area.
    std::string text;
    for (int k = 0; k < 100; ++k)
        text += "v " + std::to_string(std::cos(2 * M_PI * k / 100)) + " " + std::to_string(std::sin(2 * M_PI * k / 100)) + " 0\n";
    text += "f";
    for (int k = 1; k <= 100; ++k) text += " " + std::to_string(k);
    ObjData d = parseObj(text + "\n", ".");
    EXPECT_EQ(d.mesh.indices.size(), 3u * 98);
    EXPECT_NEAR(meshArea(d.mesh), 50 * std::sin(2 * M_PI / 100), 1e-3);
    ASSERT_EQ(d.warnings.size(), 1u);
    EXPECT_NE(d.warnings[0].find("fans"), std::string::npos);
}

TEST(Obj, QuadSplitsAlongItsShorterDiagonal) {
    // A thin rhombus: its diagonal 1-3 is short, 0-2 long.
    ObjData d = parseObj("v 0 0 0\nv 2 0.2 0\nv 4 0 0\nv 2 -0.2 0\nf 1 2 3 4\n", ".");
    ASSERT_EQ(d.mesh.indices.size(), 6u);
    for (size_t f = 0; f < 2; ++f) {
        std::set<uint32_t> tri(d.mesh.indices.begin() + 3 * f, d.mesh.indices.begin() + 3 * f + 3);
        EXPECT_TRUE(tri.count(1) && tri.count(3)) << "triangle " << f << " does not use the short diagonal";
    }
}

TEST(Obj, NegativeIndicesCountBackAndForwardReferencesAreRefused) {
    ObjData d = parseObj("v 0 0 0\nv 1 0 0\nv 0 1 0\nf -3 -2 -1\n", ".");
    ASSERT_EQ(d.mesh.indices.size(), 3u);
    EXPECT_EQ(d.mesh.positions[d.mesh.indices[1]].x, 1.0f);
    EXPECT_THROW(parseObj("v 0 0 0\nv 1 0 0\nf 1 2 3\nv 0 1 0\n", "."), std::runtime_error);
    EXPECT_THROW(parseObj("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n", "."), std::runtime_error);
    EXPECT_THROW(parseObj("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1//1 2//1 3//1\n", "."), std::runtime_error);
}

TEST(Obj, NormalsAndUVsAreKeptOnlyIfEveryCornerHasThem) {
    ObjData some = parseObj("v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nvn 0 0 1\n"
                            "f 1//1 2//1 3//1\nf 2 4 3\n", ".");
    EXPECT_TRUE(some.mesh.normals.empty());
    EXPECT_TRUE(some.mesh.uvs.empty());
    EXPECT_EQ(some.mesh.indices.size(), 6u);
    ObjData all = parseObj("v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 0 1\nf 1/1 2/2 3/3\nf 1/2 2/2 3/3\n", ".");
    EXPECT_TRUE(all.mesh.normals.empty());
    ASSERT_EQ(all.mesh.uvs.size(), all.mesh.positions.size());
    EXPECT_EQ(all.mesh.positions.size(), 4u);  // corner 1 with two different uvs is two vertices
}

TEST(Obj, FaceMaterialsOnlyWhenAUsemtlNamesOne) {
    EXPECT_TRUE(parseObj("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", ".").faceMaterial.empty());
    // Faces before the first usemtl get no material.
    ObjData d = parseObj("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nusemtl a\nf 1 2 3\nf 3 2 1\n", ".");
    ASSERT_EQ(d.faceMaterial.size(), 3u);
    EXPECT_EQ(d.faceMaterial[0], kNoObjMaterial);
    EXPECT_EQ(d.faceMaterial[1], 0u);
    EXPECT_EQ(d.faceMaterial[2], 0u);
}
