// The principled BSDF (Burley 2012 and 2015, "Physically Based Shading at Disney" and
// "Extending the Disney BRDF to a BSDF with Integrated Subsurface Scattering"), with Mitsuba
// 3's `principled` parameters and defaults: base_color (0.5), roughness (0.5), anisotropic
// (0), metallic (0), spec_trans (0), eta (1.5, or from specular: eta = 2 / (1 -
// sqrt(0.08 specular)) - 1), spec_tint (0), sheen (0), sheen_tint (0), clearcoat (0),
// clearcoat_gloss (0), masking (height_correlated, or Mitsuba's separable: materials/microfacet.h),
// and Blender's and glTF's emission (0: radiance leaving both sides of an
// opaque surface, the front of a transmissive one); every parameter may be a texture. Its lobes, weighted as Burley's:
//   diffuse   (1 - metallic)(1 - spec_trans) base/pi (f_diff + f_retro), Burley's diffuse
//             with the retro-reflection of rough surfaces (which, as in Disney's and
//             Mitsuba's model, reflects a little more than it receives at grazing angles
//             when rough and white);
//   sheen     (1 - metallic)(1 - spec_trans) sheen C_sheen (1 - cos_d)^5 at the half
//             vector's angle;
//   specular  GGX (alpha = roughness^2, stretched by anisotropic: aspect
//             sqrt(1 - 0.9 anisotropic)), Fresnel blended from the dielectric's at eta
//             (tinted toward base_color's hue by spec_tint) to Schlick's with F0 =
//             base_color as metallic goes to 1;
//   transmission  (1 - metallic) spec_trans sqrt(base) times rough glass at eta (Walter
//             et al. 2007), radiance scaled by 1/eta^2 as `dielectric`; from inside, the
//             glass's reflection too is weighted (1 - metallic) spec_trans (Mitsuba's
//             model: inside, only the transmissive part of the surface is there);
//   clearcoat 0.25 clearcoat, GTR1 (alpha from 0.1 to 0.001 as clearcoat_gloss goes to 1),
//             over the microfacet denominator 4 cos_o cos_i as in Disney's code, or without it
//             as in Mitsuba 3's (clearcoat_model "mitsuba": up to 4 times brighter toward
//             the normal, darker at grazing angles),
//             Schlick's Fresnel with F0 = 0.04, Smith's masking at alpha 0.25; added on
//             top of the rest, which it does not dim (as in Burley's and Mitsuba's
//             models), so a white base under a full clearcoat reflects more than 1.
// Sampling picks a lobe with probabilities from its weight (the specular lobe 1 when opaque;
// with transmission, the glass's reflection and refraction in proportion to the Fresnel
// reflectance toward the viewer), then samples it: cosine-weighted for diffuse and sheen, visible normals for the GGX
// lobes, Burley's inversion for GTR1. With spec_trans > 0 light enters the surface, and
// from inside only the glass lobes remain; else the surface is opaque and two-sided.
#include <algorithm>
#include <cmath>
#include "core/fresnel.h"
#include "core/warp.h"
#include "materials/factories.h"
#include "materials/microfacet.h"
#include "params/load_context.h"
#include "textures/texture.h"

namespace musa {

namespace {

float schlickWeight(float c) {
    float m = std::clamp(1 - c, 0.0f, 1.0f);
    float m2 = m * m;
    return m2 * m2 * m;
}

/// Burley's GTR1 (gamma = 1) distribution of the clearcoat's normals.
struct GTR1 {
    float alpha;
    float D(const Vec3f &m) const {
        if (m.z <= 0) return 0;
        float a2 = alpha * alpha;
        return (a2 - 1) / (kPi * std::log(a2) * (1 + (a2 - 1) * m.z * m.z));
    }
    /// A normal with density D(m) m.z.
    Vec3f sample(Vec2f u) const {
        float a2 = alpha * alpha;
        float cos2 = (1 - std::pow(a2, 1 - u.x)) / (1 - a2);
        float cosT = std::sqrt(std::clamp(cos2, 0.0f, 1.0f)), sinT = safeSqrt(1 - cosT * cosT), sp, cp;
        sinCos2Pi(u.y, sp, cp);
        return {sinT * cp, sinT * sp, cosT};
    }
};

/// Smith's separable masking of an isotropic GGX surface of roughness alpha, for the
/// clearcoat (Burley's fixed alpha 0.25).
float smithG1(float cosTheta, float alpha) {
    float c2 = cosTheta * cosTheta;
    if (!(c2 > 0)) return 0;
    float t2 = (1 - c2) / c2;
    return 2 / (1 + std::sqrt(1 + alpha * alpha * t2));
}

class Principled final : public Material {
public:
    struct Params {
        TexturePtr baseColor, roughness, anisotropic, metallic, specTrans, specTint, sheen, sheenTint, clearcoat,
            clearcoatGloss, emission;
        float eta = 1.5f;
        Masking masking = Masking::HeightCorrelated;  // of the specular and transmission lobes
        bool mitsubaClearcoat = false;                // "clearcoat_model": "mitsuba"
    };
    explicit Principled(Params p)
        : p_(std::move(p)), transmissive_(!isZero(p_.specTrans)), emissive_(!isZero(p_.emission)) {}

    bool twoSided() const override { return !transmissive_; }

    // Emission leaves both sides of an opaque (two-sided) surface, the front of a
    // transmissive one.
    Color3 emitted(const SurfaceHit &h, const Vec3f &wo) const override {
        return emissive_ && (!transmissive_ || wo.z > 0) ? p_.emission->eval(h) : Color3(0);
    }
    bool isEmissive() const override { return emissive_; }
    Color3 emittedAverage() const override {
        return emissive_ ? p_.emission->average() * (transmissive_ ? 1.0f : 2.0f) : Color3(0);
    }

    bool sample(const SurfaceHit &h, const Vec3f &wo, Vec2f u, float uc, BSDFSample &s) const override {
        if (wo.z == 0) return false;
        const Lobes l = lobes(h, wo);
        float pick = uc * l.total;
        Vec3f wi;
        if ((pick -= l.pDiffuse) < 0) {
            wi = warp::squareToCosineHemisphere(u);
        } else if ((pick -= l.pClearcoat) < 0) {
            Vec3f m = GTR1{l.ccAlpha}.sample(u);
            wi = reflect(wo, m);
            if (wi.z <= 0) return false;
        } else {
            const float side = wo.z > 0 ? 1.0f : -1.0f;
            Vec3f o = wo * side, m = l.spec.sampleVisible(o, u);
            if ((pick -= l.pTransmit) < 0) {
                const float eta = wo.z > 0 ? p_.eta : 1 / p_.eta;
                Vec3f i;
                if (!refract(o, m, eta, i) || i.z >= 0) return false;
                wi = i * side;
            } else {
                Vec3f i = reflect(o, m);
                if (i.z <= 0) return false;
                wi = i * side;
            }
        }
        s.wi = wi;
        s.pdf = pdf(h, wo, wi, l);
        if (!(s.pdf > 0)) return false;
        s.weight = eval(h, wo, wi, l) / s.pdf;
        s.delta = false;
        return true;
    }

    Color3 eval(const SurfaceHit &h, const Vec3f &wo, const Vec3f &wi) const override {
        if (wo.z == 0) return Color3(0);
        return eval(h, wo, wi, lobes(h, wo));
    }
    float pdf(const SurfaceHit &h, const Vec3f &wo, const Vec3f &wi) const override {
        if (wo.z == 0) return 0;
        return pdf(h, wo, wi, lobes(h, wo));
    }

private:
    /// The parameters at a hit, and the lobes' sampling probabilities (unnormalised:
    /// divided by total).
    struct Lobes {
        Color3 base;
        float roughness, metallic, specTrans, specTint, sheen, sheenTint, clearcoat;
        float brdf, btdf;  // the diffuse lobes' weight, the transmission's
        Microfacet spec{1, 1};
        float ccAlpha = 0.1f;
        float pDiffuse = 0, pClearcoat = 0, pTransmit = 0, pReflect = 1, total = 1;
    };

    Lobes lobes(const SurfaceHit &h, const Vec3f &wo) const {
        const bool outside = wo.z > 0;
        Lobes l;
        l.base = p_.baseColor->eval(h);
        l.roughness = std::clamp(p_.roughness->evalScalar(h), 0.0f, 1.0f);
        l.metallic = std::clamp(p_.metallic->evalScalar(h), 0.0f, 1.0f);
        l.specTrans = transmissive_ ? std::clamp(p_.specTrans->evalScalar(h), 0.0f, 1.0f) : 0.0f;
        l.specTint = std::clamp(p_.specTint->evalScalar(h), 0.0f, 1.0f);
        l.sheen = std::max(0.0f, p_.sheen->evalScalar(h));
        l.sheenTint = std::clamp(p_.sheenTint->evalScalar(h), 0.0f, 1.0f);
        l.clearcoat = std::max(0.0f, p_.clearcoat->evalScalar(h));
        const float anisotropic = std::clamp(p_.anisotropic->evalScalar(h), 0.0f, 1.0f);
        const float aspect = std::sqrt(1 - 0.9f * anisotropic), a = l.roughness * l.roughness;
        l.spec = Microfacet(std::max(1e-3f, a / aspect), std::max(1e-3f, a * aspect), MicrofacetKind::GGX, p_.masking)
                     .at(h.regularize);
        l.ccAlpha = 0.1f + (0.001f - 0.1f) * std::clamp(p_.clearcoatGloss->evalScalar(h), 0.0f, 1.0f);
        l.brdf = (1 - l.metallic) * (1 - l.specTrans);
        l.btdf = (1 - l.metallic) * l.specTrans;
        // The glass lobes in proportion to what each carries, from the Fresnel reflectance at
        // the viewer's angle to the macro normal (Mitsuba's rates; at least a tenth each, as
        // rough microfacets reflect and refract where the macro surface would not).
        if (l.btdf > 0) {
            const float F = fresnelDielectric(std::abs(wo.z), outside ? p_.eta : 1 / p_.eta);
            const float reflect = outside ? 1 - l.btdf * (1 - F) : F;
            l.pTransmit = std::max(0.1f, outside ? l.btdf * (1 - F) : 1 - F);
            l.pReflect = std::max(0.1f, reflect);
        }
        if (outside) {
            l.pDiffuse = l.brdf;
            l.pClearcoat = 0.25f * l.clearcoat;
        }
        l.total = l.pDiffuse + l.pClearcoat + l.pTransmit + l.pReflect;
        return l;
    }

    /// The hue of the base colour (its luminance divided out), for the tints.
    static Color3 tint(const Color3 &base) {
        float lum = base.luminance();
        return lum > 0 ? base / lum : Color3(1);
    }

    /// The specular lobe's Fresnel at cos(o, m) = c, outside.
    Color3 fresnel(const Lobes &l, float c) const {
        const float fDielectric = fresnelDielectric(c, p_.eta);
        Color3 dielectric(fDielectric);
        if (l.specTint > 0) {
            // Tinted toward the base colour's hue at normal incidence, white at grazing.
            const float f0 = sqr((p_.eta - 1) / (p_.eta + 1));
            const Color3 tinted = tint(l.base) * f0;
            const float w = schlickWeight(c);
            dielectric = dielectric * (1 - l.specTint) + (tinted * (1 - w) + Color3(w)) * l.specTint;
        }
        const float w = schlickWeight(c);
        const Color3 metal = l.base * (1 - w) + Color3(w);
        return dielectric * (1 - l.metallic) + metal * l.metallic;
    }

    Color3 eval(const SurfaceHit &, const Vec3f &wo, const Vec3f &wi, const Lobes &l) const {
        if (wi.z == 0) return Color3(0);
        const bool outside = wo.z > 0, reflection = wo.z * wi.z > 0;
        const float side = outside ? 1.0f : -1.0f;
        const Vec3f o = wo * side, i = wi * side;  // above the surface
        Color3 value(0);
        if (reflection) {
            const Vec3f m = normalize(o + i);
            const float cosOM = dot(o, m);
            if (!(cosOM > 0)) return Color3(0);
            // Specular reflection (inside: the glass's own, F of the dielectric alone, weighted
            // as the transmission lobe is: from inside only the glass part of the surface is
            // there, as in Mitsuba's model).
            const float D = l.spec.D(m), G = l.spec.G(o, i);
            const Color3 F = outside ? fresnel(l, cosOM) : Color3(l.btdf * fresnelDielectric(cosOM, 1 / p_.eta));
            value += F * (D * G / (4 * o.z));
            if (outside) {
                const float fo = schlickWeight(o.z), fi = schlickWeight(i.z), cosD = dot(i, m);
                if (l.brdf > 0) {
                    const float rr = 2 * l.roughness * cosD * cosD;
                    const float diffuse = (1 - 0.5f * fo) * (1 - 0.5f * fi) + rr * (fo + fi + fo * fi * (rr - 1));
                    value += l.base * (l.brdf * kInvPi * diffuse * i.z);
                    if (l.sheen > 0) {
                        const Color3 sheenColor = Color3(1) * (1 - l.sheenTint) + tint(l.base) * l.sheenTint;
                        value += sheenColor * (l.brdf * l.sheen * schlickWeight(cosD) * i.z);
                    }
                }
                if (l.clearcoat > 0) {
                    const float Fc = 0.04f + 0.96f * schlickWeight(cosOM);
                    const float Dc = GTR1{l.ccAlpha}.D(m), Gc = smithG1(o.z, 0.25f) * smithG1(i.z, 0.25f);
                    // (Mitsuba's lobe leaves out the microfacet denominator 4 cos_o cos_i.)
                    const float norm = p_.mitsubaClearcoat ? i.z : 1 / (4 * o.z);
                    value += Color3(0.25f * l.clearcoat * Fc * Dc * Gc * norm);
                }
            }
        } else if (l.btdf > 0) {
            // Transmission through the rough glass (the generalised half vector).
            const float eta = outside ? p_.eta : 1 / p_.eta;
            Vec3f m = o + i * eta;
            const float len = length(m);
            if (!(len > 0)) return Color3(0);
            m = m / len;
            if (m.z < 0) m = -m;
            const float cosOM = dot(o, m), cosIM = dot(i, m);
            if (!(cosOM > 0) || !(cosIM < 0)) return Color3(0);
            const float denom = sqr(cosOM + eta * cosIM);
            if (!(denom > 0)) return Color3(0);
            const float F = fresnelDielectric(cosOM, eta);
            const float t = (1 - F) * l.spec.D(m) * l.spec.G(o, i) * std::abs(cosIM) * cosOM / (o.z * denom);
            value += Color3(std::sqrt(l.base.r), std::sqrt(l.base.g), std::sqrt(l.base.b)) * (l.btdf * t);
        }
        return value;
    }

    float pdf(const SurfaceHit &, const Vec3f &wo, const Vec3f &wi, const Lobes &l) const {
        if (wi.z == 0) return 0;
        const bool outside = wo.z > 0, reflection = wo.z * wi.z > 0;
        const float side = outside ? 1.0f : -1.0f;
        const Vec3f o = wo * side, i = wi * side;
        float p = 0;
        if (reflection) {
            const Vec3f m = normalize(o + i);
            const float cosOM = dot(o, m);
            if (!(cosOM > 0)) return 0;
            p += l.pReflect * l.spec.pdfVisible(o, m) / (4 * cosOM);
            if (outside) {
                p += l.pDiffuse * warp::squareToCosineHemispherePdf(i);
                if (l.pClearcoat > 0) p += l.pClearcoat * GTR1{l.ccAlpha}.D(m) * m.z / (4 * cosOM);
            }
        } else if (l.pTransmit > 0) {
            const float eta = outside ? p_.eta : 1 / p_.eta;
            Vec3f m = o + i * eta;
            const float len = length(m);
            if (!(len > 0)) return 0;
            m = m / len;
            if (m.z < 0) m = -m;
            const float cosOM = dot(o, m), cosIM = dot(i, m);
            if (!(cosOM > 0) || !(cosIM < 0)) return 0;
            const float denom = sqr(cosOM + eta * cosIM);
            if (!(denom > 0)) return 0;
            p += l.pTransmit * l.spec.pdfVisible(o, m) * eta * eta * std::abs(cosIM) / denom;
        }
        return p / l.total;
    }

    static bool isZero(const TexturePtr &t) {
        const Color3 *c = t->constantValue();
        return c && c->r == 0 && c->g == 0 && c->b == 0;
    }

    Params p_;
    bool transmissive_, emissive_;
};

}  // namespace

MaterialPtr createPrincipled(const Props &p, LoadContext &ctx) {
    Principled::Params q;
    q.baseColor = ctx.texture(p, {"base_color", "albedo", "color"}, Color3(0.5f));
    q.roughness = ctx.texture(p, {"roughness"}, Color3(0.5f));
    q.anisotropic = ctx.texture(p, {"anisotropic"}, Color3(0));
    q.metallic = ctx.texture(p, {"metallic"}, Color3(0));
    q.specTrans = ctx.texture(p, {"spec_trans"}, Color3(0));
    q.specTint = ctx.texture(p, {"spec_tint"}, Color3(0));
    q.sheen = ctx.texture(p, {"sheen"}, Color3(0));
    q.sheenTint = ctx.texture(p, {"sheen_tint"}, Color3(0));
    q.clearcoat = ctx.texture(p, {"clearcoat"}, Color3(0));
    q.clearcoatGloss = ctx.texture(p, {"clearcoat_gloss"}, Color3(0));
    q.emission = ctx.texture(p, {"emission"}, Color3(0));
    q.masking = readMasking(p);
    q.mitsubaClearcoat = p.getChoice({"clearcoat_model"}, {"disney", "mitsuba"}, "disney") == "mitsuba";
    if (p.has({"eta"}) && p.has({"specular"})) p.fail("give eta or specular, not both", {"specular"});
    if (p.has({"specular"})) {
        const float specular = p.getFloat({"specular"}, 0.5f);
        if (!(specular > 0) || !(specular < 12.5f)) p.fail("expected specular in (0, 12.5)", {"specular"});
        q.eta = 2 / (1 - std::sqrt(0.08f * specular)) - 1;
    } else {
        q.eta = p.getFloat({"eta"}, 1.5f);
        if (!(q.eta > 1) || !(q.eta < 10)) p.fail("expected eta in (1, 10)", {"eta"});
    }
    return std::make_shared<Principled>(std::move(q));
}

}  // namespace musa
