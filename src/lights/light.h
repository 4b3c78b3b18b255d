// Lights: what next-event estimation samples. Emissive surfaces (area lights) and
// infinite lights (environment map, constant background) share this interface, so
// every light-sampling integrator treats them alike.
#pragma once
#include <memory>
#include "core/bounds.h"
#include "core/direction_cone.h"
#include "core/interaction.h"
#include "core/vector.h"
#include "core/light_context.h"

namespace musa {

class Shape;

struct LightSample {
    Vec3f wi;          ///< unit direction from the reference point toward the light
    Color3 L;          ///< radiance arriving along -wi (before visibility)
    float pdf = 0;     ///< solid-angle density of wi (of the light choice excluded)
    float dist = INFINITY;  ///< distance to the sampled point (infinite lights: INFINITY)
    Vec3f p;           ///< sampled point (area lights)
    bool delta = false;
};

/// World-space bounds of an emitter (a single point for a point light), and the cone of
/// its surface normals: it emits within 90 degrees of them (on both sides if twoSided), or,
/// with cosEmission 1, only within the cone itself (a spot light's).
struct LightBounds {
    Bounds3 box;
    DirectionCone normals = DirectionCone::all();
    bool twoSided = false;
    float cosEmission = 0;  // cosine of the spread of emission about each normal
};

class Light {
public:
    virtual ~Light() = default;
    /// Samples a direction toward the light from the point `at` (a LightContext: the point,
    /// and on a surface its normal, which lights may use to aim their samples; a bare point
    /// converts to one). False if nothing can be sampled.
    virtual bool sample(const LightContext &at, Vec2f u, float uc, LightSample &s) const = 0;
    /// Solid-angle density with which sample(at) picks the light point `onLight` (area
    /// lights) or direction `wi` (infinite lights).
    virtual float pdf(const LightContext &at, const Vec3f &wi, const SurfaceHit *onLight) const = 0;
    /// Estimated emitted power (luminance), for choosing among lights.
    virtual float power() const = 0;
    virtual bool isInfinite() const { return false; }
    /// Whether any BSDF or phase-function sample finds this light at least as well as
    /// sampling it would (a uniform background: light samples spread over the whole
    /// sphere, where the scattering sample follows what it scatters), so that light
    /// sampling combined with them by MIS may leave it out.
    virtual bool foundAsWellByScattering() const { return false; }
    /// A point or direction with no extent: BSDF sampling can never hit it.
    virtual bool isDelta() const { return false; }
    /// A point the light's emission comes from or concentrates around (a point light's
    /// position, the centre of an emitting shape's bounds), toward which distances in
    /// media are sampled (equiangular sampling). False for lights without one (infinite).
    virtual bool position(Vec3f & /*p*/) const { return false; }
    /// Where the light emits from, and toward where, for the BVH light sampler; false for
    /// lights without bounds (infinite and directional ones). By default a point at
    /// position() that emits every way.
    virtual bool bounds(LightBounds &b) const {
        Vec3f p;
        if (!position(p)) return false;
        b.box = Bounds3();
        b.box.expand(p);
        b.normals = DirectionCone::all();
        return true;
    }
    /// Radiance arriving along a ray that escapes the scene in direction `dir` (infinite lights).
    virtual Color3 Le(const Vec3f &) const { return Color3(0); }
    /// Le(dir) and, unless `pdfOut` is null, pdf(from, dir) (the MIS weight of an escaped
    /// ray needs both); lights that can share the work of the two override it.
    virtual Color3 LeAndPdf(const Vec3f &dir, const LightContext &from, float *pdfOut) const {
        Color3 c = Le(dir);
        if (pdfOut) *pdfOut = c.isBlack() ? 0 : pdf(from, dir, nullptr);
        return c;
    }
    /// Called once the scene bounds are known (infinite lights use the radius).
    virtual void preprocess(const Vec3f & /*centre*/, float /*radius*/) {}
};

using LightPtr = std::shared_ptr<Light>;

/// An emissive shape as a light.
LightPtr makeAreaLight(const Shape *shape);
/// A constant radiance from every direction (the colour background); uniform sampling.
LightPtr makeConstantInfiniteLight(Color3 radiance);

}  // namespace musa
