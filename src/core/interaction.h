// What a ray hit: the local differential geometry every material and texture reads.
#pragma once
#include <cstdint>
#include "core/frame.h"
#include "core/vector.h"

namespace musa {

class Shape;
class Material;

struct SurfaceHit {
    float t = INFINITY;
    Vec3f p;           ///< world position
    Vec3f ng;          ///< unit geometric normal (shape orientation, not flipped toward the ray)
    Vec3f ns;          ///< unit shading normal (interpolated / mapped), same side as ng
    Vec2f uv;          ///< surface parameterisation
    Vec3f dpdu, dpdv;  ///< tangents: dp/du and dp/dv in world space
    Vec3f toViewer;    ///< unit direction back along the incoming ray
    Frame shading;     ///< shading frame around ns
    const Shape *shape = nullptr;
    const Material *material = nullptr;
    uint32_t primId = 0;
    /// Set by the path tracers with "regularize" after a non-specular bounce: microfacet
    /// materials then widen near-specular lobes (Microfacet::regularized).
    bool regularize = false;
};

/// Offset ray origin off a surface to avoid re-hitting it, toward the side `dir` leaves.
inline Vec3f offsetRayOrigin(const SurfaceHit &h, const Vec3f &dir) {
    float eps = 1e-4f * (1 + maxComponent(abs(h.p)));
    return h.p + h.ng * (dot(dir, h.ng) > 0 ? eps : -eps);
}

inline Ray spawnRay(const SurfaceHit &h, const Vec3f &dir) {
    return Ray(offsetRayOrigin(h, dir), dir, 0, INFINITY);
}

/// The ray continuing in direction `dir` past a surface it crosses unchanged (a medium
/// boundary, a transparent surface), started just beyond the hit point.
inline Ray continueRay(const SurfaceHit &h, const Vec3f &dir) {
    return Ray(h.p, dir, 1e-4f * (1 + maxComponent(abs(h.p))), INFINITY);
}

/// Ray from a surface toward a point, stopping just short of it.
inline Ray spawnRayTo(const SurfaceHit &h, const Vec3f &target) {
    Vec3f o = offsetRayOrigin(h, target - h.p);
    Vec3f d = target - o;
    return Ray(o, d, 0, 1 - 1e-4f);
}

}  // namespace musa
