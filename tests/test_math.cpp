#include <gtest/gtest.h>
#include "core/frame.h"
#include "core/rng.h"
#include "core/transform.h"
#include "core/trig.h"
#include "tests/helpers.h"
#include "tests/stats.h"

using namespace musa;

using test::expectNear;

TEST(Transform, InverseUndoesComposite) {
    Transform t = Transform::translate({1, 2, 3}) * Transform::rotate(37, {1, 2, -1}) * Transform::scale({2, 0.5f, 3});
    Vec3f p(0.3f, -1.2f, 4.0f);
    expectNear(t.inverse().point(t.point(p)), p, 1e-5f);
    auto inv = t.matrix().inverse();
    ASSERT_TRUE(inv.has_value());
    Mat4 id = t.matrix() * *inv;
    for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j) EXPECT_NEAR(id.m[i][j], i == j ? 1 : 0, 1e-5f);
}

TEST(Transform, SingularMatrixHasNoInverse) {
    Mat4 m = Mat4::identity();
    m.m[2][2] = 0;
    EXPECT_FALSE(m.inverse().has_value());
    EXPECT_THROW(Transform::fromMatrix(m), std::invalid_argument);
}

TEST(Transform, NormalsStayPerpendicularUnderNonUniformScale) {
    Transform t = Transform::rotate(30, {0, 0, 1}) * Transform::scale({4, 1, 1});
    // Surface with tangent (1,1,0) and normal (1,-1,0).
    Vec3f tangent(1, 1, 0), n(1, -1, 0);
    Vec3f tw = t.vector(tangent), nw = t.normal(n);
    EXPECT_NEAR(dot(tw, nw), 0, 1e-5f);
    EXPECT_GT(length(nw), 0);
}

TEST(Transform, RotationIsRightHanded) {
    expectNear(Transform::rotate(90, {0, 0, 1}).vector({1, 0, 0}), {0, 1, 0});
    expectNear(Transform::rotate(90, {1, 0, 0}).vector({0, 1, 0}), {0, 0, 1});
    expectNear(Transform::rotate(90, {0, 1, 0}).vector({0, 0, 1}), {1, 0, 0});
    // Arbitrary axis: the axis itself is fixed, length is kept.
    Vec3f axis = normalize(Vec3f(1, 2, 3));
    Transform r = Transform::rotate(71, axis);
    expectNear(r.vector(axis), axis);
    EXPECT_NEAR(length(r.vector({0.3f, -2, 1})), length(Vec3f(0.3f, -2, 1)), 1e-5f);
}

TEST(Transform, LookAtMatchesDartsConvention) {
    Transform t = Transform::lookAt({0, 0, 5}, {0, 0, 0}, {0, 1, 0});
    expectNear(t.point({0, 0, 0}), {0, 0, 5});
    expectNear(t.vector({0, 0, -1}), {0, 0, -1});  // looks down -z toward the target
    expectNear(t.vector({1, 0, 0}), {1, 0, 0});
    EXPECT_THROW(Transform::lookAt({0, 1, 0}, {0, 0, 0}, {0, 1, 0}), std::invalid_argument);
}

TEST(Select, BranchlessSelectKeepsEveryBit) {
    const float values[] = {0.0f, -0.0f, 1.5f, -3e-39f, INFINITY, -INFINITY, NAN, 0x1.fffffep127f};
    for (float a : values)
        for (float b : values) {
            EXPECT_EQ(std::bit_cast<uint32_t>(selectBranchless(true, a, b)), std::bit_cast<uint32_t>(a));
            EXPECT_EQ(std::bit_cast<uint32_t>(selectBranchless(false, a, b)), std::bit_cast<uint32_t>(b));
        }
}

TEST(Frame, IsOrthonormalAndRoundTrips) {
    PCG32 rng(3, 4);
    for (int i = 0; i < 1000; ++i) {
        Vec3f n = normalize(Vec3f(rng.nextFloat() - 0.5f, rng.nextFloat() - 0.5f, rng.nextFloat() - 0.5f));
        Frame f(n);
        EXPECT_NEAR(dot(f.s, f.t), 0, 1e-5f);
        EXPECT_NEAR(dot(f.s, f.n), 0, 1e-5f);
        EXPECT_NEAR(length(f.s), 1, 1e-5f);
        expectNear(cross(f.s, f.t), f.n, 1e-4f);
        Vec3f v(0.2f, -0.7f, 0.4f);
        expectNear(f.toWorld(f.toLocal(v)), v, 1e-5f);
        Frame g = f.flipped();
        expectNear(cross(g.s, g.t), g.n, 1e-4f);
    }
}

TEST(Stats, Chi2PValueMatchesKnownValues) {
    // Reference values of the chi-square survival function.
    EXPECT_NEAR(test::chi2PValue(3.841, 1), 0.05, 1e-3);
    EXPECT_NEAR(test::chi2PValue(18.307, 10), 0.05, 1e-3);
    EXPECT_NEAR(test::chi2PValue(124.342, 100), 0.05, 1e-3);
}

TEST(PCG32, IsUniformAndDeterministic) {
    PCG32 a(42, 54), b(42, 54);
    double sum = 0;
    for (int i = 0; i < 100000; ++i) {
        float x = a.nextFloat();
        EXPECT_EQ(x, b.nextFloat());
        ASSERT_GE(x, 0);
        ASSERT_LT(x, 1);
        sum += x;
    }
    EXPECT_NEAR(sum / 100000, 0.5, 0.005);  // 5.5 standard errors
}

namespace {
/// |got - ref| in units of the float spacing at ref.
double ulps(float got, double ref) {
    float r = float(std::abs(ref));
    double spacing = double(std::nextafter(r, INFINITY)) - double(r);
    return std::abs(double(got) - ref) / spacing;
}
}  // namespace

// The polynomial atan2 and acos stay within 3 and 2 ulps of the exact values (measured
// worst: 2.7 and 1.3) over random arguments of every sign and scale, and keep
// std::atan2's special values.
TEST(Trig, PolynomialAtan2AndAcosAreAccurate) {
    PCG32 rng(9, 4);
    double worstAtan = 0, worstAcos = 0;
    for (int i = 0; i < 2000000; ++i) {
        float y = 2 * rng.nextFloat() - 1, x = 2 * rng.nextFloat() - 1;
        if (i % 3 == 0) y *= 1e-4f;  // near the axes
        if (i % 5 == 0) x *= 1e-5f;
        if (i % 7 == 0) y = x * (2.414213562373095f + (rng.nextFloat() - 0.5f) * 1e-4f);  // at the reductions' seams
        if (i % 11 == 0) y = x * (0.4142135623730950f + (rng.nextFloat() - 0.5f) * 1e-4f);
        worstAtan = std::max(worstAtan, ulps(atan2Poly(y, x), std::atan2(double(y), double(x))));
        float c = 2 * rng.nextFloat() - 1;
        if (i % 4 == 0) c = std::copysign(1 - rng.nextFloat() * 1e-4f, c);  // near +-1
        if (i % 6 == 0) c = std::copysign(0.5f + (rng.nextFloat() - 0.5f) * 1e-4f, c);  // at the seam
        worstAcos = std::max(worstAcos, ulps(acosPoly(c), std::acos(double(c))));
    }
    EXPECT_LT(worstAtan, 3.0);
    EXPECT_LT(worstAcos, 2.0);
    for (float y : {0.0f, -0.0f, 1.0f, -1.0f, 3.0f})
        for (float x : {0.0f, -0.0f, 1.0f, -1.0f, 0.5f}) {
            float ref = std::atan2(y, x);
            EXPECT_NEAR(atan2Poly(y, x), ref, 3e-7f) << y << ", " << x;
            EXPECT_EQ(std::signbit(atan2Poly(y, x)), std::signbit(ref)) << y << ", " << x;
        }
    EXPECT_EQ(acosPoly(1), 0.0f);
    EXPECT_NEAR(acosPoly(-1), kPi, 3e-7f);
    EXPECT_NEAR(acosPoly(0), 0.5f * kPi, 1e-7f);
    EXPECT_EQ(acosPoly(1.5f), 0.0f);  // clamped
    EXPECT_NEAR(acosPoly(-7), kPi, 3e-7f);
}

// The small-angle sine and cosine stay within 2 ulps of the exact values (measured worst:
// 0.8 and 1.0) over the concentric disk's angles, |x| <= pi/4 (both ends and tiny angles
// included), and keep sin(0) = 0 and cos(0) = 1.
TEST(Trig, SmallAngleSinCosIsAccurate) {
    PCG32 rng(5, 2);
    double worstSin = 0, worstCos = 0;
    for (int i = 0; i < 2000000; ++i) {
        float x = (2 * rng.nextFloat() - 1) * (kPi / 4);
        if (i % 3 == 0) x *= 1e-4f;
        if (i == 1) x = kPi / 4;
        if (i == 2) x = -kPi / 4;
        float s, c;
        sinCosSmall(x, s, c);
        worstSin = std::max(worstSin, ulps(s, std::sin(double(x))));
        worstCos = std::max(worstCos, ulps(c, std::cos(double(x))));
    }
    EXPECT_LT(worstSin, 2.0);
    EXPECT_LT(worstCos, 2.0);
    float s, c;
    sinCosSmall(0, s, c);
    EXPECT_EQ(s, 0.0f);
    EXPECT_EQ(c, 1.0f);
}

// sin(2 pi t) and cos(2 pi t) from turns: within 3 ulps of the exact values (measured
// worst: 1.9) over several turns of either sign, tiny t, and t near the quarter turns where the reduction switches
// quadrant (where the sine or cosine is near 0, so only an exact reduction keeps them
// accurate); exact at the quarter turns themselves.
TEST(Trig, SinCosOfTurnsIsAccurate) {
    PCG32 rng(7, 3);
    double worst = 0;
    for (int i = 0; i < 2000000; ++i) {
        float t = (2 * rng.nextFloat() - 1) * 3;
        if (i % 3 == 0) t = rng.nextFloat();
        if (i % 5 == 0) t *= 1e-5f;
        if (i % 7 == 0) t = 0.25f * float(int(rng.nextFloat() * 9)) + (rng.nextFloat() - 0.5f) * 1e-4f;
        if (t == 0.25f * std::nearbyint(4 * t)) continue;  // exact zeros: checked below
        float s, c;
        sinCos2Pi(t, s, c);
        // (In long double: a double 2 pi t misses the zeros by 1e-16, a float's spacing there.)
        long double a = 2 * 3.14159265358979323846264338327950288L * static_cast<long double>(t);
        worst = std::max({worst, ulps(s, double(sinl(a))), ulps(c, double(cosl(a)))});
    }
    EXPECT_LT(worst, 3.0);
    float s, c;
    for (int k = -4; k <= 4; ++k) {
        sinCos2Pi(0.25f * float(k), s, c);
        int q = ((k % 4) + 4) % 4;
        EXPECT_EQ(s, q == 1 ? 1.0f : q == 3 ? -1.0f : 0.0f) << k;
        EXPECT_EQ(c, q == 0 ? 1.0f : q == 2 ? -1.0f : 0.0f) << k;
    }
}
