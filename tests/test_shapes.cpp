// Every shape's intersection, normals, UVs and tangents, also under transforms.
#include <gtest/gtest.h>
#include <algorithm>
#include <array>
#include <cstring>
#include <map>
#include "core/rng.h"
#include "core/warp.h"
#include "loader/loader.h"
#include "scene/scene.h"
#include "shapes/instanced_mesh.h"
#include "shapes/triangle_mesh.h"
#include "tests/helpers.h"

using namespace musa;

// Intersections are in float: positions agree to 1e-4.
void expectNear(const Vec3f &a, const Vec3f &b, float eps = 1e-4f) { test::expectNear(a, b, eps); }

namespace {

struct OneShape {
    Scene scene;
    explicit OneShape(ShapeBuildPtr s) { scene.build({s}); }
    bool hit(Vec3f o, Vec3f d, SurfaceHit &h) { return scene.intersect(Ray(o, d), h); }
};

// dp/du and dp/dv must be the derivatives of position along UV: check by finite
// differences between two nearby hits.
void checkTangents(OneShape &s, Vec3f o, Vec3f target, Vec3f offset) {
    SurfaceHit a, b;
    ASSERT_TRUE(s.hit(o, target - o, a));
    ASSERT_TRUE(s.hit(o, target + offset - o, b));
    Vec2f duv = b.uv - a.uv;
    Vec3f predicted = a.dpdu * duv.x + a.dpdv * duv.y;
    Vec3f actual = b.p - a.p;
    EXPECT_LT(length(predicted - actual), 0.05f * length(actual) + 1e-5f);
    EXPECT_NEAR(dot(normalize(a.dpdu), a.ng), 0, 1e-3f);
    EXPECT_NEAR(dot(normalize(a.dpdv), a.ng), 0, 1e-3f);
}

}  // namespace

TEST(Sphere, HitPointNormalAndUV) {
    OneShape s(makeSphere(2, Transform::translate({0, 0, -5})));
    SurfaceHit h;
    ASSERT_TRUE(s.hit({0, 0, 0}, {0, 0, -1}, h));
    EXPECT_NEAR(h.t, 3, 1e-5f);
    expectNear(h.p, {0, 0, -3});
    expectNear(h.ng, {0, 0, 1});
    // +z is the seam's opposite: u = (atan2(-1, 0) + pi) / 2pi = 0.25, v = 0.5 at the equator.
    EXPECT_NEAR(h.uv.x, 0.25f, 1e-5f);
    EXPECT_NEAR(h.uv.y, 0.5f, 1e-5f);
    EXPECT_FALSE(s.hit({0, 0, 0}, {0, 1, 0}, h));
    EXPECT_FALSE(s.hit({0, 0, 0}, {0, 0, 1}, h));  // behind the origin
    // From inside, the far side is hit with the normal pointing outward.
    ASSERT_TRUE(s.hit({0, 0, -5}, {1, 0, 0}, h));
    EXPECT_NEAR(h.t, 2, 1e-5f);
    expectNear(h.ng, {1, 0, 0});
    // The poles: v = 0 at the bottom, 1 at the top.
    ASSERT_TRUE(s.hit({0, 10, -5}, {0, -1, 0}, h));
    EXPECT_NEAR(h.uv.y, 1, 1e-4f);
}

TEST(Sphere, TangentsMatchUV) {
    OneShape s(makeSphere(1.5f, Transform::translate({0, 0, -5})));
    checkTangents(s, {0, 0, 0}, {0.3f, 0.2f, -3.6f}, {0.01f, 0.0f, 0});
    checkTangents(s, {0, 0, 0}, {0.3f, 0.2f, -3.6f}, {0.0f, 0.01f, 0});
}

TEST(Sphere, NonUniformScaleGivesEllipsoidNormals) {
    // x radius 2, y radius 1: the normal at (sqrt2, sqrt(1/2), 0) is along (x/4, y/1, 0).
    OneShape s(makeSphere(1, Transform::scale({2, 1, 1})));
    Vec3f p(std::sqrt(2.0f), std::sqrt(0.5f), 0);
    SurfaceHit h;
    Vec3f expectedN = normalize(Vec3f(p.x / 4, p.y, 0));
    ASSERT_TRUE(s.hit(p + expectedN * 3, -expectedN, h));
    expectNear(h.p, p, 1e-4f);
    expectNear(h.ng, expectedN, 1e-4f);
}

TEST(Quad, HitUVAndTangentsUnderRotation) {
    // Quad of size 2x4 rotated to face +x, centred at (3, 0, 0).
    Transform t = Transform::translate({3, 0, 0}) * Transform::rotate(90, {0, 1, 0});
    OneShape s(makeQuad({2, 4}, t));
    SurfaceHit h;
    ASSERT_TRUE(s.hit({10, 0, 0}, {-1, 0, 0}, h));
    EXPECT_NEAR(h.t, 7, 1e-5f);
    expectNear(h.ng, {1, 0, 0});
    EXPECT_NEAR(h.uv.x, 0.5f, 1e-5f);
    EXPECT_NEAR(h.uv.y, 0.5f, 1e-5f);
    // Local +x maps to world -z; the corner at local (-1, -2) has UV (0, 0).
    ASSERT_TRUE(s.hit({10, -1.99f, 0.99f}, {-1, 0, 0}, h));
    EXPECT_NEAR(h.uv.x, 0.005f, 1e-4f);
    EXPECT_NEAR(h.uv.y, 0.0025f, 1e-4f);
    EXPECT_FALSE(s.hit({10, 2.1f, 0}, {-1, 0, 0}, h));
    checkTangents(s, {10, 0, 0}, {3, 0.2f, 0.1f}, {0, 0.05f, 0.03f});
    expectNear(h.dpdu, {0, 0, -2});
    expectNear(h.dpdv, {0, 4, 0});
}

TEST(Quad, RotationAboutAnyAxis) {
    Vec3f axis = normalize(Vec3f(1, 1, 1));
    Transform r = Transform::rotate(120, axis);  // maps x->y, y->z, z->x
    OneShape s(makeQuad({1, 1}, r));
    SurfaceHit h;
    ASSERT_TRUE(s.hit({5, 0.1f, 0.1f}, {-1, 0, 0}, h));  // normal +z became +x
    expectNear(h.ng, {1, 0, 0});
}

TEST(Disk, HitUVAndTangentsUnderRotation) {
    // Radius 2, turned to face +x, centred at (3, 0, 0): local x -> world -z, y -> y.
    Transform t = Transform::translate({3, 0, 0}) * Transform::rotate(90, {0, 1, 0});
    OneShape s(makeDisk(2, t));
    SurfaceHit h;
    ASSERT_TRUE(s.hit({10, 1, 0}, {-1, 0, 0}, h));  // local (0, 1): phi = pi / 2, r = 1
    EXPECT_NEAR(h.t, 7, 1e-5f);
    expectNear(h.ng, {1, 0, 0});
    EXPECT_NEAR(h.uv.x, 0.25f, 1e-5f);
    EXPECT_NEAR(h.uv.y, 0.5f, 1e-5f);
    expectNear(h.dpdu, {0, 0, 2 * kPi});  // 2 pi (-y, x, 0) = (-2 pi, 0, 0) locally
    expectNear(h.dpdv, {0, -2, 0});       // -R (cos phi, sin phi, 0)
    ASSERT_TRUE(s.hit({10, 0, 1.5f}, {-1, 0, 0}, h));  // local (-1.5, 0): phi = pi
    EXPECT_NEAR(h.uv.x, 0.5f, 1e-5f);
    EXPECT_NEAR(h.uv.y, 0.25f, 1e-5f);
    EXPECT_FALSE(s.hit({10, 1.5f, 1.5f}, {-1, 0, 0}, h));  // r = 2.12: past the rim
    EXPECT_TRUE(s.hit({10, 1.4f, 1.4f}, {-1, 0, 0}, h));
    checkTangents(s, {10, 0, 0}, {3, 0.7f, 0.4f}, {0, 0.02f, 0.01f});
    checkTangents(s, {10, 0, 0}, {3, -0.5f, -1.2f}, {0, -0.01f, 0.02f});
    // The centre: a frame all the same.
    ASSERT_TRUE(s.hit({10, 0, 0}, {-1, 0, 0}, h));
    EXPECT_NEAR(h.uv.y, 1, 1e-5f);
    EXPECT_NEAR(length(h.shading.s), 1, 1e-5f);
    EXPECT_NEAR(dot(h.shading.s, h.shading.n), 0, 1e-5f);
}

TEST(Triangle, BarycentricsUVAndInterpolatedNormal) {
    MeshData d;
    d.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
    d.normals = {{0, 0, 1}, {0, 0, 1}, normalize(Vec3f(0, 1, 1))};
    d.uvs = {{0, 0}, {2, 0}, {0, 2}};
    d.indices = {0, 1, 2};
    OneShape s(std::make_shared<TriangleMesh>(d, Transform::translate({0, 0, -1})));
    SurfaceHit h;
    ASSERT_TRUE(s.hit({0.25f, 0.25f, 1}, {0, 0, -1}, h));
    EXPECT_NEAR(h.t, 2, 1e-5f);
    expectNear(h.ng, {0, 0, 1});
    EXPECT_NEAR(h.uv.x, 0.5f, 1e-5f);
    EXPECT_NEAR(h.uv.y, 0.5f, 1e-5f);
    expectNear(h.dpdu, {0.5f, 0, 0});
    expectNear(h.dpdv, {0, 0.5f, 0});
    Vec3f ns = normalize(Vec3f(0, 0, 1) * 0.75f + normalize(Vec3f(0, 1, 1)) * 0.25f);  // b = (.5, .25, .25)
    expectNear(h.ns, ns, 1e-4f);
    EXPECT_FALSE(s.hit({0.6f, 0.6f, 1}, {0, 0, -1}, h));
}

TEST(Triangle, NonUniformScaleKeepsNormalsPerpendicular) {
    MeshData d;
    d.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 1}};
    d.normals = {normalize(Vec3f(0, -1, 1)), normalize(Vec3f(0, -1, 1)), normalize(Vec3f(0, -1, 1))};
    d.indices = {0, 1, 2};
    Transform t = Transform::scale({1, 3, 0.5f});
    TriangleMesh mesh(d, t);
    Vec3f e = mesh.data().positions[2] - mesh.data().positions[0];
    EXPECT_NEAR(dot(mesh.data().normals[0], e), 0, 1e-5f);
}

TEST(Triangle, DegenerateTrianglesAreDropped) {
    MeshData d;
    d.positions = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {0, 1, 0}};
    d.indices = {0, 1, 2, 0, 1, 3};
    TriangleMesh mesh(d, Transform());
    EXPECT_EQ(mesh.primitiveCount(), 1u);
}

TEST(Scene, OccludedAndNearestAmongShapes) {
    Scene scene;
    scene.build({makeSphere(1, Transform::translate({0, 0, -10})), makeSphere(1, Transform::translate({0, 0, -4}))});
    SurfaceHit h;
    ASSERT_TRUE(scene.intersect(Ray({0, 0, 0}, {0, 0, -1}), h));
    EXPECT_NEAR(h.t, 3, 1e-5f);
    EXPECT_TRUE(scene.occluded(Ray({0, 0, 0}, {0, 0, -1}, 0, 100)));
    EXPECT_FALSE(scene.occluded(Ray({0, 0, 0}, {0, 0, -1}, 0, 2.9f)));
}

TEST(Triangle, ShadingTangentsAreContinuousAcrossEdges) {
    // Two triangles sharing the edge (1,0,0)-(0,1,0), UVs stretched differently on each.
    MeshData d;
    d.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}};
    d.normals = {{0, 0, 1}, {0, 0, 1}, {0, 0, 1}, {0, 0, 1}};
    d.uvs = {{0, 0}, {1, 0}, {0, 1}, {2, 0.5f}};
    d.indices = {0, 1, 2, 1, 3, 2};
    OneShape s(std::make_shared<TriangleMesh>(d, Transform()));
    SurfaceHit a, b;
    // Just either side of the shared edge's midpoint.
    ASSERT_TRUE(s.hit({0.499f, 0.499f, 1}, {0, 0, -1}, a));
    ASSERT_TRUE(s.hit({0.501f, 0.501f, 1}, {0, 0, -1}, b));
    ASSERT_NE(a.primId, b.primId);
    EXPECT_GT(dot(normalize(a.dpdu), normalize(b.dpdu)), 0.999f);
    EXPECT_GT(dot(a.shading.s, b.shading.s), 0.999f);
}

namespace {
// A k x k grid of quads (2 k^2 triangles) over [0,1]^2 at z = 0.
std::shared_ptr<TriangleMesh> gridMesh(int k) {
    MeshData d;
    for (int j = 0; j <= k; ++j)
        for (int i = 0; i <= k; ++i) d.positions.emplace_back(float(i) / k, float(j) / k, 0.0f);
    for (int j = 0; j < k; ++j)
        for (int i = 0; i < k; ++i) {
            uint32_t a = uint32_t(j * (k + 1) + i), b = a + 1, c = a + uint32_t(k) + 2, e = a + uint32_t(k) + 1;
            d.indices.insert(d.indices.end(), {a, b, c, a, c, e});
        }
    return std::make_shared<TriangleMesh>(std::move(d), Transform());
}

float hitDistance(Scene &s, Vec3f o, Vec3f d) {
    SurfaceHit h;
    return s.intersect(Ray(o, d), h) ? h.t : -1;
}
}  // namespace

TEST(Accelerator, CompactLayoutAboveAMillionPrimitivesAndSameHits) {
    Scene small;
    auto grid = gridMesh(8);
    small.build({grid});
    EXPECT_FALSE(small.accelerator().compact());
    Scene forced;
    forced.bvhLayout = EmbreeScene::Layout::Compact;
    forced.build({grid});
    EXPECT_TRUE(forced.accelerator().compact());
    for (float x : {0.1f, 0.37f, 0.9f})
        EXPECT_EQ(hitDistance(small, {x, 0.4f, 2}, {0.1f, 0, -1}), hitDistance(forced, {x, 0.4f, 2}, {0.1f, 0, -1}));

    Scene big;  // 2 * 708^2 = 1002528 triangles
    auto bigGrid = gridMesh(708);
    big.build({bigGrid});
    EXPECT_TRUE(big.accelerator().compact());
    EXPECT_NEAR(hitDistance(big, {0.5f, 0.5f, 1}, {0, 0, -1}), 1.0f, 1e-5f);
    big.bvhLayout = EmbreeScene::Layout::Fast;
    big.build({bigGrid});
    EXPECT_FALSE(big.accelerator().compact());
}

namespace {
// A closed, bumpy, smooth-shaded sphere with UVs (a lat-long grid whose vertices are
// jittered), its triangles shuffled and each turned by a random number of places, so
// that no two neighbours are consecutive; with one lone triangle floating outside it.
MeshData bumpySphere(int rows, int cols) {
    PCG32 rng(3, 9);
    MeshData d;
    auto vertex = [&](int j, int i) { return uint32_t(j * (cols + 1) + i); };
    for (int j = 0; j <= rows; ++j)
        for (int i = 0; i <= cols; ++i) {
            float theta = kPi * float(j) / float(rows), phi = 2 * kPi * float(i % cols) / float(cols);
            float r = 1 + 0.15f * (rng.nextFloat() - 0.5f) * (j > 0 && j < rows);
            if (i == cols) r = length(d.positions[vertex(j, 0)]);  // the seam repeats column 0
            Vec3f n(std::sin(theta) * std::cos(phi), std::cos(theta), std::sin(theta) * std::sin(phi));
            d.positions.push_back(n * r);
            d.normals.push_back(n);
            d.uvs.emplace_back(float(i) / float(cols), float(j) / float(rows));
        }
    std::vector<std::array<uint32_t, 3>> tris;
    for (int j = 0; j < rows; ++j)
        for (int i = 0; i < cols; ++i) {
            uint32_t a = vertex(j, i), b = vertex(j, i + 1), c = vertex(j + 1, i + 1), e = vertex(j + 1, i);
            if (j > 0) tris.push_back({a, c, b});
            if (j < rows - 1) tris.push_back({a, e, c});
        }
    for (size_t k = tris.size(); k > 1; --k) std::swap(tris[k - 1], tris[rng.nextUInt(uint32_t(k))]);
    for (auto &t : tris) std::rotate(t.begin(), t.begin() + rng.nextUInt(3), t.end());
    uint32_t lone = uint32_t(d.positions.size());
    d.positions.insert(d.positions.end(), {{1.5f, 0, 0}, {1.5f, 0.5f, 0}, {1.5f, 0, 0.5f}});
    d.normals.insert(d.normals.end(), {{1, 0, 0}, {1, 0, 0}, {1, 0, 0}});
    d.uvs.insert(d.uvs.end(), {{0, 0}, {1, 0}, {0, 1}});
    tris.push_back({lone, lone + 1, lone + 2});
    for (auto &t : tris) d.indices.insert(d.indices.end(), t.begin(), t.end());
    return d;
}
}  // namespace

// Small meshes go to Embree as triangles and big ones as quads. Triangles that are
// neighbours in the file pair up in the first pass (all of a grid's); the greedy pass
// pairs neighbours wherever they are (most of the shuffled sphere's).
TEST(Mesh, BigMeshesAreTracedAsQuadsOfTriangleNeighbours) {
    EXPECT_EQ(gridMesh(8)->quadCount(), 0u);
    auto grid = gridMesh(100);  // 20000 triangles
    ASSERT_GT(grid->primitiveCount(), TriangleMesh::kPairAbove);
    EXPECT_EQ(grid->quadCount(), grid->primitiveCount() / 2);
    TriangleMesh sphere(bumpySphere(40, 80), Transform(), nullptr, TriangleMesh::Pairing::Always);
    size_t n = sphere.primitiveCount();  // 40 * 80 * 2 - 2 * 80 + 1
    ASSERT_EQ(n, 6241u);
    EXPECT_LT(sphere.quadCount(), n * 6 / 10);
    EXPECT_GE(sphere.quadCount(), (n + 1) / 2);
}

// A paired mesh gives the hits of the same mesh as triangles: the same triangle, point,
// normals, UV, tangents and per-face material, for rays in every direction and rays at the
// long edge of the lone triangle (its quad's other triangle is nothing); and a copy of it
// (InstancedMesh) those of the mesh built in place, for the rays in every direction (at
// an edge, the copy's rays, in its own space, may pass on the other side of it). With UVs
// and vertex normals, and without (where the default UVs follow each triangle's own
// vertex order).
TEST(Mesh, QuadPairsHitWhereTheirTrianglesDo) {
    MeshData smooth = bumpySphere(24, 48), flat = smooth;
    flat.uvs.clear();
    flat.normals.clear();
    std::vector<uint32_t> faces(smooth.indices.size() / 3);
    for (size_t f = 0; f < faces.size(); ++f) faces[f] = uint32_t(f % 3);
    std::vector<MaterialPtr> materials;
    for (int k = 0; k < 3; ++k)
        materials.push_back(test::makeMaterial(R"({"type": "lambertian", "albedo": 0.)" + std::to_string(k + 1) + "}"));
    Transform place = Transform::rotate(35, {0.3f, 1, 0.2f}) * Transform::scale({1.2f, 0.8f, -1});
    for (const MeshData *data : {&smooth, &flat}) {
        SCOPED_TRACE(data == &smooth ? "with UVs and normals" : "flat, without UVs");
        auto make = [&](TriangleMesh::Pairing pairing, const Transform &xf) {
            std::vector<uint32_t> f = faces;
            auto m = std::make_shared<TriangleMesh>(*data, xf, &f, pairing);
            m->setMaterials(materials, f);
            return m;
        };
        auto quads = make(TriangleMesh::Pairing::Always, place), tris = make(TriangleMesh::Pairing::Never, place);
        ASSERT_GT(quads->quadCount(), 0u);
        ASSERT_EQ(tris->quadCount(), 0u);
        auto proto = std::make_shared<MeshPrototype>(make(TriangleMesh::Pairing::Always, Transform()));
        auto copy = std::make_shared<InstancedMesh>(proto, place);
        copy->setMaterials(materials, faces);
        OneShape a(quads), b(tris), c(copy);
        PCG32 rng(12, 5);
        int hits = 0, edges = 0;
        for (int i = 0; i < 4400; ++i) {
            Vec3f o, d;
            if (i < 4000) {
                o = warp::squareToUniformSphere(rng.next2D()) * 4;
                d = normalize(warp::squareToUniformSphere(rng.next2D()) * 1.2f - o);
            } else {  // at the lone triangle's long edge, from (1.5, 0.5, 0) to (1.5, 0, 0.5)
                float s = rng.nextFloat(), jitter = (rng.nextFloat() - 0.5f) * 4e-7f;
                o = place.point({3, 0.3f, 0.2f});
                d = normalize(place.point({1.5f, 0.5f * (1 - s) + jitter, 0.5f * s}) - o);
            }
            SurfaceHit ha, hb, hc;
            bool hitA = a.hit(o, d, ha), hitB = b.hit(o, d, hb), withCopy = i < 4000;
            ASSERT_EQ(hitA, hitB) << "ray " << i;
            if (withCopy) {
                ASSERT_EQ(hitA, c.hit(o, d, hc)) << "ray " << i;
            }
            if (!hitA) continue;
            ++hits;
            EXPECT_LT(length(ha.p - (o + d * ha.t)), 1e-5f) << "ray " << i;  // the barycentrics place the hit
            EXPECT_NEAR(ha.t, hb.t, 1e-5f) << "ray " << i;
            if (withCopy) {
                EXPECT_LT(length(hc.p - (o + d * hc.t)), 1e-4f) << "ray " << i;
                EXPECT_NEAR(ha.t, hc.t, 1e-4f) << "ray " << i;
            }
            for (const SurfaceHit *h : {&hb, &hc}) {
                if (h == &hc && !withCopy) continue;
                if (h->primId != ha.primId) {  // on a shared edge, either triangle
                    ++edges;
                    EXPECT_LT(length(h->p - ha.p), 1e-4f) << "ray " << i;
                    continue;
                }
                EXPECT_LT(length(h->p - ha.p), 1e-4f) << "ray " << i;
                EXPECT_LT(length(h->ns - ha.ns), 1e-4f) << "ray " << i;
                EXPECT_LT(length(h->ng - ha.ng), 1e-4f) << "ray " << i;
                EXPECT_LT(std::abs(h->uv.x - ha.uv.x) + std::abs(h->uv.y - ha.uv.y), 1e-4f) << "ray " << i;
                EXPECT_LT(length(h->dpdu - ha.dpdu), 1e-3f * length(ha.dpdu)) << "ray " << i;
                EXPECT_LT(length(h->dpdv - ha.dpdv), 1e-3f * length(ha.dpdv)) << "ray " << i;
                EXPECT_EQ(h->material, ha.material) << "ray " << i;
            }
            EXPECT_EQ(ha.material, materials[faces[ha.primId]].get()) << "ray " << i;
        }
        EXPECT_GT(hits, 1900);
        EXPECT_LT(edges, 8);
    }
}

// Small meshes whose triangles are all flat keep each triangle's frame, and their hits
// are the records the full computation gives: bit for bit without vertex normals (with
// and without UVs); with each triangle's three normals the same (tilted off the face),
// the same but for the rounding of the normal's interpolation. Smooth normals, paired
// meshes and big meshes compute every hit.
TEST(Mesh, SmallFlatMeshesKeepTheirFramesAndHitAsWithout) {
    MeshData smooth = bumpySphere(8, 16), plain = smooth, uvOnly = smooth, faceNormals;
    plain.uvs.clear();
    plain.normals.clear();
    uvOnly.normals.clear();
    PCG32 rng(8, 2);
    for (size_t f = 0; f * 3 < smooth.indices.size(); ++f) {  // unshared vertices, one normal per face
        const uint32_t *i = &smooth.indices[3 * f];
        const Vec3f &a = smooth.positions[i[0]], &b = smooth.positions[i[1]], &c = smooth.positions[i[2]];
        Vec3f n = normalize(normalize(cross(b - a, c - a)) + Vec3f(rng.nextFloat(), rng.nextFloat(), rng.nextFloat()) * 0.3f);
        for (int k = 0; k < 3; ++k) {
            faceNormals.positions.push_back(smooth.positions[i[k]]);
            faceNormals.uvs.push_back(smooth.uvs[i[k]]);
            faceNormals.normals.push_back(n);
            faceNormals.indices.push_back(uint32_t(faceNormals.positions.size() - 1));
        }
    }
    faceNormals.uvs.clear();  // (UVs and normals together get smooth tangents)
    Transform place = Transform::rotate(25, {0.3f, 1, 0.2f}) * Transform::scale({1.2f, 0.8f, -1});
    EXPECT_FALSE(TriangleMesh(smooth, place).keepsFrames());
    EXPECT_FALSE(TriangleMesh(plain, place, nullptr, TriangleMesh::Pairing::Always).keepsFrames());
    EXPECT_FALSE(gridMesh(40)->keepsFrames());  // 3200 triangles, flat
    EXPECT_TRUE(gridMesh(20)->keepsFrames());   // 800
    for (const MeshData *data : {&plain, &uvOnly, &faceNormals}) {
        SCOPED_TRACE(data == &plain ? "plain" : data == &uvOnly ? "UVs, no normals" : "a normal per face");
        TriangleMesh mesh(*data, place);
        ASSERT_LE(mesh.primitiveCount(), TriangleMesh::kFramesUpTo);
        ASSERT_TRUE(mesh.keepsFrames());
        for (int k = 0; k < 4000; ++k) {
            unsigned prim = unsigned(rng.nextUInt() % mesh.primitiveCount());
            float u = rng.nextFloat(), v = rng.nextFloat() * (1 - u);
            SurfaceHit hit, full;
            mesh.fillHit(Ray(Vec3f(0), Vec3f(0, 0, 1)), prim, u, v, 1, hit);
            mesh.fillTriangle(prim, u, v, full);
            full.primId = prim;
            if (data != &faceNormals) {
                ASSERT_TRUE(test::samePoint(hit, full)) << "triangle " << prim << " at " << u << ", " << v;
                continue;
            }
            ASSERT_TRUE(hit.p == full.p && hit.uv.x == full.uv.x && hit.uv.y == full.uv.y && hit.ng == full.ng &&
                        hit.dpdu == full.dpdu && hit.dpdv == full.dpdv && hit.primId == prim);
            for (const auto &[a, b] : {std::pair{hit.ns, full.ns}, {hit.shading.s, full.shading.s},
                                       {hit.shading.t, full.shading.t}, {hit.shading.n, full.shading.n}})
                ASSERT_LT(length(a - b), 1e-6f) << "triangle " << prim;
        }
    }
}

// An OBJ file the scene uses more than once is read once and its uses are instances of
// one object-space mesh; each keeps its own transform (here rotated, non-uniformly scaled,
// mirrored, and inside a transformed group) and its own materials (the usemtl names
// through each use's material_prefix). Every hit of random rays agrees with the scene
// built with "instancing": false (each copy baked into world space): distance, point,
// normals, UV, tangents and material.
TEST(Mesh, RepeatedObjFilesAreInstancesOfOneMesh) {
    auto dir = test::tempDir("instancing");
    test::writeFile(dir / "tet.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\n"
                                     "vt 0 0\nvt 1 0\nvt 0 1\nvt 1 1\n"
                                     "vn -1 -1 -1\nvn 1 -0.2 -0.2\nvn -0.2 1 -0.2\nvn -0.2 -0.2 1\n"
                                     "usemtl a\nf 1/1/1 3/3/3 2/2/2\nf 1/1/1 2/2/2 4/4/4\n"
                                     "usemtl b\nf 1/1/1 4/4/4 3/3/3\nf 2/2/2 3/3/3 4/4/4\n");
    auto load = [&](bool instancing) {
        std::string text = std::string(R"({"camera": {"resolution": [4, 4]},
            "accelerator": {"instancing": )") + (instancing ? "true" : "false") + R"(},
            "materials": [{"name": "a", "type": "lambertian", "albedo": 0.1},
                          {"name": "b", "type": "lambertian", "albedo": 0.2},
                          {"name": "x.a", "type": "lambertian", "albedo": 0.3},
                          {"name": "x.b", "type": "diffuse_light", "emit": 1}],
            "surfaces": [
                {"type": "mesh", "filename": "tet.obj"},
                {"type": "mesh", "filename": "tet.obj", "material_prefix": "x.",
                 "transform": [{"scale": [1.5, 0.5, -1]}, {"rotate": [30, 1, 1, 0]}, {"translate": [2, 0, 0]}]},
                {"type": "group", "transform": {"rotate": [75, 0, 0, 1]}, "children": [
                    {"type": "mesh", "filename": "tet.obj", "transform": {"translate": [0, 0, 2]}}]},
                {"type": "sphere", "radius": 0.3, "transform": {"translate": [0, -2, 0]}}]})";
        return loadSceneFromString(text, (dir / "i.json").string(), {false});
    };
    auto inst = load(true), baked = load(false);
    ASSERT_EQ(inst->shapes.size(), 4u);
    ASSERT_EQ(baked->shapes.size(), 4u);
    const MeshPrototype *shared = nullptr;
    for (int i = 0; i < 3; ++i) {
        auto *m = dynamic_cast<const InstancedMesh *>(inst->shapes[size_t(i)].get());
        ASSERT_NE(m, nullptr) << i;
        if (!shared) shared = &m->prototype();
        EXPECT_EQ(&m->prototype(), shared) << i;
        EXPECT_NE(dynamic_cast<const TriangleMesh *>(baked->shapes[size_t(i)].get()), nullptr) << i;
    }
    EXPECT_EQ(inst->lights.size(), baked->lights.size());  // the x.b faces of the second copy emit
    auto materialIndex = [](const SurfaceHit &h) {
        auto list = h.shape->materials();
        return std::find(list.begin(), list.end(), h.material) - list.begin();
    };
    auto shapeIndex = [](const Scene &s, const SurfaceHit &h) {
        for (size_t i = 0; i < s.shapes.size(); ++i)
            if (s.shapes[i].get() == h.shape) return int(i);
        return -1;
    };
    PCG32 rng(5, 2);
    int hits = 0, disagree = 0;
    for (int k = 0; k < 20000; ++k) {
        Vec3f o(6 * rng.nextFloat() - 3, 6 * rng.nextFloat() - 3, 6 * rng.nextFloat() - 3);
        Vec3f target(4 * rng.nextFloat() - 1, 4 * rng.nextFloat() - 2, 4 * rng.nextFloat() - 1);
        Ray r(o, normalize(target - o));
        SurfaceHit a, b;
        bool ha = inst->intersect(r, a), hb = baked->intersect(r, b);
        if (ha != hb || (ha && shapeIndex(*inst, a) != shapeIndex(*baked, b))) {
            ++disagree;  // grazing an edge: one representation's rounding finds it
            continue;
        }
        if (!ha) continue;
        ++hits;
        EXPECT_NEAR(a.t, b.t, 1e-4f * (1 + b.t));
        expectNear(a.p, b.p, 2e-4f);
        EXPECT_GT(dot(a.ng, b.ng), 0.9999f);
        EXPECT_GT(dot(a.ns, b.ns), 0.9999f);
        EXPECT_NEAR(a.uv.x, b.uv.x, 2e-4f);
        EXPECT_NEAR(a.uv.y, b.uv.y, 2e-4f);
        expectNear(a.dpdu, b.dpdu, 1e-3f * (1 + length(b.dpdu)));
        expectNear(a.dpdv, b.dpdv, 1e-3f * (1 + length(b.dpdv)));
        EXPECT_EQ(materialIndex(a), materialIndex(b));
        EXPECT_EQ(a.material->isEmissive(), b.material->isEmissive());
    }
    EXPECT_GT(hits, 2000);
    EXPECT_LE(disagree, 20) << hits;
}

// The path tracers keep one hit record for a whole path, so every hit must write every
// field a fresh record would hold (a field left over from the previous hit would be read
// as this one's). Each hit into a record poisoned with NaNs and all-ones pointers must equal
// the same hit into a fresh record, for every kind of shape, with and without UVs, normals
// and normal maps, and in instances.
TEST(Scene, EveryHitWritesTheWholeRecord) {
    auto dir = test::tempDir("whole_record");
    test::writeFile(dir / "tet.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\n"
                                     "vt 0 0\nvt 1 0\nvt 0 1\nvt 1 1\n"
                                     "vn -1 -1 -1\nvn 1 -0.2 -0.2\nvn -0.2 1 -0.2\nvn -0.2 -0.2 1\n"
                                     "f 1/1/1 3/3/3 2/2/2\nf 1/1/1 2/2/2 4/4/4\nf 1/1/1 4/4/4 3/3/3\nf 2/2/2 3/3/3 4/4/4\n");
    test::writeFile(dir / "plain.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n");
    std::string text = R"({"camera": {"resolution": [4, 4]},
        "materials": [{"name": "bumpy", "type": "lambertian", "albedo": 0.5,
                       "bump_map": {"type": "noise", "scale": 8}}],
        "surfaces": [
            {"type": "sphere", "radius": 0.5, "transform": {"translate": [-2, 0, 0]}},
            {"type": "sphere", "radius": 0.4, "material": "bumpy", "transform": [{"scale": [1, 2, 1]}, {"translate": [0, -2, 0]}]},
            {"type": "quad", "size": 1, "transform": [{"rotate": [40, 1, 1, 0]}, {"translate": [2, 0, 0]}]},
            {"type": "disk", "radius": 0.5, "material": "bumpy", "transform": {"translate": [0, 2, 0]}},
            {"type": "triangle", "positions": [[0, 0, 2], [1, 0, 2], [0, 1, 2]]},
            {"type": "mesh", "filename": "tet.obj", "transform": {"translate": [-2, -2, -2]}},
            {"type": "mesh", "filename": "tet.obj", "material": "bumpy", "transform": {"translate": [2, 2, -2]}},
            {"type": "mesh", "filename": "plain.obj", "transform": {"translate": [0, 0, -2]}}]})";
    auto scene = loadSceneFromString(text, (dir / "s.json").string(), {false});
    const Vec3f centres[] = {{-2, 0, 0},      {0, -2, 0},      {2, 0, 0},          {0, 2, 0},
                             {0.3f, 0.3f, 2}, {-1.8f, -1.8f, -1.8f}, {2.2f, 2.2f, -1.8f}, {0.2f, 0.2f, -1.8f}};
    std::map<const Shape *, int> hitsOn;
    PCG32 rng(11, 3);
    int hits = 0;
    for (int k = 0; k < 20000; ++k) {  // from anywhere around, toward a shape
        Vec3f o = warp::squareToUniformSphere({rng.nextFloat(), rng.nextFloat()}) * 6;
        Vec3f d = centres[k % 8] + Vec3f(rng.nextFloat(), rng.nextFloat(), rng.nextFloat()) * 0.6f - Vec3f(0.3f) - o;
        SurfaceHit fresh, reused;
        std::memset(static_cast<void *>(&reused), 0xff, sizeof reused);
        bool a = scene->intersect(Ray(o, d), fresh), b = scene->intersect(Ray(o, d), reused);
        ASSERT_EQ(a, b);
        if (!a) continue;
        ++hits;
        const Vec3f &va = fresh.toViewer, &vb = reused.toViewer;
        ASSERT_TRUE(test::samePoint(fresh, reused) && fresh.t == reused.t && va.x == vb.x && va.y == vb.y &&
                    va.z == vb.z && fresh.shape == reused.shape && fresh.material == reused.material)
            << "ray " << k << " hit a record differently when it was not fresh";
        ++hitsOn[fresh.shape];
    }
    EXPECT_GT(hits, 10000);
    ASSERT_EQ(hitsOn.size(), scene->shapes.size());
    for (const auto &[shape, n] : hitsOn) EXPECT_GT(n, 500);
}

// The accelerator's "spheres": "embree": a sphere placed by a similarity is Embree's own
// point sphere, which finds the hits the analytic one finds (the same t to single-precision
// rounding, the same point, normal and uv); an ellipsoid stays analytic.
TEST(Sphere, EmbreePointSpheresFindTheAnalyticHits) {
    const Transform similar = Transform::translate({0.3f, -0.2f, -5}) * Transform::rotate(35, {1, 2, 0}) *
                              Transform::scale(Vec3f(1.7f));
    const Transform stretched = Transform::translate({0, 0, -5}) * Transform::scale({1, 2, 0.5f});
    for (bool isSimilar : {true, false}) {
        const Transform &xf = isSimilar ? similar : stretched;
        OneShape analytic(makeSphere(1, xf)), embree(makeSphere(1, xf, true));
        PCG32 rng(7, 3);
        int hits = 0, roundedApart = 0;  // (Embree's spheres round t their own way; the analytic copy does not)
        for (int i = 0; i < 20000; ++i) {
            Vec3f o = Vec3f(rng.nextFloat(), rng.nextFloat(), rng.nextFloat()) * 6.0f - Vec3f(3, 3, -2);
            Vec3f target = xf.point(warp::squareToUniformSphere(rng.next2D()) * 1.2f);
            SurfaceHit a, b;
            bool ha = analytic.hit(o, target - o, a), hb = embree.hit(o, target - o, b);
            // (a ray that grazes the sphere may be found by one and missed by the other)
            if (ha != hb) {
                EXPECT_LT(std::abs(length(xf.inverse().point(ha ? a.p : b.p)) - 1), 1e-3f);
                continue;
            }
            if (!ha) continue;
            ++hits;
            roundedApart += b.t != a.t;
            EXPECT_NEAR(b.t, a.t, 1e-4f * a.t);
            expectNear(b.p, a.p, 1e-4f * (1 + length(a.p)));
            expectNear(b.ng, a.ng, 1e-3f);
            EXPECT_NEAR(b.uv.x, a.uv.x, 1e-3f);
            EXPECT_NEAR(b.uv.y, a.uv.y, 1e-3f);
        }
        EXPECT_GT(hits, 8000);
        if (isSimilar) EXPECT_GT(roundedApart, hits / 4);  // traced by Embree's sphere
        else EXPECT_EQ(roundedApart, 0);                        // still analytic
    }
}
