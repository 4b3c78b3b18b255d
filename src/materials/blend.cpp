// Two materials in one: a stochastic blend (b with probability `amount`, a texture, else
// a) or their sum (`add`). eval and pdf are the mixtures of the non-specular lobes; a
// sampled specular lobe is weighted by its share over the chance of picking it.
#include "materials/factories.h"
#include "params/load_context.h"
#include "textures/registry.h"
#include "textures/texture.h"

namespace musa {

namespace {
/// Two materials combined: f = wa f_a + wb f_b, sampling b with probability pb. A blend
/// (darts' `blend`, Blender's Mix Shader) has wa = 1 - t, wb = pb = t for its amount t; a
/// sum (Blender's Add Shader) has wa = wb = 1 and picks either half the time.
class Blend final : public Material {
public:
    Blend(MaterialPtr a, MaterialPtr b, TexturePtr amount) : a_(a), b_(b), amount_(amount) {}
    /// The sum of a and b.
    Blend(MaterialPtr a, MaterialPtr b) : a_(a), b_(b) {}

    bool sample(const SurfaceHit &h, const Vec3f &wo, Vec2f u, float uc, BSDFSample &s) const override {
        Weights w = weights(h);
        bool pickB = uc < w.pb;
        float uRe = pickB ? uc / w.pb : (uc - w.pb) / (1 - w.pb);  // reuse uc for the chosen lobe
        uRe = std::min(uRe, 0x1.fffffep-1f);
        const Material &m = pickB ? *b_ : *a_;
        if (!m.sample(h, wo, u, uRe, s)) return false;
        if (s.delta) {
            float pick = pickB ? w.pb : 1 - w.pb;
            s.weight *= (pickB ? w.b : w.a) / pick;
            s.pdf *= pick;
            return true;
        }
        float p = mixPdf(h, wo, s.wi, w);
        if (!(p > 0)) return false;
        s.weight = mixEval(h, wo, s.wi, w) / p;
        s.pdf = p;
        return true;
    }
    Color3 eval(const SurfaceHit &h, const Vec3f &wo, const Vec3f &wi) const override {
        return mixEval(h, wo, wi, weights(h));
    }
    float pdf(const SurfaceHit &h, const Vec3f &wo, const Vec3f &wi) const override {
        return mixPdf(h, wo, wi, weights(h));
    }
    Color3 emitted(const SurfaceHit &h, const Vec3f &wo) const override {
        Weights w = weights(h);
        return a_->emitted(h, wo) * w.a + b_->emitted(h, wo) * w.b;
    }
    bool isEmissive() const override { return a_->isEmissive() || b_->isEmissive(); }
    Color3 emittedAverage() const override {
        Weights w = amount_ ? blendWeights(amount_->average().luminance()) : kSum;
        return a_->emittedAverage() * w.a + b_->emittedAverage() * w.b;
    }
    bool isDeltaOnly() const override { return a_->isDeltaOnly() && b_->isDeltaOnly(); }
    bool twoSided() const override { return a_->twoSided() && b_->twoSided(); }

private:
    struct Weights {
        float a, b, pb;
    };
    static constexpr Weights kSum{1, 1, 0.5f};
    static Weights blendWeights(float amount) {
        float t = clamp(amount, 0, 1);
        return {1 - t, t, t};
    }
    Weights weights(const SurfaceHit &h) const { return amount_ ? blendWeights(amount_->evalScalar(h)) : kSum; }
    Color3 mixEval(const SurfaceHit &h, const Vec3f &wo, const Vec3f &wi, const Weights &w) const {
        return a_->eval(h, wo, wi) * w.a + b_->eval(h, wo, wi) * w.b;
    }
    float mixPdf(const SurfaceHit &h, const Vec3f &wo, const Vec3f &wi, const Weights &w) const {
        return a_->pdf(h, wo, wi) * (1 - w.pb) + b_->pdf(h, wo, wi) * w.pb;
    }
    MaterialPtr a_, b_;
    TexturePtr amount_;  // null: the sum
};

void readPair(const Props &p, LoadContext &ctx, MaterialPtr &a, MaterialPtr &b) {
    a = ctx.material(p, {"a"}, nullptr);
    b = ctx.material(p, {"b"}, nullptr);
    if (!a) p.fail("missing required \"a\" (a material)");
    if (!b) p.fail("missing required \"b\" (a material)");
}
}  // namespace

MaterialPtr createBlend(const Props &p, LoadContext &ctx) {
    MaterialPtr a, b;
    readPair(p, ctx, a, b);
    // `factor` is the name darts' exporter gives it (Blender's Mix Shader: 0 is a, 1 is b).
    return std::make_shared<Blend>(a, b, ctx.texture(p, {"amount", "factor"}, Color3(0.5f)));
}

MaterialPtr createAdd(const Props &p, LoadContext &ctx) {
    MaterialPtr a, b;
    readPair(p, ctx, a, b);
    return std::make_shared<Blend>(a, b);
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
