// Small fixed-size vectors: Vec2f, Vec3f (points, directions, normals) and Color3.
#pragma once
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>

namespace musa {

constexpr float kPi = 3.14159265358979323846f;
constexpr float kInvPi = 1.0f / kPi;
constexpr float kInv2Pi = 0.5f / kPi;
constexpr float kInv4Pi = 0.25f / kPi;

inline float radians(float deg) { return deg * (kPi / 180.0f); }
inline float degrees(float rad) { return rad * (180.0f / kPi); }
inline float sqr(float x) { return x * x; }
inline float safeSqrt(float x) { return std::sqrt(std::max(0.0f, x)); }
inline float clamp(float x, float lo, float hi) { return std::min(hi, std::max(lo, x)); }
inline float lerp(float t, float a, float b) { return (1 - t) * a + t * b; }
/// c ? a : b through bit masks: no branch for a choice that data decides at random (the
/// compiler turns a plain ?: into a jump, mispredicted half the time on such choices).
inline float selectBranchless(bool c, float a, float b) {
    uint32_t m = 0u - uint32_t(c);
    return std::bit_cast<float>((std::bit_cast<uint32_t>(a) & m) | (std::bit_cast<uint32_t>(b) & ~m));
}

struct Vec2f {
    float x = 0, y = 0;
    constexpr Vec2f() = default;
    constexpr Vec2f(float x_, float y_) : x(x_), y(y_) {}
    float operator[](int i) const { return i == 0 ? x : y; }
    float &operator[](int i) { return i == 0 ? x : y; }
    Vec2f operator+(Vec2f o) const { return {x + o.x, y + o.y}; }
    Vec2f operator-(Vec2f o) const { return {x - o.x, y - o.y}; }
    Vec2f operator*(float s) const { return {x * s, y * s}; }
};

struct Vec3f {
    float x = 0, y = 0, z = 0;
    constexpr Vec3f() = default;
    constexpr explicit Vec3f(float v) : x(v), y(v), z(v) {}
    constexpr Vec3f(float x_, float y_, float z_) : x(x_), y(y_), z(z_) {}
    float operator[](int i) const { return (&x)[i]; }
    float &operator[](int i) { return (&x)[i]; }
    Vec3f operator-() const { return {-x, -y, -z}; }
    Vec3f operator+(const Vec3f &o) const { return {x + o.x, y + o.y, z + o.z}; }
    Vec3f operator-(const Vec3f &o) const { return {x - o.x, y - o.y, z - o.z}; }
    Vec3f operator*(const Vec3f &o) const { return {x * o.x, y * o.y, z * o.z}; }
    Vec3f operator/(const Vec3f &o) const { return {x / o.x, y / o.y, z / o.z}; }
    Vec3f operator*(float s) const { return {x * s, y * s, z * s}; }
    Vec3f operator/(float s) const { float r = 1 / s; return {x * r, y * r, z * r}; }
    Vec3f &operator+=(const Vec3f &o) { x += o.x; y += o.y; z += o.z; return *this; }
    Vec3f &operator-=(const Vec3f &o) { x -= o.x; y -= o.y; z -= o.z; return *this; }
    Vec3f &operator*=(float s) { x *= s; y *= s; z *= s; return *this; }
    bool operator==(const Vec3f &o) const = default;
};
inline Vec3f operator*(float s, const Vec3f &v) { return v * s; }
inline float dot(const Vec3f &a, const Vec3f &b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
inline float absDot(const Vec3f &a, const Vec3f &b) { return std::abs(dot(a, b)); }
inline Vec3f cross(const Vec3f &a, const Vec3f &b) {
    return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
inline float lengthSquared(const Vec3f &v) { return dot(v, v); }
inline float length(const Vec3f &v) { return std::sqrt(dot(v, v)); }
inline Vec3f normalize(const Vec3f &v) { return v / length(v); }
inline Vec3f abs(const Vec3f &v) { return {std::abs(v.x), std::abs(v.y), std::abs(v.z)}; }
inline Vec3f min(const Vec3f &a, const Vec3f &b) {
    return {std::min(a.x, b.x), std::min(a.y, b.y), std::min(a.z, b.z)};
}
inline Vec3f max(const Vec3f &a, const Vec3f &b) {
    return {std::max(a.x, b.x), std::max(a.y, b.y), std::max(a.z, b.z)};
}
inline float maxComponent(const Vec3f &v) { return std::max(v.x, std::max(v.y, v.z)); }
inline Vec3f faceForward(const Vec3f &n, const Vec3f &v) { return dot(n, v) < 0 ? -n : n; }
/// Mirror reflection of w about n (both pointing away from the surface).
inline Vec3f reflect(const Vec3f &w, const Vec3f &n) { return 2 * dot(w, n) * n - w; }

/// Linear RGB radiance, reflectance or weight.
struct Color3 {
    float r = 0, g = 0, b = 0;
    constexpr Color3() = default;
    constexpr explicit Color3(float v) : r(v), g(v), b(v) {}
    constexpr Color3(float r_, float g_, float b_) : r(r_), g(g_), b(b_) {}
    float operator[](int i) const { return (&r)[i]; }
    float &operator[](int i) { return (&r)[i]; }
    Color3 operator+(const Color3 &o) const { return {r + o.r, g + o.g, b + o.b}; }
    Color3 operator-(const Color3 &o) const { return {r - o.r, g - o.g, b - o.b}; }
    Color3 operator*(const Color3 &o) const { return {r * o.r, g * o.g, b * o.b}; }
    Color3 operator/(const Color3 &o) const { return {r / o.r, g / o.g, b / o.b}; }
    Color3 operator*(float s) const { return {r * s, g * s, b * s}; }
    Color3 operator/(float s) const { float i = 1 / s; return {r * i, g * i, b * i}; }
    Color3 &operator+=(const Color3 &o) { r += o.r; g += o.g; b += o.b; return *this; }
    Color3 &operator*=(const Color3 &o) { r *= o.r; g *= o.g; b *= o.b; return *this; }
    Color3 &operator*=(float s) { r *= s; g *= s; b *= s; return *this; }
    bool operator==(const Color3 &o) const = default;
    bool isBlack() const { return r == 0 && g == 0 && b == 0; }
    bool isFinite() const { return std::isfinite(r) && std::isfinite(g) && std::isfinite(b); }
    float maxComponent() const { return std::max(r, std::max(g, b)); }
    float average() const { return (r + g + b) / 3; }
    /// Rec. 709 luminance (the weights darts uses for scalar textures).
    float luminance() const { return 0.212671f * r + 0.715160f * g + 0.072169f * b; }
};
inline Color3 operator*(float s, const Color3 &c) { return c * s; }
inline Color3 lerp(float t, const Color3 &a, const Color3 &b) { return a * (1 - t) + b * t; }

struct Ray {
    Vec3f o, d;
    float tmin = 0, tmax = INFINITY;
    Ray() = default;
    Ray(const Vec3f &o_, const Vec3f &d_, float tmin_ = 0, float tmax_ = INFINITY)
        : o(o_), d(d_), tmin(tmin_), tmax(tmax_) {}
    Vec3f operator()(float t) const { return o + d * t; }
};

}  // namespace musa
