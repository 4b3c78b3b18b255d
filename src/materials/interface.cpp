// Pass-through surfaces: rays cross them undeviated. A bare medium boundary changes only
// the medium; darts' `transparent` (Blender's Transparent BSDF) also tints what crosses it
// by its `color`, and with an `interior medium` it is the boundary of a volume.
#include "materials/factories.h"
#include "scene/load_context.h"
#include "textures/texture.h"

namespace musa {

namespace {
class PassThrough final : public Material {
public:
    explicit PassThrough(TexturePtr tint = nullptr) : tint_(std::move(tint)) {}
    bool sample(const SurfaceHit &, const Vec3f &, Vec2f, float, BSDFSample &) const override { return false; }
    Color3 eval(const SurfaceHit &, const Vec3f &, const Vec3f &) const override { return Color3(0); }
    float pdf(const SurfaceHit &, const Vec3f &, const Vec3f &) const override { return 0; }
    bool isInterface() const override { return true; }
    Color3 transparency(const SurfaceHit &h) const override { return tint_ ? tint_->eval(h) : Color3(1); }
    bool twoSided() const override { return false; }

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
