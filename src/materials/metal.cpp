// darts' fuzzy metal (Shirley): the mirror direction r plus roughness times a uniform
// point in the unit ball, normalised; directions below the surface are absorbed.
//
// Its density has a closed form: a ray from the origin along w crosses the ball of
// radius rho around r for t in [t0, t1], with t = (w.r) -+ sqrt((w.r)^2 - 1 + rho^2),
// and pdf(w) = integral of t^2 dt over that range / volume = (t1^3 - t0^3) / (4 pi rho^3)
// (t0 clamped at 0 when rho >= 1). So the material is usable with light sampling and MIS.
#include "core/warp.h"
#include "materials/factories.h"
#include "params/load_context.h"
#include "textures/texture.h"

namespace musa {

namespace {
class Metal final : public Material {
public:
    Metal(TexturePtr albedo, float roughness) : albedo_(albedo), rho_(roughness) {}

    bool sample(const SurfaceHit &h, const Vec3f &wo, Vec2f u, float uc, BSDFSample &s) const override {
        if (wo.z <= 0) return false;
        Vec3f r(-wo.x, -wo.y, wo.z);
        if (rho_ == 0) {
            s.wi = r;
            s.pdf = 1;
            s.delta = true;
            s.weight = albedo_->eval(h);
            return true;
        }
        Vec3f q = r + warp::cubeToUniformBall(u, uc) * rho_;
        float l = length(q);
        if (!(l > 0)) return false;
        s.wi = q / l;
        if (s.wi.z <= 0) return false;
        s.pdf = directionPdf(wo, s.wi);
        if (!(s.pdf > 0)) return false;
        s.delta = false;
        s.weight = albedo_->eval(h);
        return true;
    }
    Color3 eval(const SurfaceHit &h, const Vec3f &wo, const Vec3f &wi) const override {
        if (rho_ == 0 || wo.z <= 0 || wi.z <= 0) return Color3(0);
        return albedo_->eval(h) * directionPdf(wo, wi);
    }
    float pdf(const SurfaceHit &, const Vec3f &wo, const Vec3f &wi) const override {
        if (rho_ == 0 || wo.z <= 0 || wi.z <= 0) return 0;
        return directionPdf(wo, wi);
    }
    bool isDeltaOnly() const override { return rho_ == 0; }

private:
    float directionPdf(const Vec3f &wo, const Vec3f &w) const {
        Vec3f r(-wo.x, -wo.y, wo.z);
        float b = dot(w, r);
        float disc = b * b - 1 + rho_ * rho_;
        if (disc < 0) return 0;
        float sq = std::sqrt(disc);
        float t1 = b + sq, t0 = std::max(0.0f, b - sq);
        if (t1 <= 0) return 0;
        return (t1 * t1 * t1 - t0 * t0 * t0) / (4 * kPi * rho_ * rho_ * rho_);
    }
    TexturePtr albedo_;
    float rho_;
};
}  // namespace

MaterialPtr createMetal(const Props &p, LoadContext &ctx) {
    TexturePtr albedo = ctx.texture(p, {"albedo", "color"}, Color3(0.8f));
    float rough = p.getPositive({"roughness"}, 0, true);
    if (rough > 1) p.fail("expected a roughness in [0, 1], got " + describeJson(*p.find({"roughness"})), {"roughness"});
    return std::make_shared<Metal>(albedo, rough);
}

}  // namespace musa
