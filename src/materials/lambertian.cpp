// Diffuse reflection, cosine-weighted sampling. With a `roughness` sigma in (0, 1] it is
// Oren-Nayar's rough diffuse model in Fujii's form (the one Blender's Diffuse BSDF uses,
// which darts' exporter writes): f = albedo (A + B s / t), with s = cos(wi, wo) -
// cos(theta_i) cos(theta_o), t = max(cos(theta_i), cos(theta_o)) where s > 0 (else 1),
// A = 1 / (pi + (pi / 2 - 2 / 3) sigma), B = sigma A. Sigma 0 is Lambert's f = albedo / pi;
// a white surface reflects at most 1 for any sigma (78% head-on at sigma 1, more at
// grazing angles, as rough surfaces do).
#include <algorithm>
#include "core/warp.h"
#include "materials/factories.h"
#include "params/load_context.h"
#include "textures/texture.h"

namespace musa {

namespace {
class Lambertian final : public Material {
public:
    Lambertian(TexturePtr albedo, TexturePtr roughness) : albedo_(albedo), roughness_(roughness) {}
    bool sample(const SurfaceHit &h, const Vec3f &wo, Vec2f u, float, BSDFSample &s) const override {
        if (wo.z <= 0) return false;
        s.wi = warp::squareToCosineHemisphere(u);
        s.pdf = warp::squareToCosineHemispherePdf(s.wi);
        if (!(s.pdf > 0)) return false;
        s.weight = roughness_ ? albedo_->eval(h) * (kPi * orenNayar(h, wo, s.wi)) : albedo_->eval(h);
        s.delta = false;
        return true;
    }
    Color3 eval(const SurfaceHit &h, const Vec3f &wo, const Vec3f &wi) const override {
        if (wo.z <= 0 || wi.z <= 0) return Color3(0);
        if (!roughness_) return albedo_->eval(h) * (wi.z * kInvPi);
        return albedo_->eval(h) * (wi.z * orenNayar(h, wo, wi));
    }
    float pdf(const SurfaceHit &, const Vec3f &wo, const Vec3f &wi) const override {
        return wo.z > 0 ? warp::squareToCosineHemispherePdf(wi) : 0;
    }

private:
    /// f / albedo of the rough surface: Oren-Nayar's A + B s / t.
    float orenNayar(const SurfaceHit &h, const Vec3f &wo, const Vec3f &wi) const {
        float sigma = std::clamp(roughness_->evalScalar(h), 0.0f, 1.0f);
        float a = 1 / (kPi + (kPi / 2 - 2.0f / 3.0f) * sigma), b = sigma * a;
        float s = wi.x * wo.x + wi.y * wo.y;  // cos(wi, wo) - cos(theta_i) cos(theta_o)
        float t = s > 0 ? std::max(wi.z, wo.z) : 1.0f;
        return a + b * s / t;
    }
    TexturePtr albedo_;
    TexturePtr roughness_;  // null: smooth (Lambert)
};
}  // namespace

MaterialPtr makeLambertian(TexturePtr albedo) { return std::make_shared<Lambertian>(albedo, nullptr); }

MaterialPtr createLambertian(const Props &p, LoadContext &ctx) {
    TexturePtr albedo = ctx.texture(p, {"albedo", "color", "reflectance"}, Color3(0.8f));
    TexturePtr rough;
    if (p.has({"roughness"})) {
        rough = ctx.texture(p, {"roughness"}, Color3(0));
        // A constant 0 is Lambert's model: keep its cheaper evaluation.
        if (const Color3 *c = rough->constantValue(); c && c->luminance() == 0) rough = nullptr;
    }
    return std::make_shared<Lambertian>(albedo, rough);
}

}  // namespace musa
