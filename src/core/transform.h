// Affine transforms as 4x4 matrices with their inverse kept alongside.
#pragma once
#include <array>
#include <optional>
#include "core/float_error.h"
#include "core/vector.h"

namespace musa {

struct Mat4 {
    std::array<std::array<float, 4>, 4> m{};  // row-major: m[row][col]
    static Mat4 identity();
    Mat4 operator*(const Mat4 &o) const;
    Mat4 transposed() const;
    /// Inverse, or nothing when the matrix is singular (or not finite).
    std::optional<Mat4> inverse() const;
    bool operator==(const Mat4 &o) const = default;
};

class Transform {
public:
    Transform() : m_(Mat4::identity()), inv_(Mat4::identity()) {}
    Transform(const Mat4 &m, const Mat4 &inv) : m_(m), inv_(inv) {}
    /// Throws std::invalid_argument if m is singular.
    static Transform fromMatrix(const Mat4 &m);
    static Transform translate(const Vec3f &t);
    static Transform scale(const Vec3f &s);
    /// Rotation by angle degrees about axis (right-handed).
    static Transform rotate(float angleDeg, const Vec3f &axis);
    /// Camera-style frame: origin `from`, local -z looking toward `at`.
    static Transform lookAt(const Vec3f &from, const Vec3f &at, const Vec3f &up);

    const Mat4 &matrix() const { return m_; }
    const Mat4 &inverseMatrix() const { return inv_; }
    Transform inverse() const { return {inv_, m_}; }
    /// (a * b) applies b first, then a.
    Transform operator*(const Transform &b) const { return {m_ * b.m_, b.inv_ * inv_}; }
    bool isIdentity() const { return m_ == Mat4::identity(); }

    // Inline: they run several times per path vertex (instances, the environment map).
    Vec3f point(const Vec3f &p) const {
        const auto &a = m_.m;
        Vec3f r(a[0][0] * p.x + a[0][1] * p.y + a[0][2] * p.z + a[0][3],
                a[1][0] * p.x + a[1][1] * p.y + a[1][2] * p.z + a[1][3],
                a[2][0] * p.x + a[2][1] * p.y + a[2][2] * p.z + a[2][3]);
        float w = a[3][0] * p.x + a[3][1] * p.y + a[3][2] * p.z + a[3][3];
        return w == 1 ? r : r / w;
    }
    Vec3f vector(const Vec3f &v) const {
        const auto &a = m_.m;
        return {a[0][0] * v.x + a[0][1] * v.y + a[0][2] * v.z, a[1][0] * v.x + a[1][1] * v.y + a[1][2] * v.z,
                a[2][0] * v.x + a[2][1] * v.y + a[2][2] * v.z};
    }
    /// Transforms a normal with the inverse transpose (not normalised).
    Vec3f normal(const Vec3f &n) const {
        const auto &a = inv_.m;  // (M^-1)^T n
        return {a[0][0] * n.x + a[1][0] * n.y + a[2][0] * n.z, a[0][1] * n.x + a[1][1] * n.y + a[2][1] * n.z,
                a[0][2] * n.x + a[1][2] * n.y + a[2][2] * n.z};
    }
    /// A bound on the absolute error of point(p) (affine transforms), given a bound pErr
    /// on the error already in p (pbrt-v4's Transform::operator() with error).
    Vec3f pointError(const Vec3f &p, const Vec3f &pErr = Vec3f(0)) const {
        const auto &a = m_.m;
        Vec3f e;
        for (int r = 0; r < 3; ++r)
            e[r] = gamma(3) * (std::abs(a[r][0] * p.x) + std::abs(a[r][1] * p.y) + std::abs(a[r][2] * p.z) +
                               std::abs(a[r][3])) +
                   (gamma(3) + 1) * (std::abs(a[r][0]) * pErr.x + std::abs(a[r][1]) * pErr.y + std::abs(a[r][2]) * pErr.z);
        return e;
    }
    Ray ray(const Ray &r) const { return Ray(point(r.o), vector(r.d), r.tmin, r.tmax); }

private:
    Mat4 m_, inv_;
};

}  // namespace musa
