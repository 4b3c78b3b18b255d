// Diffuse reflection and diffuse transmission (pbrt-v4's "diffusetransmission"; Blender's
// Translucent BSDF, which transmits only): f = reflectance / pi toward the viewer's side
// and transmittance / pi toward the other, for thin surfaces that light passes through
// scattered (paper, leaves, lampshades, curtains). Sampled by choosing a side in
// proportion to the two colours' luminances at the hit, then cosine-weighted on it.
// Two-sided: the frame is turned toward the viewer, and a transmitted direction must also
// cross the geometric surface (the integrator's check against shading-normal leaks).
#include <algorithm>
#include "core/warp.h"
#include "materials/factories.h"
#include "params/load_context.h"
#include "textures/texture.h"

namespace musa {

namespace {
class DiffuseTransmission final : public Material {
public:
    DiffuseTransmission(TexturePtr reflectance, TexturePtr transmittance, float scale)
        : reflectance_(std::move(reflectance)), transmittance_(std::move(transmittance)), scale_(scale) {}

    bool sample(const SurfaceHit &h, const Vec3f &wo, Vec2f u, float uc, BSDFSample &s) const override {
        if (wo.z <= 0) return false;
        Color3 R, T;
        float pr = reflectProbability(h, R, T);
        if (!(pr >= 0)) return false;  // black: absorbed
        s.wi = warp::squareToCosineHemisphere(u);
        bool reflect = uc < pr;
        float side = reflect ? pr : 1 - pr;
        s.pdf = side * warp::squareToCosineHemispherePdf(s.wi);
        if (!reflect) s.wi.z = -s.wi.z;
        if (!(s.pdf > 0)) return false;
        s.weight = (reflect ? R : T) / side;  // (colour / pi) |cos| / (side |cos| / pi)
        s.delta = false;
        return true;
    }
    Color3 eval(const SurfaceHit &h, const Vec3f &wo, const Vec3f &wi) const override {
        if (wo.z <= 0 || wi.z == 0) return Color3(0);
        return (wi.z > 0 ? reflectance_->eval(h) : transmittance_->eval(h)) * (scale_ * std::abs(wi.z) * kInvPi);
    }
    float pdf(const SurfaceHit &h, const Vec3f &wo, const Vec3f &wi) const override {
        if (wo.z <= 0 || wi.z == 0) return 0;
        Color3 R, T;
        float pr = reflectProbability(h, R, T);
        if (!(pr >= 0)) return 0;
        return (wi.z > 0 ? pr : 1 - pr) * std::abs(wi.z) * kInvPi;
    }

private:
    /// The scaled colours at h and the probability of sampling reflection (their
    /// luminances' share); negative when both are black.
    float reflectProbability(const SurfaceHit &h, Color3 &R, Color3 &T) const {
        R = reflectance_->eval(h) * scale_;
        T = transmittance_->eval(h) * scale_;
        float r = std::max(0.0f, R.luminance()), t = std::max(0.0f, T.luminance());
        return r + t > 0 ? r / (r + t) : -1;
    }
    TexturePtr reflectance_, transmittance_;
    float scale_;
};
}  // namespace

MaterialPtr createDiffuseTransmission(const Props &p, LoadContext &ctx) {
    return std::make_shared<DiffuseTransmission>(ctx.texture(p, {"reflectance"}, Color3(0.25f)),
                                                 ctx.texture(p, {"transmittance"}, Color3(0.25f)),
                                                 p.getPositive({"scale"}, 1, true));
}

MaterialPtr createTranslucent(const Props &p, LoadContext &ctx) {
    return std::make_shared<DiffuseTransmission>(ctx.texture(p, {"reflectance"}, Color3(0)),
                                                 ctx.texture(p, {"color", "albedo", "transmittance"}, Color3(0.8f)), 1);
}

}  // namespace musa
