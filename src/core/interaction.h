// What a ray hit: the local differential geometry every material and texture reads.
#pragma once
#include <cstdint>
#include "core/float_error.h"
#include "core/frame.h"
#include "core/vector.h"

namespace musa {

class Shape;
class Material;
class VertexAttributes;

struct SurfaceHit {
    float t = INFINITY;
    Vec3f p;           ///< world position
    Vec3f pError;      ///< bound on the absolute rounding error of p, per axis (core/float_error.h)
    Vec3f ng;          ///< unit geometric normal (shape orientation, not flipped toward the ray)
    Vec3f ns;          ///< unit shading normal (interpolated / mapped), same side as ng
    Vec2f uv;          ///< surface parameterisation
    Vec3f dpdu, dpdv;  ///< tangents: dp/du and dp/dv in world space
    Vec3f toViewer;    ///< unit direction back along the incoming ray
    Frame shading;     ///< shading frame around ns
    const Shape *shape = nullptr;
    const Material *material = nullptr;
    const VertexAttributes *attributes = nullptr;  ///< the surface's vertex colours, if it has any
    uint32_t primId = 0;
    /// Set by the path tracers with "regularize" after a non-specular bounce: microfacet
    /// materials then widen near-specular lobes (Microfacet::regularized).
    bool regularize = false;
};

/// The origin of a ray leaving the surface at h toward the side `dir` goes: p moved along
/// the geometric normal just past its error bound (pbrt-v4's OffsetRayOrigin). The ray
/// cannot hit the surface it leaves, yet starts as close to it as the floats allow, so
/// geometry touching the surface (a box resting on a floor, a sphere against a wall) is not
/// skipped. (pbrt-v4 rounds the sum away from p; here the offset also covers the sum's own
/// rounding, at most half a spacing of each coordinate, which needs no branches.)
inline Vec3f offsetRayOrigin(const SurfaceHit &h, const Vec3f &dir) {
    Vec3f an = abs(h.ng);
    float d = dot(an, h.pError) + 2 * kMachineEpsilon * dot(an, abs(h.p));
    return h.p + h.ng * (dot(dir, h.ng) < 0 ? -d : d);
}

inline Ray spawnRay(const SurfaceHit &h, const Vec3f &dir) {
    return Ray(offsetRayOrigin(h, dir), dir, 0, INFINITY);
}

/// The ray continuing in direction `dir` past a surface it crosses unchanged (a medium
/// boundary, a transparent surface), from just beyond the crossing.
inline Ray continueRay(const SurfaceHit &h, const Vec3f &dir) { return spawnRay(h, dir); }

/// Ray from a surface toward a point, stopping just short of it.
inline Ray spawnRayTo(const SurfaceHit &h, const Vec3f &target) {
    Vec3f o = offsetRayOrigin(h, target - h.p);
    Vec3f d = target - o;
    return Ray(o, d, 0, 1 - 1e-4f);
}

}  // namespace musa
