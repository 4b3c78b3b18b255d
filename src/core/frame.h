// Orthonormal frame: converts between world space and a local space whose z is the normal.
#pragma once
#include "core/vector.h"

namespace musa {

/// Builds two unit vectors orthogonal to the unit vector n (Duff et al. 2017).
inline void coordinateSystem(const Vec3f &n, Vec3f &s, Vec3f &t) {
    float sign = std::copysign(1.0f, n.z);
    float a = -1.0f / (sign + n.z);
    float b = n.x * n.y * a;
    s = Vec3f(1 + sign * n.x * n.x * a, sign * b, -sign * n.x);
    t = Vec3f(b, sign + n.y * n.y * a, -n.y);
}

struct Frame {
    Vec3f s{1, 0, 0}, t{0, 1, 0}, n{0, 0, 1};
    Frame() = default;
    explicit Frame(const Vec3f &normal) : n(normal) { coordinateSystem(n, s, t); }
    /// Frame with normal n whose s axis follows the tangent dpdu as closely as possible.
    Frame(const Vec3f &normal, const Vec3f &tangent) : n(normal) {
        Vec3f ts = tangent - n * dot(n, tangent);
        float l = length(ts);
        if (!(l > 1e-8f)) { coordinateSystem(n, s, t); return; }
        s = ts / l;
        t = cross(n, s);
    }
    /// The same frame seen from the other side (n and t negated, still right-handed).
    Frame flipped() const {
        Frame f = *this;
        f.n = -n;
        f.t = -t;
        return f;
    }
    Vec3f toLocal(const Vec3f &v) const { return {dot(v, s), dot(v, t), dot(v, n)}; }
    Vec3f toWorld(const Vec3f &v) const { return s * v.x + t * v.y + n * v.z; }
};

inline float cosTheta(const Vec3f &w) { return w.z; }
inline float absCosTheta(const Vec3f &w) { return std::abs(w.z); }
inline bool sameHemisphere(const Vec3f &a, const Vec3f &b) { return a.z * b.z > 0; }

}  // namespace musa
