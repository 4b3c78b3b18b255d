// A thin pane of glass (darts' exporter's "thin dielectric"; Mitsuba 3's thindielectric):
// two parallel interfaces so close together that light leaves where it entered. Summing
// the reflections inside the pane, it reflects R' = R + T^2 R / (1 - R^2) = 2R / (1 + R)
// (R the Fresnel reflectance of one interface, T = 1 - R) and passes the rest straight
// through, undeviated. No light is lost, and the pane is the same from both sides.
#include <cmath>
#include "materials/factories.h"
#include "core/fresnel.h"
#include "params/load_context.h"
#include "textures/texture.h"

namespace musa {

namespace {
class ThinDielectric final : public DeltaMaterial {
public:
    ThinDielectric(float ior, DielectricTints tints) : ior_(ior), tints_(std::move(tints)) {}
    bool sample(const SurfaceHit &h, const Vec3f &wo, Vec2f, float uc, BSDFSample &s) const override {
        float R = fresnelDielectric(std::abs(wo.z), ior_);
        float reflect = R < 1 ? 2 * R / (1 + R) : 1;
        s.delta = true;
        if (uc < reflect) {
            s.wi = Vec3f(-wo.x, -wo.y, wo.z);
            s.pdf = reflect;
            s.weight = tints_.reflect->eval(h);
        } else {
            s.wi = -wo;
            s.pdf = 1 - reflect;
            s.weight = tints_.transmit->eval(h);
        }
        return s.pdf > 0;
    }
    // Transmission goes straight through, to the other side of the geometric surface:
    // the integrator must not turn the frame (its check for reflections on the wrong
    // side applies only to two-sided materials).
    bool twoSided() const override { return false; }

private:
    float ior_;
    DielectricTints tints_;
};
}  // namespace

MaterialPtr createThinDielectric(const Props &p, LoadContext &ctx) {
    return std::make_shared<ThinDielectric>(readIor(p, 1.5f), readDielectricTints(p, ctx));
}

}  // namespace musa
