// Plastic: a dielectric coating (ior) over a diffuse base (albedo), the model of Mitsuba 3's
// plastic and roughplastic (materials/coating.h). Smooth (`plastic`): a mirror lobe of
// weight F(cos_o) plus the base seen through the coating. Rough (`rough_plastic`): a microfacet
// coating, f = F(wo.m) D G / (4 cos_o cos_i) plus the base, through the rough coating's
// tabulated transmittance. Sampling picks the coating with probability proportional to
// what it reflects, (1 - T(mu_o)) times the specular tint, against T(mu_o) times the albedo
// (Mitsuba's choice, evaluated at the hit so that textures steer it), else the
// cosine-weighted base.
#include "core/warp.h"
#include "materials/coating.h"
#include "core/fresnel.h"
#include "materials/factories.h"
#include "materials/microfacet.h"
#include "params/load_context.h"
#include "textures/texture.h"

namespace musa {

namespace {
/// What both plastics read and how they split their samples.
struct Coated {
    TexturePtr albedo, spec;
    std::shared_ptr<const DielectricCoating> coating;
    bool nonlinear = false;

    /// The two colours at a hit, each texture evaluated once per query.
    struct Colors {
        Color3 albedo, spec;
    };
    Colors at(const SurfaceHit &h) const { return {albedo->eval(h), spec->eval(h)}; }

    /// The probability of sampling the coating's lobe seen from wo, at roughness alpha.
    float specularProbability(const Colors &c, float alpha, const Vec3f &wo) const {
        float t = coating->transmittance(alpha, wo.z);
        float s = (1 - t) * c.spec.average(), d = t * c.albedo.average();
        if (!(s > 0)) return 0;
        if (!(d > 0)) return 1;
        return clamp(s / (s + d), 0.05f, 0.95f);
    }
    Color3 base(const Color3 &albedoHere, float alpha, const Vec3f &wo, const Vec3f &wi) const {
        return coating->base(albedoHere, nonlinear, alpha, wo.z, wi.z);
    }
};

Coated readCoated(const Props &p, LoadContext &ctx, float defaultIor, MicrofacetKind kind, Masking masking) {
    Coated c;
    c.albedo = ctx.texture(p, {"albedo", "diffuse_reflectance"}, Color3(0.5f));
    c.spec = ctx.texture(p, {"specular_reflectance"}, Color3(1));
    c.coating = DielectricCoating::get(readIor(p, defaultIor), kind, masking);
    c.nonlinear = p.getBool({"nonlinear"}, false);
    return c;
}

class Plastic final : public Material {
public:
    explicit Plastic(Coated c) : c_(std::move(c)) {}

    bool sample(const SurfaceHit &h, const Vec3f &wo, Vec2f u, float uc, BSDFSample &s) const override {
        if (wo.z <= 0) return false;
        Coated::Colors c = c_.at(h);
        float ps = c_.specularProbability(c, 0, wo);
        if (uc < ps) {
            s.wi = Vec3f(-wo.x, -wo.y, wo.z);
            s.delta = true;
            s.pdf = ps;
            s.weight = c.spec * ((1 - c_.coating->transmittance(0, wo.z)) / ps);
            return true;
        }
        s.wi = warp::squareToCosineHemisphere(u);
        if (s.wi.z <= 0) return false;
        s.delta = false;
        s.pdf = (1 - ps) * warp::squareToCosineHemispherePdf(s.wi);
        if (!(s.pdf > 0)) return false;
        s.weight = c_.base(c.albedo, 0, wo, s.wi) / s.pdf;
        return true;
    }
    Color3 eval(const SurfaceHit &h, const Vec3f &wo, const Vec3f &wi) const override {
        if (wo.z <= 0 || wi.z <= 0) return Color3(0);
        return c_.base(c_.albedo->eval(h), 0, wo, wi);
    }
    float pdf(const SurfaceHit &h, const Vec3f &wo, const Vec3f &wi) const override {
        if (wo.z <= 0 || wi.z <= 0) return 0;
        return (1 - c_.specularProbability(c_.at(h), 0, wo)) * warp::squareToCosineHemispherePdf(wi);
    }

private:
    Coated c_;
};

class RoughPlastic final : public Material {
public:
    RoughPlastic(Coated c, Roughness roughness) : c_(std::move(c)), rough_(std::move(roughness)) {}

    bool sample(const SurfaceHit &h, const Vec3f &wo, Vec2f u, float uc, BSDFSample &s) const override {
        if (wo.z <= 0) return false;
        Microfacet d = dist(h);
        Coated::Colors c = c_.at(h);
        float ps = c_.specularProbability(c, d.alphaX(), wo);
        s.wi = uc < ps ? reflect(wo, d.sampleVisible(wo, u)) : warp::squareToCosineHemisphere(u);
        if (s.wi.z <= 0) return false;
        s.pdf = pdfWith(d, ps, wo, s.wi);
        if (!(s.pdf > 0)) return false;
        s.weight = evalWith(c, d, wo, s.wi) / s.pdf;
        s.delta = false;
        return true;
    }
    Color3 eval(const SurfaceHit &h, const Vec3f &wo, const Vec3f &wi) const override {
        if (wo.z <= 0 || wi.z <= 0) return Color3(0);
        return evalWith(c_.at(h), dist(h), wo, wi);
    }
    float pdf(const SurfaceHit &h, const Vec3f &wo, const Vec3f &wi) const override {
        if (wo.z <= 0 || wi.z <= 0) return 0;
        Microfacet d = dist(h);
        return pdfWith(d, c_.specularProbability(c_.at(h), d.alphaX(), wo), wo, wi);
    }

private:
    Color3 evalWith(const Coated::Colors &c, const Microfacet &d, const Vec3f &wo, const Vec3f &wi) const {
        Vec3f m = normalize(wo + wi);
        float F = fresnelDielectric(dot(wo, m), c_.coating->eta());
        return c.spec * (F * d.D(m) * d.G(wo, wi) / (4 * wo.z)) + c_.base(c.albedo, d.alphaX(), wo, wi);
    }
    float pdfWith(const Microfacet &d, float ps, const Vec3f &wo, const Vec3f &wi) const {
        Vec3f m = normalize(wo + wi);
        float pSpec = d.pdfVisible(wo, m) / (4 * dot(wo, m));
        return ps * pSpec + (1 - ps) * warp::squareToCosineHemispherePdf(wi);
    }
    Microfacet dist(const SurfaceHit &h) const {
        float a = rough_.alpha(h);
        return Microfacet(a, a, rough_.kind, rough_.masking).at(h.regularize);
    }
    Coated c_;
    Roughness rough_;
};
}  // namespace

MaterialPtr createPlastic(const Props &p, LoadContext &ctx) {
    return std::make_shared<Plastic>(readCoated(p, ctx, 1.5f, MicrofacetKind::GGX, Masking::HeightCorrelated));
}

MaterialPtr createRoughPlastic(const Props &p, LoadContext &ctx) {
    Roughness rough = readRoughness(p, ctx);
    Coated c = readCoated(p, ctx, 1.5f, rough.kind, rough.masking);
    return std::make_shared<RoughPlastic>(std::move(c), std::move(rough));
}

}  // namespace musa
