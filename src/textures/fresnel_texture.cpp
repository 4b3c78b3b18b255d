// Fresnel reflectance of a dielectric at the hit, seen from the viewer (a scalar).
#include "core/fresnel.h"
#include "params/load_context.h"
#include "textures/factories.h"

namespace musa {

namespace {
class FresnelTexture final : public Texture {
public:
    explicit FresnelTexture(float ior) : ior_(ior) {}
    Color3 eval(const SurfaceHit &h) const override {
        return Color3(fresnelDielectric(dot(h.toViewer, h.ns), ior_));
    }
    Color3 average() const override { return Color3(fresnelDielectric(1, ior_)); }

private:
    float ior_;
};
}  // namespace

TextureBuildPtr createFresnelTexture(const Props &p, LoadContext &) {
    return std::make_shared<FresnelTexture>(p.getPositive({"ior"}, 1.5f));
}

}  // namespace musa
