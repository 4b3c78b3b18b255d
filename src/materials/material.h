// Materials: how a surface scatters light (its BSDF) and whether it emits.
//
// Conventions (as in Mitsuba's bsdf.h): every direction is in the local shading frame
// (z = shading normal) and points away from the surface; wo toward the viewer, wi toward
// the light. eval() returns the BSDF value times |cos(theta_i)| (cosine included);
// pdf() is a solid-angle density; sample() returns weight = eval / pdf, or the delta
// lobe's weight when the sampled lobe is specular.
#pragma once
#include <memory>
#include "core/interaction.h"
#include "core/vector.h"

namespace musa {

struct BSDFSample {
    Vec3f wi;
    Color3 weight;      ///< f * |cos| / pdf
    float pdf = 0;      ///< solid-angle density (of the delta lobe's selection if delta)
    bool delta = false; ///< sampled from a specular (Dirac) lobe
};

class Material {
public:
    virtual ~Material() = default;

    /// Samples wi given wo; u and uc are uniform numbers. False if the path ends (absorbed).
    virtual bool sample(const SurfaceHit &hit, const Vec3f &wo, Vec2f u, float uc, BSDFSample &s) const = 0;
    /// BSDF * |cos(theta_i)| for the non-specular lobes.
    virtual Color3 eval(const SurfaceHit &hit, const Vec3f &wo, const Vec3f &wi) const = 0;
    /// Density with which sample() produces wi through its non-specular lobes.
    virtual float pdf(const SurfaceHit &hit, const Vec3f &wo, const Vec3f &wi) const = 0;

    /// Radiance emitted toward wo (local frame).
    virtual Color3 emitted(const SurfaceHit &, const Vec3f &) const { return Color3(0); }
    virtual bool isEmissive() const { return false; }
    /// Average emitted radiance, summed over the sides that emit (for estimating a
    /// light's power: a two-sided emitter has twice that of one side).
    virtual Color3 emittedAverage() const { return Color3(0); }
    /// True when every lobe is a Dirac delta (light sampling is useless there).
    virtual bool isDeltaOnly() const { return false; }
    /// A pass-through surface (a medium boundary, or darts' `transparent`): rays go straight
    /// on, their medium changes if the surface separates media, and they are multiplied by
    /// transparency().
    virtual bool isInterface() const { return false; }
    /// What a ray crossing a pass-through surface is multiplied by (1 for a bare boundary).
    virtual Color3 transparency(const SurfaceHit &) const { return Color3(1); }
    /// Changes the shading frame of a hit before shading (normal and bump mapping).
    virtual void adjustShading(SurfaceHit &) const {}
    /// Reflects the same from both sides: the integrator flips the frame toward wo.
    /// False for materials that tell inside from outside (glass, lights).
    virtual bool twoSided() const { return true; }
};

using MaterialPtr = std::shared_ptr<const Material>;

/// Turns the shading frame of a hit on a two-sided material toward the viewer, so its
/// back face shades as its front (what every walk does before shading a hit).
inline void faceViewer(const Material &m, SurfaceHit &h) {
    if (m.twoSided() && dot(h.toViewer, h.ns) < 0) h.shading = h.shading.flipped();
}

/// A material whose every lobe is a Dirac delta (mirrors, smooth glass): nothing to
/// evaluate or to find by density, only sample() to write.
class DeltaMaterial : public Material {
public:
    Color3 eval(const SurfaceHit &, const Vec3f &, const Vec3f &) const override { return Color3(0); }
    float pdf(const SurfaceHit &, const Vec3f &, const Vec3f &) const override { return 0; }
    bool isDeltaOnly() const override { return true; }
};

/// A material that shades with a nested one, forwarding everything (normal and bump
/// mapping, two sided); subclasses change what they are for.
class MaterialWrapper : public Material {
public:
    explicit MaterialWrapper(MaterialPtr nested) : nested_(std::move(nested)) {}
    bool sample(const SurfaceHit &h, const Vec3f &wo, Vec2f u, float uc, BSDFSample &s) const override {
        return nested_->sample(h, wo, u, uc, s);
    }
    Color3 eval(const SurfaceHit &h, const Vec3f &wo, const Vec3f &wi) const override { return nested_->eval(h, wo, wi); }
    float pdf(const SurfaceHit &h, const Vec3f &wo, const Vec3f &wi) const override { return nested_->pdf(h, wo, wi); }
    Color3 emitted(const SurfaceHit &h, const Vec3f &wo) const override { return nested_->emitted(h, wo); }
    bool isEmissive() const override { return nested_->isEmissive(); }
    Color3 emittedAverage() const override { return nested_->emittedAverage(); }
    bool isDeltaOnly() const override { return nested_->isDeltaOnly(); }
    bool isInterface() const override { return nested_->isInterface(); }
    Color3 transparency(const SurfaceHit &h) const override { return nested_->transparency(h); }
    void adjustShading(SurfaceHit &h) const override { nested_->adjustShading(h); }
    bool twoSided() const override { return nested_->twoSided(); }

protected:
    MaterialPtr nested_;
};

}  // namespace musa
