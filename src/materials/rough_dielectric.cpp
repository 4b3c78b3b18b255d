// Rough glass: microfacet (GGX or Beckmann) reflection and refraction (Walter et al. 2007), sampled
// by visible normals; anisotropic as rough_conductor (Mitsuba 3's alpha_u and alpha_v, or
// Blender's anisotropy and rotation). Light may arrive from either side (eta flips inside).
// Radiance carried through the interface is scaled by 1/eta^2, as for smooth `dielectric`.
#include "materials/factories.h"
#include "core/fresnel.h"
#include "materials/microfacet.h"
#include "params/load_context.h"
#include "textures/texture.h"

namespace musa {

namespace {
class RoughDielectric final : public Material {
public:
    RoughDielectric(float ior, AnisotropicRoughness roughness, DielectricTints tints)
        : ior_(ior), rough_(std::move(roughness)), tints_(std::move(tints)) {}

    bool sample(const SurfaceHit &h, const Vec3f &wo, Vec2f u, float uc, BSDFSample &s) const override {
        if (wo.z == 0) return false;
        float side = wo.z > 0 ? 1.0f : -1.0f, eta = wo.z > 0 ? ior_ : 1 / ior_;
        Vec3f o = rough_.toLobe(wo * side);  // work above the surface, in the lobe's frame
        Microfacet d = rough_.at(h);
        Vec3f m = d.sampleVisible(o, u);
        float cosOM = dot(o, m);
        if (!(cosOM > 0)) return false;
        float F = fresnelDielectric(cosOM, eta);
        Vec3f i;
        if (uc < F) {
            i = reflect(o, m);
            if (i.z <= 0) return false;
        } else {
            if (!refract(o, m, eta, i) || i.z >= 0) return false;
        }
        s.wi = rough_.fromLobe(i * side);
        s.pdf = pdf(h, wo, s.wi);
        if (!(s.pdf > 0)) return false;
        s.weight = eval(h, wo, s.wi) / s.pdf;
        s.delta = false;
        return true;
    }

    Color3 eval(const SurfaceHit &h, const Vec3f &wo, const Vec3f &wi) const override {
        float value = 0;
        lobe(h, wo, wi, &value, nullptr);
        if (!(value > 0)) return Color3(0);
        return (wo.z * wi.z > 0 ? tints_.reflect : tints_.transmit)->eval(h) * value;
    }
    float pdf(const SurfaceHit &h, const Vec3f &wo, const Vec3f &wi) const override {
        float p = 0;
        lobe(h, wo, wi, nullptr, &p);
        return p;
    }
    bool twoSided() const override { return false; }

private:
    /// f |cos_i| and the sampling density for a pair of directions.
    void lobe(const SurfaceHit &h, const Vec3f &wo, const Vec3f &wi, float *value, float *density) const {
        if (wo.z == 0 || wi.z == 0) return;
        float side = wo.z > 0 ? 1.0f : -1.0f, eta = wo.z > 0 ? ior_ : 1 / ior_;
        Vec3f o = rough_.toLobe(wo * side), i = rough_.toLobe(wi * side);
        Microfacet d = rough_.at(h);
        bool reflection = i.z > 0;
        Vec3f m = reflection ? o + i : o + i * eta;  // (generalised) half vector
        float l = length(m);
        if (!(l > 0)) return;
        m = m / l;
        if (m.z < 0) m = -m;
        float cosOM = dot(o, m), cosIM = dot(i, m);
        if (!(cosOM > 0)) return;
        float F = fresnelDielectric(cosOM, eta);
        float D = d.D(m), G = d.G(o, i);
        if (reflection) {
            if (!(cosIM > 0)) return;
            if (value) *value = F * D * G / (4 * o.z);
            if (density) *density = F * d.pdfVisible(o, m) / (4 * cosOM);
        } else {
            if (!(cosIM < 0)) return;
            float denom = sqr(cosOM + eta * cosIM);
            if (!(denom > 0)) return;
            // The radiance scaling 1/eta^2 cancels the eta^2 of the Jacobian.
            if (value) *value = (1 - F) * D * G * std::abs(cosIM) * cosOM / (o.z * denom);
            if (density) *density = (1 - F) * d.pdfVisible(o, m) * eta * eta * std::abs(cosIM) / denom;
        }
    }
    float ior_;
    AnisotropicRoughness rough_;
    DielectricTints tints_;
};
}  // namespace

MaterialPtr createRoughDielectric(const Props &p, LoadContext &ctx) {
    return std::make_shared<RoughDielectric>(readIor(p, 1.5f), readAnisotropicRoughness(p, ctx),
                                             readDielectricTints(p, ctx));
}

}  // namespace musa
