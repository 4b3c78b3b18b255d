// A scattering vertex of a path as the path tracer's strategies see it: on a surface (the
// BSDF of the material hit) or in a medium (the phase function). Each gives its light
// context, the medium a light sample toward it crosses, its scattering value and density
// toward a direction, its own directional sample, and the rays that leave it. Directions
// are in world space; values include the cosine.
#pragma once
#include <cmath>
#include "core/interaction.h"
#include "core/light_context.h"
#include "materials/material.h"
#include "media/medium.h"
#include "samplers/sampler.h"

namespace musa {

/// A direction drawn at a vertex: throughput weight (value / density), density, and
/// whether it came from a delta lobe.
struct ScatterSample {
    Vec3f wi;
    Color3 weight;
    float pdf = 0;
    bool delta = false;
};

class SurfaceVertex {
public:
    /// `h` faces the viewer (faceViewer); `wo` is h.toViewer in the shading frame.
    SurfaceVertex(const SurfaceHit &h, const Material &m, const Vec3f &wo, const LightContext &at, const Medium *lightMedium)
        : h_(h), m_(m), wo_(wo), at_(at), medium_(lightMedium) {}

    const LightContext &context() const { return at_; }
    const Medium *medium() const { return medium_; }
    bool deltaOnly() const { return m_.isDeltaOnly(); }

    Color3 value(const Vec3f &wiWorld, float &pdf) const {
        if (!consistent(wiWorld)) {
            pdf = 0;
            return Color3(0);
        }
        Vec3f wi = h_.shading.toLocal(wiWorld);
        pdf = m_.pdf(h_, wo_, wi);
        return m_.eval(h_, wo_, wi);
    }
    /// The BSDF's sample (2D, then 1D random numbers); false if none, or if it breaks the
    /// geometric consistency below.
    bool sample(Sampler &sampler, ScatterSample &s) const {
        BSDFSample bs;
        Vec2f u = sampler.next2D();
        float uc = sampler.next1D();
        if (!m_.sample(h_, wo_, u, uc, bs)) return false;
        s.wi = h_.shading.toWorld(bs.wi);
        s.weight = bs.weight;
        s.pdf = bs.pdf;
        s.delta = bs.delta;
        return consistent(s.wi);
    }
    Ray shadowRay(const Vec3f &wi, float dist, const Vec3f &target) const {
        return std::isinf(dist) ? spawnRay(h_, wi) : spawnRayTo(h_, target);
    }
    /// The ray leaving the surface along wi.
    Ray probe(const Vec3f &wi) const { return spawnRay(h_, wi); }

private:
    /// Shading normals (interpolated, normal- or bump-mapped) can put a reflected
    /// direction on the other side of the actual surface. A two-sided material's wi must
    /// reflect (or, for a pass-through part, go through) about the geometric normal as it
    /// does about the shading normal, or the light would leak through the surface; such
    /// directions carry nothing.
    bool consistent(const Vec3f &wi) const {
        if (!m_.twoSided()) return true;  // transmissive materials choose their own side
        bool reflects = dot(wi, h_.shading.n) * dot(h_.toViewer, h_.shading.n) > 0;
        return (dot(wi, h_.ng) * dot(h_.toViewer, h_.ng) > 0) == reflects;
    }

    const SurfaceHit &h_;
    const Material &m_;
    Vec3f wo_;
    LightContext at_;
    const Medium *medium_;
};

class MediumVertex {
public:
    /// A scattering point at.p inside `medium`, reached along -wo.
    MediumVertex(const LightContext &at, const Vec3f &wo, const Medium *medium)
        : at_(at), wo_(wo), medium_(medium), phase_(medium->phase()) {}

    const LightContext &context() const { return at_; }
    const Medium *medium() const { return medium_; }
    static constexpr bool deltaOnly() { return false; }

    Color3 value(const Vec3f &wi, float &pdf) const {
        pdf = phase_.eval(wo_, wi);
        return Color3(pdf);
    }
    /// The phase function's own sample (weight 1).
    bool sample(Sampler &sampler, ScatterSample &s) const {
        s.pdf = phase_.sample(wo_, sampler.next2D(), s.wi);
        s.weight = Color3(1);
        s.delta = false;
        return s.pdf > 0;
    }
    Ray shadowRay(const Vec3f &wi, float dist, const Vec3f &target) const {
        return std::isinf(dist) ? Ray(at_.p, wi) : Ray(at_.p, target - at_.p, 0, 1 - 1e-4f);
    }
    Ray probe(const Vec3f &wi) const { return Ray(at_.p, wi); }

private:
    LightContext at_;
    Vec3f wo_;
    const Medium *medium_;
    const HenyeyGreenstein &phase_;
};

}  // namespace musa
