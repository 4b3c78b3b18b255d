// Pass-through surfaces: rays cross them undeviated. A bare medium boundary changes only
// the medium; darts' `transparent` (Blender's Transparent BSDF) also tints what crosses it
// by its `color`, and with an `interior medium` it is the boundary of a volume. Mixed
// with another material (`mix`, `add`) it lets the share it is picked with through.
#include "materials/factories.h"
#include "params/load_context.h"
#include "textures/texture.h"

namespace musa {

namespace {
class PassThrough final : public DeltaMaterial {
public:
    explicit PassThrough(TexturePtr tint = nullptr) : tint_(std::move(tint)) {}
    // The integrators cross a bare pass-through surface without sampling it; inside a blend
    // (Blender's Mix Shader of a Transparent BSDF and another, for cut-outs) it is sampled:
    // straight on, tinted.
    bool sample(const SurfaceHit &h, const Vec3f &wo, Vec2f, float, BSDFSample &s) const override {
        s.wi = -wo;
        s.weight = transparency(h);
        s.pdf = 1;
        s.delta = true;
        return true;
    }
    bool isInterface() const override { return true; }
    Color3 transparency(const SurfaceHit &h) const override { return tint_ ? tint_->eval(h) : Color3(1); }
    // The same from both sides (so a blend with a reflective material stays two-sided).
    bool twoSided() const override { return true; }

private:
    TexturePtr tint_;  // null: 1
};
}  // namespace

MaterialPtr interfaceMaterial() {
    static const MaterialPtr m = std::make_shared<PassThrough>();
    return m;
}

MaterialPtr createTransparent(const Props &p, LoadContext &ctx) {
    if (!p.has({"color", "albedo"})) return interfaceMaterial();
    TexturePtr tint = ctx.texture(p, {"color", "albedo"}, Color3(1));
    if (const Color3 *c = tint->constantValue(); c && c->r == 1 && c->g == 1 && c->b == 1) return interfaceMaterial();
    return std::make_shared<PassThrough>(tint);
}

}  // namespace musa
