// {"type": "two sided", "nested": <material>} (darts' exporter; Mitsuba 3's twosided): the
// nested material on both sides of the surface. Reflective materials already shade both
// sides alike in musa (the integrator turns the frame toward the viewer), so for them it
// changes nothing; an emitter (diffuse_light) emits from the back as from the front.
#include "materials/factories.h"
#include "scene/load_context.h"

namespace musa {

namespace {
class TwoSided final : public Material {
public:
    explicit TwoSided(MaterialPtr nested) : nested_(std::move(nested)) {}
    bool sample(const SurfaceHit &h, const Vec3f &wo, Vec2f u, float uc, BSDFSample &s) const override {
        return nested_->sample(h, wo, u, uc, s);
    }
    Color3 eval(const SurfaceHit &h, const Vec3f &wo, const Vec3f &wi) const override { return nested_->eval(h, wo, wi); }
    float pdf(const SurfaceHit &h, const Vec3f &wo, const Vec3f &wi) const override { return nested_->pdf(h, wo, wi); }
    // The integrator turns the frame toward the viewer, but a light sample's point is
    // seen from wherever the reference point is: mirror the back to the front.
    Color3 emitted(const SurfaceHit &h, const Vec3f &wo) const override {
        return nested_->emitted(h, Vec3f(wo.x, wo.y, std::abs(wo.z)));
    }
    bool isEmissive() const override { return nested_->isEmissive(); }
    Color3 emittedAverage() const override { return nested_->emittedAverage(); }
    bool isDeltaOnly() const override { return nested_->isDeltaOnly(); }
    void adjustShading(SurfaceHit &h) const override { nested_->adjustShading(h); }
    bool twoSided() const override { return true; }

private:
    MaterialPtr nested_;
};
}  // namespace

MaterialPtr createTwoSided(const Props &p, LoadContext &ctx) {
    MaterialPtr nested = ctx.material(p, {"nested", "material", "bsdf"}, nullptr);
    if (!nested) p.fail("missing required \"nested\" (a material)");
    // A transmissive material tells inside from outside: seen from both sides alike it
    // would enter the glass from both.
    if (!nested->twoSided() && !nested->isEmissive())
        p.fail("a two sided material wraps reflective materials and lights, not transmissive ones (such as "
               "dielectrics) or medium boundaries",
               {"nested", "material", "bsdf"});
    return std::make_shared<TwoSided>(nested);
}

}  // namespace musa
