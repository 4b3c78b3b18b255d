// The product of two textures (pbrt-v4's `scale`): `tex` times `scale`, channel by channel,
// both texture-valued and 1 by default. A glTF material's base colour is one: its factor
// times its image (times the vertex colours). JSON: {"type": "scale", "tex": <texture>,
// "scale": <texture>}. Its average is the product of the two averages (exact when either
// is constant, an estimate otherwise).
#include "params/load_context.h"
#include "textures/factories.h"

namespace musa {

namespace {
class ScaleTexture final : public Texture {
public:
    ScaleTexture(TexturePtr tex, TexturePtr scale) : tex_(std::move(tex)), scale_(std::move(scale)) {
        if (tex_->constantValue() && scale_->constantValue()) {
            product_ = *tex_->constantValue() * *scale_->constantValue();
            constant_ = true;
        }
    }
    Color3 eval(const SurfaceHit &h) const override { return constant_ ? product_ : tex_->eval(h) * scale_->eval(h); }
    const Color3 *constantValue() const override { return constant_ ? &product_ : nullptr; }
    Color3 average() const override { return tex_->average() * scale_->average(); }

private:
    TexturePtr tex_, scale_;
    Color3 product_{0};
    bool constant_ = false;
};
}  // namespace

TextureBuildPtr createScaleTexture(const Props &p, LoadContext &ctx) {
    return std::make_shared<ScaleTexture>(ctx.texture(p, {"tex", "texture"}, Color3(1)),
                                          ctx.texture(p, {"scale"}, Color3(1)));
}

}  // namespace musa
