// Light sampling: for sphere, quad and triangle lights and environment maps, drawn
// directions follow the reported pdf (chi-square), the pdf integrates to one, and
// pdf() agrees with the pdf reported at sampling; also under transforms.
#include <gtest/gtest.h>
#include <cmath>
#include "core/direction_cone.h"
#include "core/frame.h"
#include "core/rng.h"
#include "core/spherical_rectangle.h"
#include "core/spherical_triangle.h"
#include "core/warp.h"
#include "lights/environment_map.h"
#include "lights/light.h"
#include "lights/light_bvh.h"
#include "lights/light_sampler.h"
#include "scene/scene.h"
#include "shapes/instanced_mesh.h"
#include "shapes/triangle_mesh.h"
#include "tests/helpers.h"
#include "tests/stats.h"

using namespace musa;

namespace {

// Every point of the scene's geometry along a ray from ref (front to back).
std::vector<SurfaceHit> allHits(const Scene &scene, const Vec3f &ref, const Vec3f &wi) {
    std::vector<SurfaceHit> hits;
    Ray r(ref, wi);
    SurfaceHit h;
    while (hits.size() < 8 && scene.intersect(r, h)) {
        hits.push_back(h);
        r.tmin = h.t * (1 + 1e-5f) + 1e-6f;
        h = SurfaceHit();
    }
    return hits;
}

// Tests a light as seen from `ref`. Lights are placed near the grid's equator (along
// x), where its cells are even; at the poles they are thin wedges. The density of a direction is the sum over the
// light's points along it (area sampling also picks points hidden behind the front).
// (`at` may carry a surface normal, which lights may use to aim their samples.)
void checkLightAt(const Light &light, const Scene &scene, const LightContext &at, const char *what, int sub = 24,
                  int samples = 400000, int refine = 1) {
    const Vec3f ref = at.p;
    auto r = test::chi2Directions(
        [&](PCG32 &rng) -> std::optional<Vec3f> {
            LightSample s;
            Vec2f u = rng.next2D();
            if (!light.sample(at, u, rng.nextFloat(), s)) return std::nullopt;
            return s.wi;
        },
        [&](const Vec3f &wi) -> double {
            if (light.isInfinite()) return light.pdf(at, wi, nullptr);
            double sum = 0;
            for (const SurfaceHit &h : allHits(scene, ref, wi)) sum += light.pdf(at, wi, &h);
            return sum;
        },
        samples, 40, 80, 0.01, 1, 1, sub, refine);
    EXPECT_TRUE(r.passed) << what << ": " << r.message;
    EXPECT_NEAR(r.integral, 1, 1e-2) << what;
    // pdf at the sampled direction equals the pdf reported by sample().
    PCG32 rng(3, 9);
    for (int i = 0; i < 500; ++i) {
        LightSample s;
        Vec2f u = rng.next2D();
        if (!light.sample(at, u, rng.nextFloat(), s)) continue;
        float p;
        if (light.isInfinite()) {
            p = light.pdf(at, s.wi, nullptr);
        } else {
            // The sampled point is one of the hits along the ray.
            p = -1;
            float best = 1e-3f * s.dist;  // near a silhouette, front and back hits almost coincide
            for (const SurfaceHit &h : allHits(scene, ref, s.wi))
                if (std::abs(h.t - s.dist) < best) {
                    best = std::abs(h.t - s.dist);
                    p = light.pdf(at, s.wi, &h);
                }
            ASSERT_GE(p, 0) << what << ": the sampled point is not on the light";
        }
        EXPECT_NEAR(p, s.pdf, 2e-3f * s.pdf + 1e-6f) << what;
    }
}
void checkLight(const Light &light, const Scene &scene, const Vec3f &ref, const char *what, int sub = 24,
                int samples = 400000, int refine = 1) {
    checkLightAt(light, scene, LightContext(ref), what, sub, samples, refine);
}

struct LightScene {
    Scene scene;
    explicit LightScene(ShapeBuildPtr s) {
        s->setMaterial(test::makeMaterial(R"({"type": "diffuse_light", "emit": 1})"));
        scene.build({s});
    }
    const Light &light() const { return *scene.lights.at(0); }
};

}  // namespace

TEST(AreaLight, SphereConeSampling) {
    LightScene ls(makeSphere(0.7f, Transform::translate({-2, 0.2f, 0.3f})));
    checkLight(ls.light(), ls.scene, {0, 0, 0}, "sphere");
    checkLight(ls.light(), ls.scene, {-1.2f, 0, 0}, "sphere near");
    checkLight(ls.light(), ls.scene, {-2.1f, 0.3f, 0.2f}, "sphere from inside");
}

TEST(AreaLight, ScaledRotatedSphereAndEllipsoid) {
    LightScene uni(makeSphere(0.5f, Transform::translate({3, 0.2f, 0}) * Transform::rotate(40, {1, 1, 0}) *
                                          Transform::scale(Vec3f(1.5f))));
    checkLight(uni.light(), uni.scene, {0, 0, 0}, "uniformly scaled sphere");
    // Ellipsoids are area sampled. Seen from outside, their density has a 1/cos
    // singularity at the silhouette that the test's cell integration cannot resolve,
    // so the direction test looks from inside, where every direction hits once.
    LightScene ell(makeSphere(0.5f, Transform::translate({-2, 0, 0}) * Transform::rotate(30, {0, 0, 1}) *
                                          Transform::scale({2, 0.5f, 1})));
    checkLight(ell.light(), ell.scene, {-2.1f, 0.05f, 0.1f}, "ellipsoid from inside");
}

TEST(AreaLight, QuadUnderRotationAndScale) {
    // A rectangle: spherical-rectangle sampling, from a distance, close up (where area
    // sampling would be poor), from behind, nearly edge-on and far away.
    LightScene q(makeQuad({1, 2}, Transform::translate({-1.5f, 0.3f, 0}) * Transform::rotate(80, {0.3f, 1, 0}) *
                                      Transform::scale({1.5f, 1, 1})));
    checkLight(q.light(), q.scene, {0, 0, 0}, "quad");
    checkLight(q.light(), q.scene, {-1.35f, 0.2f, 0.15f}, "quad close up");
    checkLight(q.light(), q.scene, {-1.9f, 0.2f, -0.1f}, "quad from behind");
    // From surface points: the samples follow the receiver's cosine (a bilinear warp).
    checkLightAt(q.light(), q.scene, LightContext({-1.35f, 0.2f, 0.15f}, normalize(Vec3f(0.3f, 1, 0.2f))),
                 "quad close up, from a surface");
    checkLightAt(q.light(), q.scene, LightContext({0, 0, 0}, Vec3f(0, 0, 1)), "quad, from a surface");
    // Sheared into a parallelogram: area sampling converted to solid angle.
    Mat4 shear = Mat4::identity();
    shear.m[0][1] = 0.6f;
    LightScene sheared(makeQuad({1, 2}, Transform::translate({-1.5f, 0.3f, 0}) * Transform::rotate(80, {0.3f, 1, 0}) *
                                            Transform::fromMatrix(shear)));
    checkLight(sheared.light(), sheared.scene, {0, 0, 0}, "parallelogram");
}

TEST(AreaLight, RectangleSamplingIsUniformInSolidAngle) {
    // Every sample of a rectangle has the same density 1/S, where S (the solid angle)
    // matches the integral of the area density over the rectangle.
    LightScene q(makeQuad({2, 1}, Transform::translate({0, 0, -0.5f})));
    const Light &l = q.light();
    Vec3f ref(0.3f, -0.2f, 0);
    PCG32 rng(5, 6);
    float first = -1;
    double S = 0;  // midpoint rule over the rectangle of dA cos / d^2
    const int n = 400;
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) {
            Vec3f p((i + 0.5f) / n * 2 - 1, (j + 0.5f) / n - 0.5f, -0.5f);
            Vec3f d = p - ref;
            S += (2.0 / n) * (1.0 / n) * 0.5 / std::pow(double(length(d)), 3);
        }
    for (int k = 0; k < 200; ++k) {
        LightSample s;
        ASSERT_TRUE(l.sample(ref, rng.next2D(), rng.nextFloat(), s));
        if (first < 0) first = s.pdf;
        EXPECT_NEAR(s.pdf, first, 1e-4f * first);
    }
    EXPECT_NEAR(1 / first, S, 1e-4 * S);
    // Far away (1.6e-6 sr) the solid angle stays accurate, and samples land on the quad.
    LightScene far(makeQuad({0.05f, 0.05f}, Transform::translate({0, 0, -40})));
    double farS = 0.05 * 0.05 / (40.0 * 40.0);
    for (int k = 0; k < 100; ++k) {
        LightSample s;
        ASSERT_TRUE(far.light().sample(Vec3f(0), rng.next2D(), rng.nextFloat(), s));
        EXPECT_NEAR(1 / s.pdf, farS, 1e-3 * farS);
        EXPECT_NEAR(s.p.z, -40, 1e-4f);
        EXPECT_LE(std::abs(s.p.x), 0.025f + 1e-6f);
        EXPECT_LE(std::abs(s.p.y), 0.025f + 1e-6f);
    }
}

// From a point on a surface, the cosine warp (the receiver's cosine at the light's corners,
// bilinear over the sampling's square) lowers the variance of the irradiance estimate, for
// a rectangle and for a triangle, with the same mean; a warp with the corners mixed up
// would raise it.
TEST(AreaLight, ReceiverCosineWarpLowersVariance) {
    MeshData d;
    d.positions = {{-1, 0.5f, -1}, {1, 0.5f, -1}, {1, 0.5f, 1}};
    d.indices = {0, 1, 2};
    LightScene quad(makeQuad({2, 2}, Transform::translate({0, 0.5f, 0}) * Transform::rotate(90, {1, 0, 0})));
    LightScene tri(std::make_shared<TriangleMesh>(d, Transform()));
    // A point on the floor beside the light, whose normal sees it from high to grazing.
    Vec3f x(1.3f, 0, 0.2f), n(0, 1, 0);
    for (const LightScene *ls : {&quad, &tri}) {
        double s1[2] = {0, 0}, s2[2] = {0, 0};
        PCG32 rng(5, 1);
        const int N = 200000;
        for (int i = 0; i < N; ++i)
            for (int k = 0; k < 2; ++k) {
                LightSample s;
                double e = 0;
                LightContext at = k == 0 ? LightContext(x, n) : LightContext(x);
                if (ls->light().sample(at, rng.next2D(), rng.nextFloat(), s) && s.pdf > 0)
                    e = s.L.average() * std::max(0.0f, dot(n, s.wi)) / s.pdf;
                s1[k] += e;
                s2[k] += e * e;
            }
        double mean[2], var[2];
        for (int k = 0; k < 2; ++k) {
            mean[k] = s1[k] / N;
            var[k] = s2[k] / N - mean[k] * mean[k];
        }
        const char *what = ls == &quad ? "quad" : "triangle";
        EXPECT_NEAR(mean[0], mean[1], 4 * std::sqrt((var[0] + var[1]) / N)) << what;
        EXPECT_LT(var[0], 0.7 * var[1]) << what << ": warped " << var[0] << ", not " << var[1];
    }
}

// The solid angle of rectangles seen from near and far (1e-9 sr to nearly 2 pi), against
// the closed form sum over the corners of atan(x y / (z r)) in long double: relative
// error below 1e-5 everywhere (the sum of four acos it replaced was off by 1e-3 at
// 1e-9 sr); where it is too small to be accurate, init declines (area sampling then).
TEST(AreaLight, RectangleSolidAngleIsAccurateNearAndFar) {
    auto F = [](long double x, long double y, long double z) { return atanl(x * y / (z * sqrtl(x * x + y * y + z * z))); };
    PCG32 rng(4, 7);
    int far = 0, near = 0, declined = 0;
    for (int c = 0; c < 20000; ++c) {
        float scale = std::pow(10.0f, rng.nextFloat() * 6 - 3);
        Vec3f ref = Vec3f(rng.nextFloat() - 0.5f, rng.nextFloat() - 0.5f, rng.nextFloat() - 0.5f) *
                    (c % 3 == 0 ? 400.0f : c % 5 == 0 ? 0.04f : 4.0f);
        Vec3f ex = normalize(Vec3f(1, 0.3f, -0.2f)), ey = normalize(cross(ex, Vec3f(0.1f, 1, 0.4f)));
        SphericalRectangle::Rectangle r;
        ASSERT_TRUE(SphericalRectangle::rectangle(Vec3f(-0.3f, 0.2f, 0.1f) * scale, ex * (0.2f + rng.nextFloat()) * scale,
                                                  ey * (0.2f + rng.nextFloat()) * scale, r));
        Vec3f d = r.corner - ref;
        long double x0 = dot(d, r.x), y0 = dot(d, r.y), z = std::abs(dot(d, r.z)), x1 = x0 + r.lengthX, y1 = y0 + r.lengthY;
        long double S = fabsl(F(x1, y1, z) - F(x0, y1, z) - F(x1, y0, z) + F(x0, y0, z));
        SphericalRectangle sr;
        if (!sr.init(ref, r)) {
            ++declined;
            continue;
        }
        ASSERT_NEAR(sr.solidAngle() / double(S), 1, 1e-5) << "S = " << double(S) << ", case " << c;
        for (int k = 0; k < 4; ++k) {  // invert() undoes sample()
            Vec2f u = rng.next2D(), back = sr.invert(sr.sample(u));
            ASSERT_NEAR(back.x, u.x, 2e-3f) << "case " << c;
            ASSERT_NEAR(back.y, u.y, 2e-3f) << "case " << c;
        }
        far += S < 1e-6;
        near += S > 3;
    }
    EXPECT_GT(far, 500);
    EXPECT_GT(near, 100);
    EXPECT_LT(declined, 2000);
}

// Random triangles seen from near and far: where init accepts one, its solid angle equals
// the angle sum less pi in long double (relative error below 1e-6), and every sample lies
// inside it (on the triangle's side of each of its three great circles, to rounding).
TEST(AreaLight, SphericalTriangleIsAccurateNearAndFar) {
    auto angleAt = [](const long double a[3], const long double b[3], const long double c[3]) {
        auto crossL = [](const long double *x, const long double *y, long double *r) {
            r[0] = x[1] * y[2] - x[2] * y[1];
            r[1] = x[2] * y[0] - x[0] * y[2];
            r[2] = x[0] * y[1] - x[1] * y[0];
        };
        long double n1[3], n2[3];
        crossL(a, b, n1);
        crossL(a, c, n2);
        long double d = n1[0] * n2[0] + n1[1] * n2[1] + n1[2] * n2[2];
        long double l = sqrtl((n1[0] * n1[0] + n1[1] * n1[1] + n1[2] * n1[2]) * (n2[0] * n2[0] + n2[1] * n2[1] + n2[2] * n2[2]));
        return acosl(std::clamp(d / l, -1.0L, 1.0L));
    };
    PCG32 rng(6, 2);
    int accepted = 0, large = 0, small = 0;
    for (int c = 0; c < 20000; ++c) {
        float scale = std::pow(10.0f, rng.nextFloat() * 6 - 3);
        Vec3f p[3];
        for (Vec3f &q : p) q = Vec3f(rng.nextFloat() - 0.5f, rng.nextFloat() - 0.5f, rng.nextFloat() - 0.5f) * scale;
        Vec3f ref = Vec3f(rng.nextFloat() - 0.5f, rng.nextFloat() - 0.5f, rng.nextFloat() - 0.5f) * scale *
                    (c % 4 == 0 ? 0.05f : 2.0f);  // (a quarter close to the triangle's middle)
        if (c % 4 == 0) ref += (p[0] + p[1] + p[2]) * (1.0f / 3);
        SphericalTriangle st;
        if (!st.init(ref, p[0], p[1], p[2])) continue;
        ++accepted;
        long double u[3][3];
        for (int k = 0; k < 3; ++k) {
            long double d[3] = {(long double)p[k].x - ref.x, (long double)p[k].y - ref.y, (long double)p[k].z - ref.z};
            long double l = sqrtl(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
            for (int i = 0; i < 3; ++i) u[k][i] = d[i] / l;
        }
        long double S = angleAt(u[0], u[1], u[2]) + angleAt(u[1], u[2], u[0]) + angleAt(u[2], u[0], u[1]) - M_PIl;
        ASSERT_NEAR(st.solidAngle() / double(S), 1, 1e-6) << "case " << c;
        large += S > 3;
        small += S < 1e-2;
        Vec3f a = normalize(p[0] - ref), b = normalize(p[1] - ref), cc = normalize(p[2] - ref);
        const Vec3f edge[3][3] = {{a, b, cc}, {b, cc, a}, {cc, a, b}};  // great circle, and the vertex off it
        for (int k = 0; k < 8; ++k) {
            Vec2f u = rng.next2D();
            Vec3f w = st.sample(u);
            ASSERT_NEAR(length(w), 1, 1e-5f);
            Vec2f back = st.invert(w);  // (u.x is lost where u.y is near 0: all of it is b)
            ASSERT_NEAR(back.y, u.y, 2e-3f) << "case " << c;
            if (u.y > 0.05f) {
                ASSERT_NEAR(back.x, u.x, 2e-3f) << "case " << c;
            }
            for (const auto &e : edge) {
                Vec3f n = normalize(cross(e[0], e[1]));
                ASSERT_GE(dot(w, n) * (dot(e[2], n) > 0 ? 1 : -1), -2e-6f) << "case " << c;
            }
        }
    }
    EXPECT_GT(accepted, 4000);
    EXPECT_GT(large, 500);
    EXPECT_GT(small, 50);
}

TEST(AreaLight, DiskUnderRotationAndNonUniformScale) {
    // Area sampling converted to solid angle; a non-uniform scale makes an ellipse, whose
    // area (and so density) the sampling must follow. From in front, close up, and behind.
    LightScene d(makeDisk(0.8f, Transform::translate({-1.5f, 0.3f, 0}) * Transform::rotate(70, {0.3f, 1, 0}) *
                                    Transform::scale({1.6f, 0.7f, 1})));
    checkLight(d.light(), d.scene, {0, 0, 0}, "disk");
    checkLight(d.light(), d.scene, {-1.3f, 0.3f, 0.2f}, "disk close up");
    // Seen obliquely from here, the ellipse is thin: a finer grid integrates its pdf, and
    // more samples (at 400 000, p was 0.0098, a 1% event; with 4x the samples, a real
    // mismatch would show more clearly, and none does).
    checkLight(d.light(), d.scene, {-2.2f, 0.2f, -0.3f}, "disk from behind", 96, 1600000, 4);
    EXPECT_NEAR(d.scene.shapes[0]->area(0), kPi * 0.8f * 0.8f * 1.6f * 0.7f, 1e-4f);
}

TEST(AreaLight, TriangleMesh) {
    MeshData d;
    d.positions = {{-2, -1, -1}, {-2, -1, 1}, {-2, 1, 0}, {-1, 1, 1}};
    d.indices = {0, 1, 2, 1, 3, 2};
    LightScene m(std::make_shared<TriangleMesh>(d, Transform::rotate(10, {0, 1, 0})));
    checkLight(m.light(), m.scene, {0.5f, 0, 0}, "mesh");
    // Close up, both triangles by their solid angles; and from behind.
    checkLight(m.light(), m.scene, {-1.5f, 0.1f, 0.2f}, "mesh close up");
    checkLight(m.light(), m.scene, {-2.6f, 0.2f, -0.1f}, "mesh from behind");
    // From surface points: the samples follow the receiver's cosine (a bilinear warp).
    checkLightAt(m.light(), m.scene, LightContext({-1.5f, 0.1f, 0.2f}, normalize(Vec3f(0.2f, 1, -0.3f))),
                 "mesh close up, from a surface");
    checkLightAt(m.light(), m.scene, LightContext({-1.7f, -0.4f, 0.2f}, Vec3f(0, 0, 1)), "mesh at grazing, from a surface");
}

// A triangle seen from a point: the corners of the unit square map to its vertices, every
// sample has the density (the triangle's probability) / (its solid angle), the solid angle
// is that integral of cos / d^2 over the triangle, and samples land on the triangle.
TEST(AreaLight, TriangleSamplingIsUniformInSolidAngle) {
    const Vec3f v[3] = {{-1, -0.5f, -0.6f}, {1.2f, -0.4f, -0.3f}, {0.1f, 0.9f, -0.5f}};
    Vec3f ref(0.2f, 0.1f, 0.1f);
    SphericalTriangle st;
    ASSERT_TRUE(st.init(ref, v[0], v[1], v[2]));
    const Vec2f corners[3] = {{0, 1}, {0, 0}, {1, 1}};
    for (int c = 0; c < 3; ++c) {
        Vec3f w = st.sample(corners[c]);
        EXPECT_GT(dot(w, normalize(v[c] - ref)), 1 - 1e-6f) << "vertex " << c;
    }
    Vec3f n = normalize(cross(v[1] - v[0], v[2] - v[0]));
    double S = 0, area = 0;  // midpoint rule over a fine triangular grid
    const int k = 600;
    for (int i = 0; i < k; ++i)
        for (int j = 0; i + j < k; ++j)
            for (int up = 0; up < (i + j + 1 < k ? 2 : 1); ++up) {
                double b1 = (i + (up ? 2 : 1) / 3.0) / k, b2 = (j + (up ? 2 : 1) / 3.0) / k;
                Vec3f p = v[0] + (v[1] - v[0]) * float(b1) + (v[2] - v[0]) * float(b2);
                Vec3f d = p - ref;
                double dA = 0.5 * length(cross(v[1] - v[0], v[2] - v[0])) / (double(k) * k);
                S += dA * std::abs(double(dot(n, d))) / std::pow(double(length(d)), 3);
                area += dA;
            }
    EXPECT_NEAR(st.solidAngle() / S, 1, 1e-4);
    MeshData d;
    d.positions = {v[0], v[1], v[2], v[0] + Vec3f(0, 0, -2), v[1] + Vec3f(0, 0, -2), v[2] + Vec3f(0, 0, -2)};
    d.indices = {0, 1, 2, 3, 4, 5};  // and a larger copy behind (by area, 1/2 each)
    LightScene m(std::make_shared<TriangleMesh>(d, Transform()));
    PCG32 rng(8, 3);
    int front = 0;
    for (int i = 0; i < 2000; ++i) {
        LightSample s;
        ASSERT_TRUE(m.light().sample(ref, rng.next2D(), rng.nextFloat(), s));
        if (s.p.z < -1) continue;
        ++front;
        EXPECT_NEAR(s.pdf, float(0.5 / st.solidAngle()), 1e-5f * s.pdf);
        Vec3f b = cross(v[1] - v[0], s.p - v[0]);  // on the triangle's plane, inside its edges
        EXPECT_NEAR(dot(n, s.p - v[0]), 0, 1e-5f);
        EXPECT_GE(dot(b, n), -1e-6f);
        EXPECT_GE(dot(cross(v[2] - v[1], s.p - v[1]), n), -1e-6f);
        EXPECT_GE(dot(cross(v[0] - v[2], s.p - v[2]), n), -1e-6f);
    }
    EXPECT_NEAR(front, 1000, 120);
    // Out of range (from a point on the triangle's plane, and from far off): declined, and
    // the light samples such a triangle by area, its pdf() agreeing.
    EXPECT_FALSE(st.init(v[0] + (v[1] - v[0]) * 2.0f, v[0], v[1], v[2]));
    Vec3f far = ref + Vec3f(0, 0, 300);
    EXPECT_FALSE(st.init(far, v[0], v[1], v[2]));
    EXPECT_TRUE(st.init(ref + Vec3f(0, 0, 1), v[0], v[1], v[2]));
    EXPECT_FALSE(st.init(ref + Vec3f(0, 0, 3), v[0], v[1], v[2]));  // beyond twice its radius
    for (int i = 0; i < 200; ++i) {
        LightSample s;
        ASSERT_TRUE(m.light().sample(far, rng.next2D(), rng.nextFloat(), s));
        Vec3f dd = s.p - far;
        float byArea = lengthSquared(dd) / (2 * float(area) * std::abs(dot(n, normalize(dd))));
        EXPECT_NEAR(s.pdf, byArea, 1e-3f * byArea);
        if (s.p.z < -1) continue;  // (the back copy, behind the front one from here)
        SurfaceHit h;
        ASSERT_TRUE(m.scene.intersect(Ray(far, s.wi), h));
        EXPECT_NEAR(m.light().pdf(far, s.wi, &h), s.pdf, 1e-3f * s.pdf);
    }
}

// A copy of a mesh placed by an instance transform (rotated, sheared by a non-uniform
// scale, mirrored) samples its world-space triangles: areas, densities and directions as
// for the mesh built with that transform.
TEST(AreaLight, InstancedMesh) {
    MeshData d;
    d.positions = {{-0.5f, -1, -1}, {-0.5f, -1, 1}, {-0.5f, 1, 0}, {0.5f, 1, 1}};
    d.indices = {0, 1, 2, 1, 3, 2};
    Transform place = Transform::translate({-1.5f, 0, 0}) * Transform::rotate(40, {0.2f, 1, 0.1f}) *
                      Transform::scale({1.3f, 0.6f, -0.9f});
    auto proto = std::make_shared<MeshPrototype>(std::make_shared<TriangleMesh>(d, Transform()));
    LightScene inst(std::make_shared<InstancedMesh>(proto, place));
    TriangleMesh baked(d, place);
    for (unsigned t = 0; t < 2; ++t) EXPECT_NEAR(inst.scene.shapes[0]->area(t), baked.area(t), 1e-5f * baked.area(t));
    EXPECT_NEAR(inst.scene.shapes[0]->sampledArea(), baked.area(0) + baked.area(1), 1e-5f);
    checkLight(inst.light(), inst.scene, {0.5f, 0.1f, 0}, "instanced mesh");
    checkLight(inst.light(), inst.scene, {-3.5f, -0.2f, 0.3f}, "instanced mesh from the other side");
}

TEST(EnvironmentMap, RealHdriSamplesFollowThePdf) {
    auto img = std::make_shared<Image>(Image::read(std::string(MUSA_SOURCE_DIR) + "/scenes/envmaps/chinese_garden_1k.hdr"));
    EnvironmentMap env(img, 1, Transform());
    EXPECT_TRUE(env.halfTexels());  // a Radiance file's texels fit half precision exactly
    Scene empty;
    // The sun covers a few of the map's 1024x512 texels: a fine integration grid, and
    // enough samples that the dim sky's cells expect more than a handful each.
    checkLight(env, empty, {0, 0, 0}, "chinese garden", 96, 1600000);
    EnvironmentMap rotated(img, 1, Transform::rotate(70, {0.3f, 1, 0.2f}));
    checkLight(rotated, empty, {0, 0, 0}, "rotated chinese garden", 96, 1600000);
    // The sun is where the map says: most samples within 2 degrees of the brightest texel.
    int w = img->width(), h = img->height(), bx = 0, by = 0;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            if (img->at(x, y).luminance() > img->at(bx, by).luminance()) bx = x, by = y;
    Vec3f sun = EnvironmentMap::uvToDirection({(bx + 0.5f) / w, (by + 0.5f) / h});
    PCG32 rng(1, 1);
    int near = 0, n = 20000;
    for (int i = 0; i < n; ++i) {
        LightSample s;
        if (env.sample(Vec3f(0), rng.next2D(), 0, s) && dot(s.wi, sun) > std::cos(radians(2))) ++near;
    }
    EXPECT_GT(near, n / 3);  // the sun holds about two thirds of this map's energy
}

TEST(EnvironmentMap, SyntheticTwoDegreeSun) {
    auto img = std::make_shared<Image>(256, 128, Color3(0.05f));
    Vec3f sunDir = normalize(Vec3f(0.4f, 0.6f, -0.7f));
    for (int y = 0; y < 128; ++y)
        for (int x = 0; x < 256; ++x) {
            Vec3f d = EnvironmentMap::uvToDirection({(x + 0.5f) / 256, (y + 0.5f) / 128});
            if (dot(d, sunDir) > std::cos(radians(2))) img->at(x, y) = Color3(5000);
        }
    EnvironmentMap env(img, 1, Transform());
    EXPECT_FALSE(env.halfTexels());  // 0.05 needs a float's mantissa: this test covers float texels
    Scene empty;
    checkLight(env, empty, {0, 0, 0}, "2-degree sun", 24, 1600000);
}

// MIS compensation (LightContext::allowIncompletePdf): the second distribution, of the
// luminance above the map's mean, follows its own pdf (chi-square, integral 1, pdf of the
// sample as reported), under a rotated map and with a portal; directions dimmer than the
// mean get pdf 0, the rest more than the full distribution gives them; a constant map keeps
// the full distribution, and the light's power is the full map's.
TEST(EnvironmentMap, CompensatedSamplingFollowsItsPdf) {
    auto img = std::make_shared<Image>(Image::read(std::string(MUSA_SOURCE_DIR) + "/scenes/envmaps/chinese_garden_1k.hdr"));
    EnvironmentMap env(img, 1, Transform());
    float power = env.power();
    Scene empty;
    const LightContext incomplete(Vec3f(0), Vec3f(0), true);
    checkLightAt(env, empty, incomplete, "compensated chinese garden", 96, 1600000);
    EXPECT_EQ(env.power(), power);
    EnvironmentMap rotated(img, 2, Transform::rotate(70, {0.3f, 1, 0.2f}));
    checkLightAt(rotated, empty, incomplete, "compensated, rotated", 96, 1600000);
    EnvironmentMap::Portal window{{-2, -0.4f, -0.6f}, {0, 0, 1.2f}, {0, 0.8f, 0}};
    EnvironmentMap portal(img, 1, Transform(), {window});
    checkLightAt(portal, empty, LightContext({-1.7f, 0.1f, 0.2f}, Vec3f(0), true), "compensated, portal", 48, 1600000, 4);

    // Zero below the mean, and more above it: at texel centres (where the lookup is the
    // texel's own value), for texels whose neighbours are also under the mean (the density
    // interpolates between them). The mean luminance is that of the lookup over the sphere
    // (estimated here from the texels, weighted by their solid angles).
    const int w = img->width(), h = img->height();
    double sum = 0, weight = 0;
    for (int y = 0; y < h; ++y) {
        double sinTheta = std::sin(M_PI * (y + 0.5) / h);
        for (int x = 0; x < w; ++x) sum += sinTheta * img->at(x, y).luminance();
        weight += sinTheta * w;
    }
    const double mean = sum / weight;
    PCG32 rng(5, 3);
    int dim = 0, bright = 0, n = 20000;
    for (int i = 0; i < n; ++i) {
        int x = int(rng.nextUInt(uint32_t(w))), y = 1 + int(rng.nextUInt(uint32_t(h - 2)));
        Vec3f d = EnvironmentMap::uvToDirection({(x + 0.5f) / w, (y + 0.5f) / h});
        float full = env.pdf(Vec3f(0), d, nullptr), comp = env.pdf(incomplete, d, nullptr);
        float around = 0;
        for (int dy = -1; dy <= 1; ++dy)
            for (int dx = -1; dx <= 1; ++dx) around = std::max(around, img->at((x + dx + w) % w, y + dy).luminance());
        float L = img->at(x, y).luminance();
        if (around < 0.98 * mean) {
            EXPECT_EQ(comp, 0) << "texel " << x << ", " << y << ": luminance " << L << " under the mean " << mean;
            ++dim;
        } else if (L > 4 * mean) {
            EXPECT_GT(comp, full) << "texel " << x << ", " << y << ": luminance " << L << ", mean " << mean;
            ++bright;
        }
    }
    EXPECT_GT(dim, n / 2);  // most of the sky is under the mean, which the sun raises
    EXPECT_GT(bright, 10);

    // A constant map has nothing above its mean: the full (uniform) distribution stays.
    EnvironmentMap constant(std::make_shared<Image>(64, 32, Color3(0.7f)), 1, Transform());
    for (int i = 0; i < 100; ++i) {
        Vec3f d = warp::squareToUniformSphere(rng.next2D());
        float full = constant.pdf(Vec3f(0), d, nullptr);
        EXPECT_NEAR(constant.pdf(incomplete, d, nullptr), full, 1e-6f * full);
        EXPECT_NEAR(full, 1 / (4 * M_PI), 0.02 / (4 * M_PI));
    }
}

// What the compensation is for, and what it costs: the irradiance of a surface under the
// garden map, estimated by MIS of a cosine-weighted sample and a light sample with the power
// heuristic, has the same mean with compensated light samples as with full ones; facing
// the sun, a sixth of the variance; facing away, where the light samples the sun in vain and
// the sky is left to the cosine sample, about 1.1 times the variance (as measured; pbrt-v4's
// compensation has the same trade).
TEST(EnvironmentMap, CompensationLowersMisVariance) {
    auto img = std::make_shared<Image>(Image::read(std::string(MUSA_SOURCE_DIR) + "/scenes/envmaps/chinese_garden_1k.hdr"));
    EnvironmentMap env(img, 1, Transform());
    auto moments = [&](bool incomplete, const Vec3f &n) {
        const LightContext at(Vec3f(0), n, incomplete);
        Frame frame(n);
        PCG32 rng(7, 1);
        const int N = 400000;
        double s1 = 0, s2 = 0;
        for (int i = 0; i < N; ++i) {
            double f = 0;
            Vec3f wb = frame.toWorld(warp::squareToCosineHemisphere(rng.next2D()));
            float pb = std::max(0.0f, dot(wb, n)) * float(M_1_PI), pl = env.pdf(at, wb, nullptr);
            if (pb > 0) f += env.Le(wb).luminance() * dot(wb, n) * pb / (pb * pb + pl * pl);
            LightSample ls;
            if (env.sample(at, rng.next2D(), 0, ls) && dot(ls.wi, n) > 0) {
                float cb = dot(ls.wi, n) * float(M_1_PI);
                f += ls.L.luminance() * dot(ls.wi, n) * ls.pdf / (ls.pdf * ls.pdf + cb * cb);
            }
            s1 += f;
            s2 += f * f;
        }
        double m = s1 / N;
        return std::pair<double, double>(m, (s2 / N - m * m) / N);  // the mean and its variance
    };
    // (Measured ratios: 0.157, 0.159 and 0.172 toward the sun; 1.11, 1.14 and 1.13 away.)
    for (Vec3f n : {Vec3f(0, 1, 0), Vec3f(0, 0, 1), Vec3f(-1, 0, 0), Vec3f(1, 0, 0), Vec3f(0, 0, -1), Vec3f(0, -1, 0)}) {
        auto [mFull, vFull] = moments(false, n);
        auto [mComp, vComp] = moments(true, n);
        std::string facing = "normal " + std::to_string(n.x) + " " + std::to_string(n.y) + " " + std::to_string(n.z);
        EXPECT_NEAR(mComp, mFull, 5 * std::sqrt(vFull + vComp)) << facing;
        bool towardSun = mFull > 2;  // (3.1 to 4.2, against 0.43 to 0.52 away from it)
        EXPECT_LT(vComp, (towardSun ? 0.3 : 1.3) * vFull) << facing << ": " << vComp / vFull << " of the variance";
    }
}

// Portals: most samples follow the map's luminance restricted to what the point sees
// through the portals, the rest the whole map; the reported pdf is that mixture's, from a
// distance, close up, beside the portal, from both sides, under a rotated map, with two
// portals, and in the plane of one.
namespace {
// The garden map behind a window facing +x at x = -2, for the portal tests (split in three,
// so that their chi-square checks run in parallel). The portal tables' cells are about 0.2
// degrees wide, and the sun lights a few of them: the pdf jumps inside many bins, so those
// are integrated on a 4x finer grid (with 48 points a side and no refinement, the expected
// counts were off by enough that 3.2 M samples failed two checks; refined, all pass at
// 400 k to 3.2 M). 1.6 M samples keep the pooled low-count bins few.
struct GardenWindow {
    static constexpr int SUB = 48, N = 1600000, REFINE = 4;
    std::shared_ptr<Image> img =
        std::make_shared<Image>(Image::read(std::string(MUSA_SOURCE_DIR) + "/scenes/envmaps/chinese_garden_1k.hdr"));
    EnvironmentMap::Portal window{{-2, -0.4f, -0.6f}, {0, 0, 1.2f}, {0, 0.8f, 0}};
    EnvironmentMap env{img, 1, Transform(), {window}};
    Scene empty;
    void check(const EnvironmentMap &map, const Vec3f &at, const char *what) {
        checkLight(map, empty, at, what, SUB, N, REFINE);
    }
};
}  // namespace

TEST(EnvironmentMap, PortalSamplingFollowsThePdf) {
    GardenWindow g;
    g.check(g.env, {0, 0, 0}, "portal");
    g.check(g.env, {-1.7f, 0.1f, 0.2f}, "portal close up");
}

TEST(EnvironmentMap, PortalSamplingFollowsThePdfBesideAndBehind) {
    GardenWindow g;
    g.check(g.env, {-1.9f, 0.6f, 1.1f}, "beside the portal");
    g.check(g.env, {-2.5f, 0.1f, -0.2f}, "from the other side");
}

TEST(EnvironmentMap, PortalSamplingFollowsThePdfWithTwoPortals) {
    GardenWindow g;
    auto &img = g.img;
    auto &window = g.window;
    auto &env = g.env;
    EnvironmentMap::Portal skylight{{-0.5f, 1.5f, -0.5f}, {1, 0, 0}, {0, 0, 0.7f}};
    EnvironmentMap two(img, 1, Transform::rotate(70, {0.3f, 1, 0.2f}), {window, skylight});
    g.check(two, {0.1f, 0.2f, 0}, "two portals, rotated map");
    g.check(two, {0.3f, 1.5f, 0.1f}, "in the plane of one portal");
    // 80% of the samples pass through the window; without portals, few do.
    EnvironmentMap plain(img, 1, Transform());
    PCG32 rng(2, 4);
    int through = 0, plainThrough = 0, n = 20000;
    auto crosses = [&](const Vec3f &wi) {
        float t = -2 / wi.x;
        Vec3f q = wi * t;
        return t > 0 && q.y >= -0.4f && q.y <= 0.4f && q.z >= -0.6f && q.z <= 0.6f;
    };
    for (int i = 0; i < n; ++i) {
        Vec2f u = rng.next2D();
        float uc = rng.nextFloat();
        LightSample s;
        if (env.sample(Vec3f(0), u, uc, s) && crosses(s.wi)) ++through;
        if (plain.sample(Vec3f(0), u, uc, s) && crosses(s.wi)) ++plainThrough;
    }
    EXPECT_GT(through, n * 78 / 100);
    EXPECT_LT(plainThrough, n / 20);
    // Through a window facing the sun, samples find the sun more often than the map's own
    // distribution does (about two thirds of the map's energy is the sun's).
    int w = img->width(), h = img->height(), bx = 0, by = 0;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            if (img->at(x, y).luminance() > img->at(bx, by).luminance()) bx = x, by = y;
    Vec3f sun = EnvironmentMap::uvToDirection({(bx + 0.5f) / w, (by + 0.5f) / h});
    Vec3f a = normalize(cross(sun, Vec3f(0, 1, 0))), b = cross(a, sun);
    EnvironmentMap::Portal sunny{sun * 2 - a * 0.4f - b * 0.3f, a * 0.8f, b * 0.6f};
    EnvironmentMap facing(img, 1, Transform(), {sunny});
    g.check(facing, {0.1f, 0, 0}, "a window facing the sun");
    int sunSamples = 0, plainSun = 0;
    for (int i = 0; i < n; ++i) {
        Vec2f u = rng.next2D();
        float uc = rng.nextFloat();
        LightSample s;
        if (facing.sample(Vec3f(0), u, uc, s) && dot(s.wi, sun) > std::cos(radians(2))) ++sunSamples;
        if (plain.sample(Vec3f(0), u, uc, s) && dot(s.wi, sun) > std::cos(radians(2))) ++plainSun;
    }
    EXPECT_GT(sunSamples, n * 85 / 100);
    EXPECT_LT(plainSun, n * 75 / 100);
    // Radiance is the map's: a portal changes sampling, never the light.
    for (int i = 0; i < 100; ++i) {
        LightSample s;
        if (!env.sample(Vec3f(0.2f, 0, 0), rng.next2D(), rng.nextFloat(), s)) continue;
        Color3 L = plain.Le(s.wi);
        EXPECT_NEAR(s.L.g, L.g, 1e-2f * L.g + 1e-7f);  // (the sun is steep: rounding of the direction)
    }
}

// LeAndPdf (an escaped ray's radiance and MIS density from one lookup) gives what Le and
// pdf give apart: under a rotated map, with portals, from points on either side of them,
// for the colour background's default, and for directions that are not unit vectors.
TEST(EnvironmentMap, LeAndPdfAgreeWithLeAndPdfApart) {
    auto img = std::make_shared<Image>(Image::read(std::string(MUSA_SOURCE_DIR) + "/scenes/envmaps/chinese_garden_1k.hdr"));
    EnvironmentMap::Portal window{{-2, -0.4f, -0.6f}, {0, 0, 1.2f}, {0, 0.8f, 0}};
    EnvironmentMap plain(img, 1, Transform()), rotated(img, 3, Transform::rotate(70, {0.3f, 1, 0.2f})),
        portal(img, 1, Transform::rotate(20, {0, 1, 0}), {window});
    LightPtr constant = makeConstantInfiniteLight(Color3(0.2f, 0.5f, 1));
    const Light *lights[] = {&plain, &rotated, &portal, constant.get()};
    PCG32 rng(3, 9);
    for (int k = 0; k < 4; ++k) {
        const Light *l = lights[k];
        int positive = 0, scaledOff = 0, n = 4000;
        for (int i = 0; i < n; ++i) {
            Vec3f dir = warp::squareToUniformSphere(rng.next2D());
            Vec3f ref(rng.nextFloat() * 4 - 3, rng.nextFloat() - 0.5f, rng.nextFloat() - 0.5f);
            float pdf = -1;
            const LightContext from(ref, Vec3f(0), i % 2 == 1);  // the full and the compensated pdf
            Color3 L = l->LeAndPdf(dir, from, &pdf);
            Color3 Le = l->Le(dir);
            EXPECT_EQ(L.r, Le.r) << "light " << k << ", direction " << i;
            EXPECT_EQ(L.b, Le.b) << "light " << k << ", direction " << i;
            float apart = l->pdf(from, dir, nullptr);
            EXPECT_NEAR(pdf, apart, 1e-5f * apart) << "light " << k << ", direction " << i;  // float rounding
            EXPECT_EQ(l->LeAndPdf(dir, from, nullptr).g, L.g);  // no pdf asked for: the same radiance
            positive += !from.allowIncompletePdf && pdf > 0;  // (the compensated one is 0 for most)
            // A longer vector is the same direction (to rounding, which moves a steep sun's
            // density a little).
            float scaledPdf;
            Vec3f longer = dir * (0.3f + 4 * rng.nextFloat());
            Color3 Ls = l->LeAndPdf(longer, from, &scaledPdf);
            EXPECT_EQ(Ls.g, l->Le(longer).g);
            scaledOff += !(std::abs(scaledPdf - pdf) <= 1e-2f * pdf);
        }
        EXPECT_GT(positive, n / 2 * 9 / 10) << "light " << k;
        EXPECT_LT(scaledOff, n / 200) << "light " << k;
    }
}

TEST(EnvironmentMap, ConventionMatchesMitsuba) {
    // u = atan2(x, -z) / 2pi, v = acos(y) / pi: the image centre faces +z... (u = 0.5 -> +z).
    Vec2f c = EnvironmentMap::directionToUV({0, 0, 1});
    EXPECT_NEAR(c.x, 0.5f, 1e-6f);
    EXPECT_NEAR(c.y, 0.5f, 1e-6f);
    EXPECT_NEAR(EnvironmentMap::directionToUV({0, 1, 0}).y, 0, 1e-6f);  // row 0 at the zenith
    EXPECT_NEAR(EnvironmentMap::directionToUV({1, 0, 0}).x, 0.25f, 1e-6f);
    EXPECT_NEAR(EnvironmentMap::directionToUV({0, 0, -1}).x, 0, 1e-6f);
    for (Vec2f uv : {Vec2f(0.1f, 0.3f), Vec2f(0.7f, 0.9f), Vec2f(0.5f, 0.5f)}) {
        Vec2f back = EnvironmentMap::directionToUV(EnvironmentMap::uvToDirection(uv));
        EXPECT_NEAR(back.x, uv.x, 1e-5f);
        EXPECT_NEAR(back.y, uv.y, 1e-5f);
    }
    // A map that is red in its left half and blue in its right half, seen along +x / -x.
    auto img = std::make_shared<Image>(4, 2);
    for (int y = 0; y < 2; ++y)
        for (int x = 0; x < 4; ++x) img->at(x, y) = x < 2 ? Color3(1, 0, 0) : Color3(0, 0, 1);
    EnvironmentMap env(img, 2, Transform());
    EXPECT_NEAR(env.Le({1, 0, 0}).r, 2, 1e-5f);   // u = .25: texel centre of column 1
    EXPECT_NEAR(env.Le({-1, 0, 0}).b, 2, 1e-5f);  // u = .75
    // The transform rotates the map: rotating 180 degrees about y swaps the halves.
    EnvironmentMap rot(img, 1, Transform::rotate(180, {0, 1, 0}));
    EXPECT_NEAR(rot.Le({1, 0, 0}).b, 1, 1e-5f);
}

TEST(LightSampler, PowerProportional) {
    Scene scene;
    auto bright = test::makeMaterial(R"({"type": "diffuse_light", "emit": 3})");
    auto dim = test::makeMaterial(R"({"type": "diffuse_light", "emit": 1})");
    auto a = makeQuad({1, 1}, Transform()), b = makeQuad({1, 1}, Transform::translate({3, 0, 0}));
    a->setMaterial(bright);
    b->setMaterial(dim);
    scene.build({a, b});
    ASSERT_EQ(scene.lights.size(), 2u);
    LightSampler power(scene.lights, LightSampler::Mode::Power), uniform(scene.lights, LightSampler::Mode::Uniform),
        all(scene.lights, LightSampler::Mode::All);
    const Vec3f p(0.3f, 2, 0.1f);  // (where the choice is made: only "bvh" depends on it)
    EXPECT_NEAR(power.pmf(scene.lights[0].get(), p), 0.75f, 1e-5f);
    EXPECT_NEAR(uniform.pmf(scene.lights[1].get(), p), 0.5f, 1e-5f);
    // "all" samples each light every time: probability 1 each, in the MIS weights too.
    EXPECT_TRUE(all.all());
    EXPECT_EQ(all.lights().size(), 2u);
    EXPECT_EQ(all.pmf(scene.lights[0].get(), p), 1.0f);
    EXPECT_EQ(all.pmf(scene.lights[1].get(), p), 1.0f);
    EXPECT_EQ(all.pmf(nullptr, p), 0.0f);
    EXPECT_EQ(scene.areaLight(a.get()), scene.lights[0].get());
}

// The BVH light sampler's draws follow the probabilities pmf() reports, which sum to 1 at
// every point (in a medium, or on a surface with its normal) and are the ones each draw
// reports; the light near a point is the likely one, and a light at a surface's horizon the
// unlikely one.
TEST(LightBVH, DrawsFollowTheirProbabilities) {
    PCG32 rng;
    rng.seed(7, 3);
    std::vector<LightBVH::Item> items;
    for (int i = 0; i < 37; ++i) {
        Vec3f c(8 * rng.nextFloat() - 4, 8 * rng.nextFloat() - 4, 8 * rng.nextFloat() - 4);
        Vec3f half = i % 3 == 0 ? Vec3f(0) : Vec3f(rng.nextFloat(), rng.nextFloat(), 0.3f * rng.nextFloat());
        // (some without power: they keep the floor's share; some one-sided, facing some way)
        Vec3f axis = warp::squareToUniformSphere(rng.next2D());
        DirectionCone cone = i % 4 == 0 ? DirectionCone::all() : DirectionCone{axis, 2 * rng.nextFloat() - 1};
        items.push_back({i % 7 == 0 ? 0.0f : 0.1f + 10 * rng.nextFloat(), {c - half, c + half}, cone, i % 5 == 0});
    }
    LightBVH bvh(items);
    ASSERT_EQ(bvh.size(), items.size());
    for (int k = 0; k < 8; ++k) {
        Vec3f x(10 * rng.nextFloat() - 5, 10 * rng.nextFloat() - 5, 10 * rng.nextFloat() - 5);
        if (k == 0 || k == 6) x = items[3].box.centre();  // at a point light itself
        // (from k = 4 on, a surface point, with a normal)
        LightContext p = k < 4 ? LightContext(x) : LightContext(x, warp::squareToUniformSphere(rng.next2D()));
        double sum = 0;
        for (int i = 0; i < int(items.size()); ++i) {
            float q = bvh.pmf(p, i);
            EXPECT_GT(q, 0) << "item " << i;
            sum += q;
        }
        EXPECT_NEAR(sum, 1, 1e-5) << "point " << k;
        const int n = 200000;
        std::vector<double> observed(items.size(), 0), expected(items.size(), 0);
        for (int s = 0; s < n; ++s) {
            float q, v;
            int i = bvh.sample(p, rng.nextFloat(), &q, &v);
            ASSERT_GE(i, 0);
            ASSERT_EQ(q, bvh.pmf(p, i));
            ASSERT_TRUE(v >= 0 && v < 1);
            observed[size_t(i)] += 1;
        }
        for (size_t i = 0; i < items.size(); ++i) expected[i] = n * double(bvh.pmf(p, int(i)));
        test::Chi2Result r = test::chi2FromCounts(observed, expected, n, 0.01, 6);
        EXPECT_TRUE(r.passed) << "point " << k << ": " << r.message;
    }
    // Two equal lights: the one a point is next to takes most of its samples.
    LightBVH two({{1, {Vec3f(0), Vec3f(0)}}, {1, {Vec3f(10, 0, 0), Vec3f(10, 0, 0)}}});
    EXPECT_GT(two.pmf(Vec3f(1, 0, 0), 0), 0.95f);
    EXPECT_NEAR(two.pmf(Vec3f(5, 0, 0), 0), 0.5f, 1e-6f);
    LightBVH one({{2, {Vec3f(0), Vec3f(1)}}});
    EXPECT_EQ(one.pmf(Vec3f(3, 0, 0), 0), 1.0f);
    // Two equal one-sided panels side by side, facing up. A point above the first takes most
    // of its samples from it; a point below both sees only their backs, so neither has
    // importance and the split falls back on power. With the second two-sided, a point
    // below it takes all but the least share from it.
    DirectionCone up = DirectionCone::of({0, 1, 0});
    LightBVH panels({{1, {Vec3f(-0.5f, 0, -0.5f), Vec3f(0.5f, 0, 0.5f)}, up, false},
                     {1, {Vec3f(9.5f, 0, -0.5f), Vec3f(10.5f, 0, 0.5f)}, up, false}});
    EXPECT_GT(panels.pmf(Vec3f(0, 1, 0), 0), 0.95f);
    EXPECT_NEAR(panels.pmf(Vec3f(3, -1, 0), 0), 0.5f, 1e-6f);
    LightBVH mixed({{1, {Vec3f(-0.5f, 0, -0.5f), Vec3f(0.5f, 0, 0.5f)}, up, false},
                    {1, {Vec3f(9.5f, 0, -0.5f), Vec3f(10.5f, 0, 0.5f)}, up, true}});
    EXPECT_EQ(mixed.pmf(Vec3f(10, -1, 0), 1), 1 - LightBVH::kMinChild);
    EXPECT_GT(mixed.pmf(Vec3f(10, 1, 0), 1), 0.99f);
    // A spot light lights only its cone: below it, it is the likely one; beside it, the
    // point light twice as far away is.
    LightBVH spotAndPoint({{1, {Vec3f(0, 2, 0), Vec3f(0, 2, 0)}, {Vec3f(0, -1, 0), std::cos(0.5f)}, false, 1},
                           {1, {Vec3f(6, 0, 0), Vec3f(6, 0, 0)}}});
    EXPECT_GT(spotAndPoint.pmf(Vec3f(0, 0, 0), 0), 0.85f);
    EXPECT_EQ(spotAndPoint.pmf(Vec3f(3, 2, 0), 1), 1 - LightBVH::kMinChild);
    // Seen from a floor, of two equal lights at equal distances, the one overhead is the
    // likely one and the one on the horizon gets the least share; either side of the floor
    // alike (pbrt-v4's receiver term), and both alike from a point in a medium.
    LightBVH overheadAndHorizon({{1, {Vec3f(0, 3, 0), Vec3f(0, 3, 0)}}, {1, {Vec3f(3, 0, 0), Vec3f(3, 0, 0)}}});
    EXPECT_EQ(overheadAndHorizon.pmf({Vec3f(0), Vec3f(0, 1, 0)}, 0), 1 - LightBVH::kMinChild);
    EXPECT_EQ(overheadAndHorizon.pmf({Vec3f(0), Vec3f(0, -1, 0)}, 0), 1 - LightBVH::kMinChild);
    EXPECT_NEAR(overheadAndHorizon.pmf(Vec3f(0), 0), 0.5f, 1e-6f);
    // A light of some size is seen above the horizon in part: less likely, but not the least.
    LightBVH overheadAndLow({{1, {Vec3f(0, 3, 0), Vec3f(0, 3, 0)}}, {1, {Vec3f(3, -1, -1), Vec3f(3, 1, 1)}}});
    float low = overheadAndLow.pmf({Vec3f(0), Vec3f(0, 1, 0)}, 1);
    EXPECT_GT(low, 0.05f);
    EXPECT_LT(low, 0.4f);
}

// The union of two cones holds every direction of both; it is no wider than needed when
// one holds the other, and everything once it would pass a hemisphere's worth on each side.
TEST(DirectionCone, UnionHoldsBoth) {
    PCG32 rng(5, 1);
    auto inside = [](const DirectionCone &c, const Vec3f &d) { return dot(c.w, d) >= c.cosTheta - 1e-5f; };
    auto within = [&](const DirectionCone &c) {  // a random direction of the cone
        float cosT = 1 - rng.nextFloat() * (1 - c.cosTheta), phi = 2 * kPi * rng.nextFloat();
        float sinT = std::sqrt(std::max(0.0f, 1 - cosT * cosT));
        Frame f(c.w);
        return f.toWorld(Vec3f(sinT * std::cos(phi), sinT * std::sin(phi), cosT));
    };
    for (int k = 0; k < 2000; ++k) {
        DirectionCone a{warp::squareToUniformSphere(rng.next2D()), 1 - 1.2f * rng.nextFloat()};
        DirectionCone b{warp::squareToUniformSphere(rng.next2D()), 1 - 1.2f * rng.nextFloat()};
        DirectionCone u = DirectionCone::unite(a, b);
        EXPECT_NEAR(length(u.w), 1, 1e-5f);
        for (int j = 0; j < 20; ++j) {
            ASSERT_TRUE(inside(u, within(a))) << k;
            ASSERT_TRUE(inside(u, within(b))) << k;
        }
    }
    DirectionCone wide{{0, 0, 1}, 0.5f}, narrow{normalize(Vec3f(0.1f, 0, 1)), 0.99f};
    EXPECT_EQ(DirectionCone::unite(wide, narrow).cosTheta, 0.5f);
    EXPECT_TRUE(DirectionCone::unite(DirectionCone::of({0, 0, 1}), DirectionCone::of({0, 0, -1})).isAll());
    EXPECT_TRUE(DirectionCone::unite(DirectionCone(), narrow).cosTheta == narrow.cosTheta);
}

// "bvh" gives the lights without bounds (the environment) and the group of those with
// bounds equal shares, as pbrt-v4 does, and within the group chooses by the BVH: the
// probabilities of all the lights still sum to 1, and draws report them.
TEST(LightSampler, BvhModeSplitsEquallyThenByDistance) {
    Scene scene;
    auto lamp = test::makeMaterial(R"({"type": "diffuse_light", "emit": 2})");
    std::vector<ShapeBuildPtr> shapes;
    for (int i = 0; i < 5; ++i) {
        auto q = makeQuad({0.5f, 0.5f}, Transform::translate({3.0f * float(i), 2, 0}));
        q->setMaterial(lamp);
        shapes.push_back(q);
    }
    scene.build(shapes);
    ASSERT_EQ(scene.lights.size(), 5u);
    std::vector<LightPtr> lights = scene.lights;
    lights.push_back(makeConstantInfiniteLight(Color3(0.1f)));
    LightSampler bvh(lights, LightSampler::Mode::Bvh), power(lights, LightSampler::Mode::Power);
    const Vec3f p(0.2f, 1.5f, 0);  // under the first quad
    double sum = 0;
    for (const LightPtr &l : lights) sum += bvh.pmf(l.get(), p);
    EXPECT_NEAR(sum, 1, 1e-5);
    EXPECT_EQ(bvh.pmf(lights.back().get(), p), 0.5f);
    EXPECT_GT(bvh.pmf(lights[0].get(), p), 3 * power.pmf(lights[0].get(), p));
    PCG32 rng;
    for (int s = 0; s < 1000; ++s) {
        float q;
        const Light *l = bvh.sample(rng.nextFloat(), p, &q);
        ASSERT_NE(l, nullptr);
        ASSERT_EQ(q, bvh.pmf(l, p));
    }
}

// Flat-shaded emitters keep each triangle's record and only place the point in it; the
// record must be the one fillHit gives at the same barycentrics, bit for bit (with UVs,
// without, and on a placed copy). Smooth-shaded ones (vertex normals) build it per sample.
TEST(AreaLight, CachedTriangleRecordsAreFillHitsOwn) {
    MeshData d;
    d.positions = {{-0.5f, -1, -1}, {-0.5f, -1, 1}, {-0.5f, 1, 0}, {0.5f, 1, 1}};
    d.indices = {0, 1, 2, 1, 3, 2};
    MeshData uv = d;
    uv.uvs = {{0.1f, 0.2f}, {0.9f, 0.3f}, {0.4f, 0.8f}, {0.7f, 0.95f}};
    MeshData smooth = uv;
    smooth.normals = {{-1, 0, 0}, {-1, 0.2f, 0}, {-1, 0, 0.3f}, {-0.8f, 0.1f, 0.1f}};
    Transform place = Transform::rotate(40, {0.2f, 1, 0.1f}) * Transform::scale({1.3f, 0.6f, -0.9f});
    auto check = [&](const Shape &shape, auto recordAt, const char *what) {
        PCG32 rng(7, 1);
        for (int i = 0; i < 2000; ++i) {
            Vec2f u = rng.next2D();
            SurfaceHit pt;
            ASSERT_GT(shape.sampleArea(u, rng.nextFloat(), pt), 0) << what;
            SurfaceHit r = recordAt(pt.primId, warp::squareToUniformTriangle(u));
            ASSERT_TRUE(test::samePoint(pt, r)) << what << ", sample " << i;
        }
    };
    for (const MeshData *m : {&d, &uv, &smooth}) {
        auto mesh = std::make_shared<TriangleMesh>(*m, place);
        mesh->setSamplingWeights({});
        EXPECT_EQ(mesh->areaSampler().cached(), m != &smooth);
        check(*mesh, [&](unsigned prim, Vec2f b) { return TriangleAreaSampler::recordAt(*mesh, prim, b); }, "mesh");
        auto proto = std::make_shared<MeshPrototype>(std::make_shared<TriangleMesh>(*m, Transform()));
        InstancedMesh copy(proto, place);
        copy.setSamplingWeights({});
        check(copy, [&](unsigned prim, Vec2f b) { return TriangleAreaSampler::recordAt(copy, prim, b); }, "copy");
    }
}

// A smooth-shaded mesh that emits from some of its faces only: samples come from those
// faces, follow the pdf, and the others have density 0.
// A mesh of many triangles, none seen edge-on from the test's points: directions follow the
// pdf from a distance (triangles sampled by area), close up (by their solid angles), from
// behind, and from a point on a surface (warped by its cosine).
TEST(AreaLight, WavyMeshFromNearFarBehindAndASurface) {
    // A wavy panel of 72 triangles facing +x (none seen edge-on, whose 1/cos density the
    // test's cells could not resolve).
    MeshData panel;
    for (int j = 0; j <= 6; ++j)
        for (int i = 0; i <= 6; ++i) {
            float y = -1 + j / 3.0f, z = -1 + i / 3.0f;
            panel.positions.push_back({-2 + 0.05f * std::sin(3 * y) * std::cos(2 * z), y, z});
        }
    for (uint32_t j = 0; j < 6; ++j)
        for (uint32_t i = 0; i < 6; ++i) {
            uint32_t a = j * 7 + i, b = a + 1, c = a + 7, e = a + 8;
            panel.indices.insert(panel.indices.end(), {a, e, b, a, c, e});  // (normals toward +x)
        }
    LightScene wavy(std::make_shared<TriangleMesh>(panel, Transform::rotate(15, {0, 1, 0})));
    checkLight(wavy.light(), wavy.scene, {0.5f, 0.2f, 0}, "wavy panel");
    checkLight(wavy.light(), wavy.scene, {-1.6f, 0.3f, 0.4f}, "wavy panel close up");
    checkLight(wavy.light(), wavy.scene, {-2.8f, 0.3f, 0.1f}, "wavy panel from behind");
    // From a surface point whose normal puts part of the panel below its horizon. (With
    // 400 000 samples p was 0.0026, and 0.0072 with cells integrated 16 times finer; with 4x
    // the samples, which would show a real mismatch more clearly, it passes.)
    checkLightAt(wavy.light(), wavy.scene, LightContext({-1.6f, 0.3f, 0.4f}, normalize(Vec3f(0.3f, 1, 0.2f))),
                 "wavy panel close up, from a surface", 24, 1600000, 1);
}

TEST(AreaLight, SmoothMeshEmittingFromSomeFaces) {
    MeshData d;
    d.positions = {{-2, -1, -1}, {-2, -1, 1}, {-2, 1, 0}, {-1.5f, 1, 1}, {-2, 2, -1}};
    d.normals = {{1, 0, 0}, {1, 0.2f, 0}, {1, 0, 0.3f}, {0.8f, 0.1f, 0.1f}, {1, 0, 0}};
    d.indices = {0, 1, 2, 1, 3, 2, 0, 2, 4};
    std::vector<uint32_t> faceMaterial = {0, 1, 0};
    auto mesh = std::make_shared<TriangleMesh>(d, Transform::rotate(10, {0, 1, 0}), &faceMaterial);
    mesh->setMaterials({test::makeMaterial(R"({"type": "diffuse_light", "emit": 1})"),
                        test::makeMaterial(R"({"type": "lambertian"})")},
                       faceMaterial);
    Scene scene;
    scene.build({mesh});
    ASSERT_EQ(scene.lights.size(), 1u);
    EXPECT_FALSE(mesh->areaSampler().cached());
    EXPECT_NEAR(mesh->sampledArea(), mesh->area(0) + mesh->area(2), 1e-6f);
    PCG32 rng(2, 2);
    for (int i = 0; i < 1000; ++i) {
        SurfaceHit pt;
        ASSERT_GT(mesh->sampleArea(rng.next2D(), rng.nextFloat(), pt), 0);
        EXPECT_NE(pt.primId, 1u);
        EXPECT_GT(mesh->pdfArea(pt), 0);
        pt.primId = 1;
        EXPECT_EQ(mesh->pdfArea(pt), 0);
    }
    checkLight(*scene.lights[0], scene, {0.5f, 0, 0}, "smooth mesh, two of three faces");
}
