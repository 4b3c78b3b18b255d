// Solid checkerboard: `odd` where sin(x/s) sin(y/s) sin(z/s) < 0, else `even`.
#include "scene/load_context.h"
#include "textures/factories.h"

namespace musa {

namespace {
class CheckerTexture final : public Texture {
public:
    CheckerTexture(TexturePtr even, TexturePtr odd, float scale) : even_(even), odd_(odd), inv_(1 / scale) {}
    Color3 eval(const SurfaceHit &h) const override {
        Vec3f p = solidPoint(h) * inv_;
        float s = std::sin(p.x) * std::sin(p.y) * std::sin(p.z);
        return s < 0 ? odd_->eval(h) : even_->eval(h);
    }
    Color3 average() const override { return (even_->average() + odd_->average()) * 0.5f; }

private:
    TexturePtr even_, odd_;
    float inv_;
};
}  // namespace

TexturePtr createCheckerTexture(const Props &p, LoadContext &ctx) {
    return std::make_shared<CheckerTexture>(ctx.texture(p, {"even"}, Color3(1)), ctx.texture(p, {"odd"}, Color3(0)),
                                            p.getPositive({"scale"}, 1));
}

}  // namespace musa
