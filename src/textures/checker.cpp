// Checkerboards: darts' solid one, `odd` where sin(x/s) sin(y/s) sin(z/s) < 0, else `even`;
// and the one over (u, v) that Mitsuba 3 and pbrt-v4 call "checkerboard": the first colour
// where floor(su u + du) + floor(sv v + dv) is even, the second where it is odd.
#include <cmath>
#include "params/load_context.h"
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

class CheckerboardTexture final : public Texture {
public:
    CheckerboardTexture(TexturePtr even, TexturePtr odd, Vec2f scale, Vec2f delta)
        : even_(std::move(even)), odd_(std::move(odd)), scale_(scale), delta_(delta) {}
    Color3 eval(const SurfaceHit &h) const override {
        Vec2f uv = uvPoint(h);
        float fu = std::floor(uv.x * scale_.x + delta_.x), fv = std::floor(uv.y * scale_.y + delta_.y);
        bool odd = std::fmod(std::abs(fu + fv), 2.0f) == 1.0f;
        return odd ? odd_->eval(h) : even_->eval(h);
    }
    Color3 average() const override { return (even_->average() + odd_->average()) * 0.5f; }

private:
    TexturePtr even_, odd_;
    Vec2f scale_, delta_;
};
}  // namespace

// Each renderer's spelling brings its own defaults: Mitsuba 3's `color0` (0.4) and `color1`
// (0.2) in checks half a unit of uv wide (its default when neither is given); pbrt-v4's
// `tex1` (1) and `tex2` (0) in checks 1/uscale by 1/vscale wide, offset by udelta, vdelta.
TextureBuildPtr createCheckerboardTexture(const Props &p, LoadContext &ctx) {
    bool pbrt = p.has({"tex1"}) || p.has({"tex2"}) || p.has({"uscale"}) || p.has({"vscale"}) || p.has({"udelta"}) ||
                p.has({"vdelta"});
    bool mitsuba = p.has({"color0"}) || p.has({"color1"});
    if (pbrt && mitsuba)
        p.fail("a checkerboard takes Mitsuba 3's keys (color0, color1) or pbrt-v4's (tex1, tex2, uscale, vscale, "
               "udelta, vdelta), not both");
    if (!pbrt)
        return std::make_shared<CheckerboardTexture>(ctx.texture(p, {"color0"}, Color3(0.4f)),
                                                     ctx.texture(p, {"color1"}, Color3(0.2f)), Vec2f(2, 2), Vec2f(0, 0));
    return std::make_shared<CheckerboardTexture>(
        ctx.texture(p, {"tex1"}, Color3(1)), ctx.texture(p, {"tex2"}, Color3(0)),
        Vec2f(p.getFloat({"uscale"}, 1), p.getFloat({"vscale"}, 1)), Vec2f(p.getFloat({"udelta"}, 0), p.getFloat({"vdelta"}, 0)));
}

TextureBuildPtr createCheckerTexture(const Props &p, LoadContext &ctx) {
    return std::make_shared<CheckerTexture>(ctx.texture(p, {"even"}, Color3(1)), ctx.texture(p, {"odd"}, Color3(0)),
                                            p.getPositive({"scale"}, 1));
}

}  // namespace musa
