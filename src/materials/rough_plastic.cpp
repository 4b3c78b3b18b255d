// Rough plastic: a GGX dielectric coating (ior, roughness) over a diffuse base.
//   f = F(wo.m) D G / (4 cos_o cos_i)  +  (1 - F(cos_o)) (1 - F(cos_i)) albedo / pi
// Both Fresnel factors keep the sum below one. Sampling picks the coating with the
// probability of its Fresnel weight at wo (clamped), else the cosine-weighted base.
#include "core/warp.h"
#include "materials/factories.h"
#include "materials/fresnel.h"
#include "materials/microfacet.h"
#include "scene/load_context.h"
#include "textures/texture.h"

namespace musa {

namespace {
class RoughPlastic final : public Material {
public:
    RoughPlastic(TexturePtr albedo, Roughness roughness, float ior, TexturePtr specular)
        : albedo_(albedo), rough_(std::move(roughness)), ior_(ior), spec_(specular) {}

    bool sample(const SurfaceHit &h, const Vec3f &wo, Vec2f u, float uc, BSDFSample &s) const override {
        if (wo.z <= 0) return false;
        float ps = specProb(h, wo);
        GGX d = dist(h);
        if (uc < ps) {
            Vec3f m = d.sampleVisible(wo, u);
            s.wi = reflect(wo, m);
        } else {
            s.wi = warp::squareToCosineHemisphere(u);
        }
        if (s.wi.z <= 0) return false;
        s.pdf = pdfWith(d, ps, wo, s.wi);
        if (!(s.pdf > 0)) return false;
        s.weight = eval(h, wo, s.wi) / s.pdf;
        s.delta = false;
        return true;
    }
    Color3 eval(const SurfaceHit &h, const Vec3f &wo, const Vec3f &wi) const override {
        if (wo.z <= 0 || wi.z <= 0) return Color3(0);
        GGX d = dist(h);
        Vec3f m = normalize(wo + wi);
        float Fm = fresnelDielectric(dot(wo, m), ior_);
        Color3 spec = spec_->eval(h) * (Fm * d.D(m) * d.G(wo, wi) / (4 * wo.z));
        float Fo = fresnelDielectric(wo.z, ior_), Fi = fresnelDielectric(wi.z, ior_);
        Color3 diff = albedo_->eval(h) * ((1 - Fo) * (1 - Fi) * wi.z * kInvPi);
        return spec + diff;
    }
    float pdf(const SurfaceHit &h, const Vec3f &wo, const Vec3f &wi) const override {
        if (wo.z <= 0 || wi.z <= 0) return 0;
        return pdfWith(dist(h), specProb(h, wo), wo, wi);
    }

private:
    float pdfWith(const GGX &d, float ps, const Vec3f &wo, const Vec3f &wi) const {
        Vec3f m = normalize(wo + wi);
        float pSpec = d.pdfVisible(wo, m) / (4 * dot(wo, m));
        return ps * pSpec + (1 - ps) * warp::squareToCosineHemispherePdf(wi);
    }
    float specProb(const SurfaceHit &h, const Vec3f &wo) const {
        float F = fresnelDielectric(wo.z, ior_) * spec_->eval(h).average();
        float D = (1 - F) * albedo_->eval(h).average();
        return clamp(F / std::max(1e-6f, F + D), 0.1f, 0.9f);
    }
    GGX dist(const SurfaceHit &h) const {
        float a = rough_.alpha(h);
        return GGX(a, a).at(h.regularize);
    }
    TexturePtr albedo_;
    Roughness rough_;
    float ior_;
    TexturePtr spec_;
};
}  // namespace

MaterialPtr createRoughPlastic(const Props &p, LoadContext &ctx) {
    return std::make_shared<RoughPlastic>(ctx.texture(p, {"albedo", "diffuse_reflectance"}, Color3(0.5f)),
                                          readRoughness(p, ctx), p.getPositive({"ior"}, 1.5f),
                                          ctx.texture(p, {"specular_reflectance"}, Color3(1)));
}

}  // namespace musa
