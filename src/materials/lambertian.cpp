// Ideal diffuse reflection: f = albedo / pi, cosine-weighted sampling.
#include "core/warp.h"
#include "materials/factories.h"
#include "scene/load_context.h"
#include "textures/texture.h"

namespace musa {

namespace {
class Lambertian final : public Material {
public:
    explicit Lambertian(TexturePtr albedo) : albedo_(albedo) {}
    bool sample(const SurfaceHit &h, const Vec3f &wo, Vec2f u, float, BSDFSample &s) const override {
        if (wo.z <= 0) return false;
        s.wi = warp::squareToCosineHemisphere(u);
        s.pdf = warp::squareToCosineHemispherePdf(s.wi);
        if (!(s.pdf > 0)) return false;
        s.weight = albedo_->eval(h);
        s.delta = false;
        return true;
    }
    Color3 eval(const SurfaceHit &h, const Vec3f &wo, const Vec3f &wi) const override {
        if (wo.z <= 0 || wi.z <= 0) return Color3(0);
        return albedo_->eval(h) * (wi.z * kInvPi);
    }
    float pdf(const SurfaceHit &, const Vec3f &wo, const Vec3f &wi) const override {
        return wo.z > 0 ? warp::squareToCosineHemispherePdf(wi) : 0;
    }

private:
    TexturePtr albedo_;
};
}  // namespace

MaterialPtr makeLambertian(TexturePtr albedo) { return std::make_shared<Lambertian>(albedo); }

MaterialPtr createLambertian(const Props &p, LoadContext &ctx) {
    return std::make_shared<Lambertian>(ctx.texture(p, {"albedo"}, Color3(0.8f)));
}

}  // namespace musa
