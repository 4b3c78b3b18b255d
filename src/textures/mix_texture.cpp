// Two textures mixed by a third: lerp(a, b, amount). With `threshold`, the amount
// becomes a soft-edged mask: smoothstep(threshold - softness, threshold + softness, amount)
// (e.g. bruises where fBm exceeds a threshold).
#include "params/load_context.h"
#include "textures/factories.h"

namespace musa {

namespace {
class MixTexture final : public Texture {
public:
    MixTexture(TexturePtr a, TexturePtr b, TexturePtr amount, bool mask, float threshold, float softness,
               bool clampResult)
        : a_(a), b_(b), amount_(amount), mask_(mask), clampResult_(clampResult), lo_(threshold - softness),
          hi_(threshold + softness) {}
    Color3 eval(const SurfaceHit &h) const override { return result(mix(h)); }
    Color3 average() const override {
        float t = clamp(amount_->average().luminance(), 0, 1);
        return result(lerp(t, a_->average(), b_->average()));
    }

private:
    Color3 result(const Color3 &c) const {
        return clampResult_ ? Color3(clamp(c.r, 0, 1), clamp(c.g, 0, 1), clamp(c.b, 0, 1)) : c;
    }
    Color3 mix(const SurfaceHit &h) const {
        float t = clamp(amount_->evalScalar(h), 0, 1);
        if (mask_) {
            if (hi_ <= lo_) {
                t = t >= hi_ ? 1.0f : 0.0f;
            } else {
                float x = clamp((t - lo_) / (hi_ - lo_), 0, 1);
                t = x * x * (3 - 2 * x);
            }
        }
        if (t <= 0) return a_->eval(h);
        if (t >= 1) return b_->eval(h);
        return lerp(t, a_->eval(h), b_->eval(h));
    }
    TexturePtr a_, b_, amount_;
    bool mask_, clampResult_;
    float lo_, hi_;
};
}  // namespace

TextureBuildPtr createMixTexture(const Props &p, LoadContext &ctx) {
    bool mask = p.has({"threshold"});
    float th = p.getFloat({"threshold"}, 0.5f);
    float soft = p.getPositive({"softness"}, 0.05f, true);
    // darts' exporter writes Blender's Mix node: its `factor`, its blend type (only "mix"
    // is the lerp) and whether it clamps the factor and the result (a lerp of colours in
    // [0, 1] by a factor in [0, 1] stays there; musa always clamps the factor).
    std::string blend = p.getString({"blend_type"}, "mix");
    if (blend != "mix") p.fail("only the \"mix\" blend type is supported, not \"" + blend + "\"", {"blend_type"});
    (void)p.getBool({"clamp_factor"}, true);
    bool clampResult = p.getBool({"clamp_result"}, false);
    return std::make_shared<MixTexture>(ctx.texture(p, {"a", "tex1"}, Color3(0)), ctx.texture(p, {"b", "tex2"}, Color3(1)),
                                        ctx.texture(p, {"amount", "mask", "factor"}, Color3(0.5f)), mask, th, soft,
                                        clampResult);
}

}  // namespace musa
