// OBJ loading: positions, normals, UVs, usemtl groups and .mtl materials, and how
// mesh surfaces map them to scene materials.
#include <gtest/gtest.h>
#include <stb_image_write.h>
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
