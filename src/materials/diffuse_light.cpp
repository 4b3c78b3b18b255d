// Area emitter: radiance `emit` (`color` for darts' exporter's `emission`) leaves the front
// side (shading normal side) only.
// It does not scatter light.
#include "materials/factories.h"
#include "params/load_context.h"
#include "textures/texture.h"

namespace musa {

namespace {
class DiffuseLight final : public Material {
public:
    explicit DiffuseLight(TexturePtr emit) : emit_(emit) {}
    bool sample(const SurfaceHit &, const Vec3f &, Vec2f, float, BSDFSample &) const override { return false; }
    Color3 eval(const SurfaceHit &, const Vec3f &, const Vec3f &) const override { return Color3(0); }
    float pdf(const SurfaceHit &, const Vec3f &, const Vec3f &) const override { return 0; }
    Color3 emitted(const SurfaceHit &h, const Vec3f &wo) const override {
        return wo.z > 0 ? emit_->eval(h) : Color3(0);
    }
    bool isEmissive() const override { return true; }
    Color3 emittedAverage() const override { return emit_->average(); }
    bool twoSided() const override { return false; }

private:
    TexturePtr emit_;
};
}  // namespace

MaterialPtr createDiffuseLight(const Props &p, LoadContext &ctx) {
    return std::make_shared<DiffuseLight>(ctx.texture(p, {"emit", "radiance", "color"}, Color3(1)));
}

}  // namespace musa
