// Rays leave a surface from just past the error bound of the hit point (SurfaceHit::pError,
// core/interaction.h). A ray leaving a shape must never hit that shape again where it
// left it, whatever the shape's size, place and orientation: checked here for every kind
// of shape, from hits found by rays from all around, in directions on both sides.
// That the origin is close enough not to skip geometry that touches the surface is
// checked on images (test_render.cpp: ContactsDoNotMoveWithTheScene).
#include <gtest/gtest.h>
#include <cmath>
#include <string>
#include <vector>
#include "core/rng.h"
#include "core/warp.h"
#include "scene/scene.h"
#include "shapes/instanced_mesh.h"
#include "shapes/triangle_mesh.h"

using namespace musa;

namespace {

/// A closed convex mesh: a UV sphere of radius 1 at the origin.
MeshData sphereMesh(int rings, int segments) {
    MeshData d;
    for (int j = 0; j <= rings; ++j)
        for (int i = 0; i < segments; ++i) {
            float th = kPi * float(j) / rings, ph = 2 * kPi * float(i) / segments;
            d.positions.emplace_back(std::sin(th) * std::cos(ph), std::cos(th), std::sin(th) * std::sin(ph));
        }
    for (int j = 0; j < rings; ++j)
        for (int i = 0; i < segments; ++i) {
            uint32_t a = uint32_t(j * segments + i), b = uint32_t(j * segments + (i + 1) % segments);
            uint32_t c = a + uint32_t(segments), e = b + uint32_t(segments);
            if (j > 0) d.indices.insert(d.indices.end(), {a, b, e});
            if (j < rings - 1) d.indices.insert(d.indices.end(), {a, e, c});
        }
    return d;
}

struct Placement {
    float scale;
    Vec3f translation;
    float angle;  // degrees about a fixed skew axis; 0: axis-aligned
    Transform transform() const {
        return Transform::translate(translation) * Transform::rotate(angle, normalize(Vec3f(1, 2, 3))) *
               Transform::scale(Vec3f(scale));
    }
};

struct Counts {
    int rays = 0, selfHits = 0, lostInside = 0;
};

/// Hits on `shape` (of world-space bounding radius about `radius` around `centre`) from
/// rays all around it; from each, rays leaving in random directions. `closedConvex`: a
/// ray leaving into the inside must cross it and leave at the far side; `analytic`: a
/// sphere (one primitive), else flat facets.
Counts leaveFromHits(const ShapeBuildPtr &shape, const Vec3f &centre, float radius, bool closedConvex, bool analytic,
                     uint64_t seed) {
    Scene scene;
    scene.build({shape});
    PCG32 rng(seed, 7);
    Counts n;
    for (int k = 0; k < 1500; ++k) {
        Vec3f o = centre + warp::squareToUniformSphere({rng.nextFloat(), rng.nextFloat()}) * (3 * radius);
        Vec3f target = centre + (Vec3f(rng.nextFloat(), rng.nextFloat(), rng.nextFloat()) - Vec3f(0.5f)) * radius;
        SurfaceHit h;
        if (!scene.intersect(Ray(o, target - o), h)) continue;
        for (int j = 0; j < 8; ++j) {
            Vec3f d = warp::squareToUniformSphere({rng.nextFloat(), rng.nextFloat()});
            float c = dot(d, h.ng);
            if (std::abs(c) < 1e-3f) continue;  // (tangent: the side is not defined)
            bool inward = closedConvex && c * dot(h.ng, h.toViewer) < 0;
            ++n.rays;
            SurfaceHit again;
            bool hit = scene.intersect(spawnRay(h, d), again);
            if (!inward) {
                n.selfHits += hit;
            } else if (!hit) {
                ++n.lostInside;
            } else if (again.shape == h.shape && again.primId == h.primId) {
                // A flat facet is never hit again; a sphere only across its chord.
                float chord = 2 * radius * std::abs(c);
                n.selfHits += !analytic || again.t * length(d) < 0.5f * chord;
            }
        }
    }
    return n;
}

const Placement kPlacements[] = {
    {1, {0, 0, 0}, 0},          {1, {0.5f, -0.25f, 0.75f}, 0}, {1, {0, 0, 0}, 37},
    {0.01f, {3, -2, 1}, 71},    {300, {0, 0, 0}, 12},           {300, {1000, -500, 2000}, 53},
    {1, {2000, 1500, -1000}, 0}, {1, {2000, 1500, -1000}, 29},  {0.05f, {400, 0, 0}, 83},
};

/// The placements above and random ones: scales from 1/1000 to 1000, up to 10000 from the
/// origin.
std::vector<Placement> placements() {
    std::vector<Placement> all(std::begin(kPlacements), std::end(kPlacements));
    PCG32 rng(5, 9);
    for (int k = 0; k < 12; ++k) {
        float scale = std::pow(10.0f, rng.nextFloat() * 6 - 3);
        Vec3f t = (Vec3f(rng.nextFloat(), rng.nextFloat(), rng.nextFloat()) - Vec3f(0.5f)) * std::pow(10.0f, rng.nextFloat() * 4) * 2;
        all.push_back({scale, t, rng.nextFloat() * 360});
    }
    return all;
}

std::string describe(const Placement &p) {
    return "scale " + std::to_string(p.scale) + ", translate (" + std::to_string(p.translation.x) + ", " +
           std::to_string(p.translation.y) + ", " + std::to_string(p.translation.z) + "), rotate " +
           std::to_string(p.angle);
}

void expectNoSelfHits(const char *kind, ShapeBuildPtr (*make)(const Transform &), bool closedConvex, float localRadius,
                      bool analytic = false) {
    uint64_t seed = 1;
    for (const Placement &p : placements()) {
        Transform xf = p.transform();
        Counts n = leaveFromHits(make(xf), xf.point(Vec3f(0)), localRadius * p.scale, closedConvex, analytic, seed++);
        EXPECT_GT(n.rays, 2000) << kind << ", " << describe(p);
        EXPECT_EQ(n.selfHits, 0) << kind << ", " << describe(p) << ": of " << n.rays << " rays";
        EXPECT_EQ(n.lostInside, 0) << kind << ", " << describe(p) << ": of " << n.rays << " rays";
    }
}

}  // namespace

TEST(RayOffsets, NoQuadIsHitAgainByARayLeavingIt) {
    expectNoSelfHits("quad", [](const Transform &xf) { return ShapeBuildPtr(makeQuad({2, 2}, xf)); }, false, 1);
}

TEST(RayOffsets, NoDiskIsHitAgainByARayLeavingIt) {
    expectNoSelfHits("disk", [](const Transform &xf) { return ShapeBuildPtr(makeDisk(1, xf)); }, false, 1);
}

TEST(RayOffsets, NoSphereIsHitAgainByARayLeavingIt) {
    expectNoSelfHits("sphere", [](const Transform &xf) { return ShapeBuildPtr(makeSphere(1, xf)); }, true, 1, true);
}

// Embree's own point spheres (the accelerator's "spheres": "embree"), with the same offsets.
TEST(RayOffsets, NoEmbreeSphereIsHitAgainByARayLeavingIt) {
    expectNoSelfHits("embree sphere", [](const Transform &xf) { return ShapeBuildPtr(makeSphere(1, xf, true)); }, true, 1,
                     true);
}

TEST(RayOffsets, NoTriangleIsHitAgainByARayLeavingIt) {
    expectNoSelfHits("triangle", [](const Transform &xf) {
        MeshData d;
        d.positions = {{-1, -1, 0}, {1, -1, 0}, {0, 1, 0}};
        d.indices = {0, 1, 2};
        return ShapeBuildPtr(std::make_shared<TriangleMesh>(std::move(d), xf));
    }, false, 1);
}

// A closed tessellated sphere: a ray leaving outward hits none of the triangles around
// the one it leaves (at shared edges and vertices too), one leaving inward crosses it.
TEST(RayOffsets, NoConvexMeshIsHitAgainByARayLeavingIt) {
    expectNoSelfHits("mesh", [](const Transform &xf) {
        return ShapeBuildPtr(std::make_shared<TriangleMesh>(sphereMesh(12, 24), xf));
    }, true, 1);
}

TEST(RayOffsets, NoInstancedMeshIsHitAgainByARayLeavingIt) {
    expectNoSelfHits("instance", [](const Transform &xf) {
        auto proto = std::make_shared<const MeshPrototype>(std::make_shared<TriangleMesh>(sphereMesh(12, 24), Transform()));
        return ShapeBuildPtr(std::make_shared<InstancedMesh>(proto, xf));
    }, true, 1);
}
