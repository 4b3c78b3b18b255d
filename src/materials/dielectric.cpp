// Smooth dielectric (glass): Fresnel picks reflection or refraction. Radiance carried
// through the interface is scaled by 1/eta^2 (non-symmetric scattering, as in pbrt).
#include "materials/factories.h"
#include "core/fresnel.h"
#include "params/load_context.h"
#include "textures/texture.h"

namespace musa {

namespace {
class Dielectric final : public DeltaMaterial {
public:
    Dielectric(float ior, DielectricTints tints) : ior_(ior), tints_(std::move(tints)) {}
    bool sample(const SurfaceHit &h, const Vec3f &wo, Vec2f, float uc, BSDFSample &s) const override {
        float F = fresnelDielectric(wo.z, ior_);
        s.delta = true;
        if (uc < F) {
            s.wi = Vec3f(-wo.x, -wo.y, wo.z);
            s.pdf = F;
            s.weight = tints_.reflect->eval(h);
            return true;
        }
        bool entering = wo.z > 0;
        float eta = entering ? ior_ : 1 / ior_;
        Vec3f n(0, 0, entering ? 1.0f : -1.0f);
        if (!refract(wo, n, eta, s.wi)) return false;  // F == 1 then, cannot happen
        s.pdf = 1 - F;
        s.weight = tints_.transmit->eval(h) * (1 / (eta * eta));
        return true;
    }
    bool twoSided() const override { return false; }

private:
    float ior_;
    DielectricTints tints_;
};
}  // namespace

DielectricTints readDielectricTints(const Props &p, LoadContext &ctx) {
    TexturePtr both = ctx.texture(p, {"albedo", "tint"}, Color3(1));
    auto part = [&](Keys keys) { return p.has(keys) ? ctx.texture(p, keys, Color3(1)) : both; };
    return {part({"reflectance", "specular_reflectance"}), part({"transmittance", "specular_transmittance"})};
}

MaterialPtr createDielectric(const Props &p, LoadContext &ctx) {
    return std::make_shared<Dielectric>(readIor(p, 1.5f), readDielectricTints(p, ctx));
}

}  // namespace musa
