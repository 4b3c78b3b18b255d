// Marble: lerp(veins, base, (1 + sin(scale * z + 10 * turbulence(p))) / 2).
#include "core/perlin.h"
#include "params/load_context.h"
#include "textures/factories.h"

namespace musa {

namespace {
class MarbleTexture final : public Texture {
public:
    MarbleTexture(TexturePtr veins, TexturePtr base, float scale) : veins_(veins), base_(base), scale_(scale) {}
    Color3 eval(const SurfaceHit &h) const override {
        Vec3f p = solidPoint(h);
        float t = 0.5f * (1 + std::sin(scale_ * p.z + 10 * turbulence(p)));
        return lerp(t, veins_->eval(h), base_->eval(h));
    }
    Color3 average() const override { return (veins_->average() + base_->average()) * 0.5f; }

private:
    TexturePtr veins_, base_;
    float scale_;
};
}  // namespace

TextureBuildPtr createMarbleTexture(const Props &p, LoadContext &ctx) {
    return std::make_shared<MarbleTexture>(ctx.texture(p, {"veins"}, Color3(0.1f)),
                                           ctx.texture(p, {"base"}, Color3(0.9f)), p.getPositive({"scale"}, 1));
}

}  // namespace musa
