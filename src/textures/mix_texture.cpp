// Two textures mixed by a third: lerp(a, b, amount). With `threshold`, the amount
// becomes a soft-edged mask: smoothstep(threshold - softness, threshold + softness, amount)
// (e.g. bruises where fBm exceeds a threshold).
#include "scene/load_context.h"
#include "textures/factories.h"

namespace musa {

namespace {
class MixTexture final : public Texture {
public:
    MixTexture(TexturePtr a, TexturePtr b, TexturePtr amount, bool mask, float threshold, float softness)
        : a_(a), b_(b), amount_(amount), mask_(mask), lo_(threshold - softness), hi_(threshold + softness) {}
    Color3 eval(const SurfaceHit &h) const override {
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
    Color3 average() const override {
        float t = clamp(amount_->average().luminance(), 0, 1);
        return lerp(t, a_->average(), b_->average());
    }

private:
    TexturePtr a_, b_, amount_;
    bool mask_;
    float lo_, hi_;
};
}  // namespace

TexturePtr createMixTexture(const Props &p, LoadContext &ctx) {
    bool mask = p.has({"threshold"});
    float th = p.getFloat({"threshold"}, 0.5f);
    float soft = p.getPositive({"softness"}, 0.05f, true);
    return std::make_shared<MixTexture>(ctx.texture(p, {"a", "tex1"}, Color3(0)), ctx.texture(p, {"b", "tex2"}, Color3(1)),
                                        ctx.texture(p, {"amount", "mask"}, Color3(0.5f)), mask, th, soft);
}

}  // namespace musa
