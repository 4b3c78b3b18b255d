// Stochastic mix of two materials: b with probability `amount` (a texture), else a.
// eval and pdf are the mixtures of the non-specular lobes; a sampled specular lobe
// keeps its own weight.
#include "materials/factories.h"
#include "scene/load_context.h"
#include "scene/registries.h"
#include "textures/texture.h"

namespace musa {

namespace {
class Blend final : public Material {
public:
    Blend(MaterialPtr a, MaterialPtr b, TexturePtr amount) : a_(a), b_(b), amount_(amount) {}

    bool sample(const SurfaceHit &h, const Vec3f &wo, Vec2f u, float uc, BSDFSample &s) const override {
        float t = clamp(amount_->evalScalar(h), 0, 1);
        bool pickB = uc < t;
        float uRe = pickB ? uc / t : (uc - t) / (1 - t);  // reuse uc for the chosen lobe
        uRe = std::min(uRe, 0x1.fffffep-1f);
        const Material &m = pickB ? *b_ : *a_;
        if (!m.sample(h, wo, u, uRe, s)) return false;
        if (s.delta) {
            s.pdf *= pickB ? t : 1 - t;
            return true;
        }
        float p = mixPdf(h, wo, s.wi, t);
        if (!(p > 0)) return false;
        s.weight = mixEval(h, wo, s.wi, t) / p;
        s.pdf = p;
        return true;
    }
    Color3 eval(const SurfaceHit &h, const Vec3f &wo, const Vec3f &wi) const override {
        return mixEval(h, wo, wi, clamp(amount_->evalScalar(h), 0, 1));
    }
    float pdf(const SurfaceHit &h, const Vec3f &wo, const Vec3f &wi) const override {
        return mixPdf(h, wo, wi, clamp(amount_->evalScalar(h), 0, 1));
    }
    Color3 emitted(const SurfaceHit &h, const Vec3f &wo) const override {
        float t = clamp(amount_->evalScalar(h), 0, 1);
        return a_->emitted(h, wo) * (1 - t) + b_->emitted(h, wo) * t;
    }
    bool isEmissive() const override { return a_->isEmissive() || b_->isEmissive(); }
    Color3 emittedAverage() const override {
        float t = clamp(amount_->average().luminance(), 0, 1);
        return a_->emittedAverage() * (1 - t) + b_->emittedAverage() * t;
    }
    bool isDeltaOnly() const override { return a_->isDeltaOnly() && b_->isDeltaOnly(); }
    bool twoSided() const override { return a_->twoSided() && b_->twoSided(); }

private:
    Color3 mixEval(const SurfaceHit &h, const Vec3f &wo, const Vec3f &wi, float t) const {
        return a_->eval(h, wo, wi) * (1 - t) + b_->eval(h, wo, wi) * t;
    }
    float mixPdf(const SurfaceHit &h, const Vec3f &wo, const Vec3f &wi, float t) const {
        return a_->pdf(h, wo, wi) * (1 - t) + b_->pdf(h, wo, wi) * t;
    }
    MaterialPtr a_, b_;
    TexturePtr amount_;
};
}  // namespace

MaterialPtr createBlend(const Props &p, LoadContext &ctx) {
    MaterialPtr a = ctx.material(p, {"a"}, nullptr), b = ctx.material(p, {"b"}, nullptr);
    if (!a) p.fail("missing required \"a\" (a material)");
    if (!b) p.fail("missing required \"b\" (a material)");
    return std::make_shared<Blend>(a, b, ctx.texture(p, {"amount"}, Color3(0.5f)));
}

// darts 2021: {"type": "fresnel_blend", "refl": ..., "refr": ..., "ior": x} is a blend
// whose amount is the Fresnel reflectance: `refl` with probability F, else `refr`.
MaterialPtr createFresnelBlend(const Props &p, LoadContext &ctx) {
    MaterialPtr refl = ctx.material(p, {"refl"}, nullptr), refr = ctx.material(p, {"refr"}, nullptr);
    if (!refl) p.fail("missing required \"refl\" (a material)");
    if (!refr) p.fail("missing required \"refr\" (a material)");
    json fres = {{"type", "fresnel"}, {"ior", p.getPositive({"ior"}, 1.5f)}};
    Props fp(fres, p.sourcePtr(), p.path());
    return std::make_shared<Blend>(refr, refl, textureRegistry().create(fp, ctx));
}

}  // namespace musa
