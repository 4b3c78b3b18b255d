// {"type": "two sided", "both sides": <material>} (darts' exporter; `nested` or `material`
// also name it; Mitsuba 3's twosided): the nested material on both sides of the surface.
// Reflective materials already shade both sides alike in musa (the integrator turns the
// frame toward the viewer), so for them it changes nothing; an emitter (diffuse_light) emits from the back as from the front.
#include "materials/factories.h"
#include "params/load_context.h"

namespace musa {

namespace {
class TwoSided final : public MaterialWrapper {
public:
    using MaterialWrapper::MaterialWrapper;
    // The integrator turns the frame toward the viewer, but a light sample's point is
    // seen from wherever the reference point is: mirror the back to the front.
    Color3 emitted(const SurfaceHit &h, const Vec3f &wo) const override {
        return nested_->emitted(h, Vec3f(wo.x, wo.y, std::abs(wo.z)));
    }
    Color3 emittedAverage() const override { return nested_->emittedAverage() * 2; }  // both sides
    bool twoSided() const override { return true; }
};
}  // namespace

MaterialPtr createTwoSided(const Props &p, LoadContext &ctx) {
    MaterialPtr nested = ctx.material(p, {"both_sides", "nested", "material"}, nullptr);
    if (!nested) p.fail("missing required \"both sides\" (a material)");
    // A transmissive material tells inside from outside: seen from both sides alike it
    // would enter the glass from both.
    if (!nested->twoSided() && !nested->isEmissive())
        p.fail("a two sided material wraps reflective materials, lights and transparent surfaces, not "
               "transmissive ones (such as dielectrics)",
               {"both_sides", "nested", "material"});
    return std::make_shared<TwoSided>(nested);
}

}  // namespace musa
