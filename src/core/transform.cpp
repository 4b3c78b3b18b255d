#include "core/transform.h"
#include <cmath>
#include <stdexcept>

namespace musa {

Mat4 Mat4::identity() {
    Mat4 r;
    for (int i = 0; i < 4; ++i) r.m[i][i] = 1;
    return r;
}

Mat4 Mat4::operator*(const Mat4 &o) const {
    Mat4 r;
    for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j) {
            double s = 0;
            for (int k = 0; k < 4; ++k) s += double(m[i][k]) * o.m[k][j];
            r.m[i][j] = float(s);
        }
    return r;
}

Mat4 Mat4::transposed() const {
    Mat4 r;
    for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j) r.m[i][j] = m[j][i];
    return r;
}

std::optional<Mat4> Mat4::inverse() const {
    // Gauss-Jordan elimination with partial pivoting, in double precision.
    double a[4][8];
    for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j) {
            if (!std::isfinite(m[i][j])) return std::nullopt;
            a[i][j] = m[i][j];
            a[i][j + 4] = (i == j) ? 1.0 : 0.0;
        }
    double scale = 0;
    for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j) scale = std::max(scale, std::abs(a[i][j]));
    if (scale == 0) return std::nullopt;
    for (int c = 0; c < 4; ++c) {
        int piv = c;
        for (int r = c + 1; r < 4; ++r)
            if (std::abs(a[r][c]) > std::abs(a[piv][c])) piv = r;
        if (std::abs(a[piv][c]) < 1e-12 * scale) return std::nullopt;
        if (piv != c)
            for (int j = 0; j < 8; ++j) std::swap(a[c][j], a[piv][j]);
        double inv = 1.0 / a[c][c];
        for (int j = 0; j < 8; ++j) a[c][j] *= inv;
        for (int r = 0; r < 4; ++r) {
            if (r == c) continue;
            double f = a[r][c];
            if (f == 0) continue;
            for (int j = 0; j < 8; ++j) a[r][j] -= f * a[c][j];
        }
    }
    Mat4 r;
    for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j) r.m[i][j] = float(a[i][j + 4]);
    return r;
}

Transform Transform::fromMatrix(const Mat4 &m) {
    auto inv = m.inverse();
    if (!inv) throw std::invalid_argument("matrix is singular");
    return {m, *inv};
}

Transform Transform::translate(const Vec3f &t) {
    Mat4 m = Mat4::identity(), inv = Mat4::identity();
    for (int i = 0; i < 3; ++i) {
        m.m[i][3] = t[i];
        inv.m[i][3] = -t[i];
    }
    return {m, inv};
}

Transform Transform::scale(const Vec3f &s) {
    if (s.x == 0 || s.y == 0 || s.z == 0) throw std::invalid_argument("scale by zero");
    Mat4 m = Mat4::identity(), inv = Mat4::identity();
    for (int i = 0; i < 3; ++i) {
        m.m[i][i] = s[i];
        inv.m[i][i] = 1 / s[i];
    }
    return {m, inv};
}

Transform Transform::rotate(float angleDeg, const Vec3f &axisIn) {
    float len = length(axisIn);
    if (!(len > 0)) throw std::invalid_argument("rotation axis has zero length");
    Vec3f a = axisIn / len;
    double th = double(angleDeg) * M_PI / 180.0;
    double s = std::sin(th), c = std::cos(th);
    Mat4 m = Mat4::identity();
    m.m[0][0] = float(a.x * a.x + (1 - a.x * a.x) * c);
    m.m[0][1] = float(a.x * a.y * (1 - c) - a.z * s);
    m.m[0][2] = float(a.x * a.z * (1 - c) + a.y * s);
    m.m[1][0] = float(a.x * a.y * (1 - c) + a.z * s);
    m.m[1][1] = float(a.y * a.y + (1 - a.y * a.y) * c);
    m.m[1][2] = float(a.y * a.z * (1 - c) - a.x * s);
    m.m[2][0] = float(a.x * a.z * (1 - c) - a.y * s);
    m.m[2][1] = float(a.y * a.z * (1 - c) + a.x * s);
    m.m[2][2] = float(a.z * a.z + (1 - a.z * a.z) * c);
    return {m, m.transposed()};
}

Transform Transform::lookAt(const Vec3f &from, const Vec3f &at, const Vec3f &up) {
    Vec3f dir = from - at;
    if (!(length(dir) > 0)) throw std::invalid_argument("look-at 'from' and 'at' coincide");
    Vec3f z = normalize(dir);
    Vec3f xr = cross(up, z);
    if (!(length(xr) > 1e-8f)) throw std::invalid_argument("look-at 'up' is parallel to the view direction");
    Vec3f x = normalize(xr);
    Vec3f y = cross(z, x);
    Mat4 m = Mat4::identity();
    for (int i = 0; i < 3; ++i) {
        m.m[i][0] = x[i];
        m.m[i][1] = y[i];
        m.m[i][2] = z[i];
        m.m[i][3] = from[i];
    }
    return fromMatrix(m);
}

}  // namespace musa
